"""Snapshot rendering with pvbatch (render.sh -> render_snapshots.py ->
contact_sheet.py) on a tiny synthetic VTK case.  Skipped when pvbatch or
Xvfb is not installed."""
import os
import shutil
import subprocess
import unittest

import numpy as np

from tests.post import _util
from granularpost import caseio, synthetic as S

HAVE_PV = shutil.which("pvbatch") is not None and shutil.which("Xvfb") is not None


@unittest.skipUnless(HAVE_PV, "pvbatch and Xvfb needed")
class TestRender(_util.TmpDirCase):
    def test_render_series_and_contact_sheet(self):
        # 3 dumps of 120 particles in a vertical pipe: the lower half moves
        # down at -2 m/s, the upper half up at +6 m/s (colour range -2..6)
        case = os.path.join(self.tmp, "tiny")
        p = dict(caseio.DEFAULT_PARAMETERS, pipeAxis="y")
        g = caseio.Geometry(p)
        xa, xt = S.random_uniform(120, g, seed=2)
        v = np.where(xa < 0.5, -2.0, 6.0)
        frames = [S.make_frame(g, np.mod(xa + 0.01 * k, 1.0), xt, vaxial=v, step=1000 * k)
                  for k in range(3)]
        S.write_case(case, p, frames, 1e-5, vtk=True)
        with open(os.path.join(case, "DEM", "post", "dump.0.vtk")) as fh:
            head = fh.read(300)
        self.assertIn("DATASET POLYDATA", head)
        out = os.path.join(self.tmp, "snap")
        env = dict(os.environ)
        env.pop("DISPLAY", None)  # render.sh must start its own Xvfb
        r = subprocess.run(["bash", os.path.join(_util.TOOLS, "render.sh"), case, out,
                            "--size", "1200"], capture_output=True, text=True, timeout=120,
                           env=env)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        pngs = sorted(f for f in os.listdir(out) if f.startswith("snapshot_"))
        self.assertEqual(pngs, ["snapshot_000000000.png", "snapshot_000001000.png",
                                "snapshot_000002000.png"])
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as mpimg
        img = mpimg.imread(os.path.join(out, pngs[0]))[:, :, :3]
        self.assertEqual(img.shape[0], 1200)  # long side = --size along the axis
        # jet colours on the pipe (left half of the image; the colour bar is on
        # the right): up-moving particles reddish, down-moving ones bluish, and
        # (image rows grow downward) the red ones in the upper half of the pipe
        pipe = img[:, : img.shape[1] // 2]
        red = pipe[:, :, 0] > pipe[:, :, 2] + 0.25
        blue = pipe[:, :, 2] > pipe[:, :, 0] + 0.25
        self.assertGreater(red.sum(), 100)
        self.assertGreater(blue.sum(), 100)
        rr = np.nonzero(red)[0]
        bb = np.nonzero(blue)[0]
        self.assertLess(np.percentile(rr, 95), 0.55 * img.shape[0])
        self.assertGreater(np.percentile(bb, 5), 0.45 * img.shape[0])
        sheet = os.path.join(out, "contact_sheet.png")
        self.assertTrue(os.path.exists(sheet))
        self.assertGreater(os.path.getsize(sheet), 10000)

    def test_render_converts_text_dumps(self):
        # no VTK dumps: render.sh converts the text dumps first (horizontal)
        case = os.path.join(self.tmp, "tinyx")
        p = dict(caseio.DEFAULT_PARAMETERS, pipeAxis="x")
        g = caseio.Geometry(p)
        xa, xt = S.hex_lattice(g, (0.0, 1.0), (0.0, 0.003))  # one row on the bottom
        S.write_case(case, p, [S.make_frame(g, xa, xt, vaxial=1.0, step=0)], 1e-5)
        env = dict(os.environ)
        env.pop("DISPLAY", None)
        r = subprocess.run(["bash", os.path.join(_util.TOOLS, "render.sh"), case, "",
                            "--size", "1000"], capture_output=True, text=True, timeout=120, env=env)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("converting text dumps", r.stdout)
        out = os.path.join(case, "results", "snapshots")
        self.assertTrue(os.path.exists(os.path.join(out, "snapshot_000000000.png")))
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as mpimg
        img = mpimg.imread(os.path.join(out, "snapshot_000000000.png"))
        self.assertEqual(img.shape[1], 1000)  # horizontal: long side is the width
        self.assertTrue(os.path.exists(os.path.join(out, "contact_sheet.png")))


if __name__ == "__main__":
    unittest.main()
