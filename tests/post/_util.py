"""Shared helpers of the post-processing tests."""
import os
import shutil
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOLS = os.path.join(ROOT, "tutorials", "tools")
# the package: put on PYTHONPATH by etc/bashrc and by ctest; the scripts the
# tests start inherit it
PACKAGE = os.path.join(ROOT, "python")
if PACKAGE not in os.environ.get("PYTHONPATH", "").split(os.pathsep):
    raise ImportError("run the tests with %s on PYTHONPATH (. etc/bashrc, or ctest)" % PACKAGE)
PY = "/usr/bin/python3"


class TmpDirCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="gfpost_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)
