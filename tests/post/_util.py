"""Shared helpers of the post-processing tests."""
import os
import shutil
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOLS = os.path.join(ROOT, "tutorials", "tools")
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)
PY = "/usr/bin/python3"


class TmpDirCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="gfpost_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)
