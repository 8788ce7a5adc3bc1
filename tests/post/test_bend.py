"""The bend scene's tools (granularpost.bend, SPEC 7 E): the opening's cells
and mesh, the gas boundary switch on a field file as OpenFOAM writes it, the
tallies of resumed segments, W'(t) and
its two columns, the DEM step's stability guard."""
import math
import os
import re
import tempfile
import unittest

from granularpost import bend


def _read(path):
    with open(path) as fh:
        return fh.read()

BASE = {"pipeLength": 1.0, "pipeWidth": 0.04, "d": 2.8e-3, "nCellsX": 250, "nCellsY": 10,
        "outletLength": 0.04, "outletGap": 0.0, "dtFluid": 5e-5, "nDem": 10,
        "nDemBend": 150, "settleTime": 0.5, "bendTime": 5.0, "bendSample": 0.01,
        "rhoP": 1123.0, "kn": 5000.0, "dCut": 1e-4}

U_WRITTEN = """FoamFile
{
    version     2.0;
    format      ascii;
    class       volVectorField;
    object      U;
}
dimensions      [0 1 -1 0 0 0 0];
internalField   uniform (8 0 0);
boundaryField
{
    walls
    {
        type            noSlip;
    }
    sideOutlet
    {
        type            noSlip;
    }
    outlet
    {
        type            pressureInletOutletVelocity;
        value           nonuniform List<vector>
3
(
(8 0 0)
(8.1 0 0)
(7.9 0 0)
)
;
    }
    inlet
    {
        type            fixedValue;
        value           uniform (8 0 0);
    }
}
"""


class Geometry(unittest.TestCase):
    def test_base_opening_at_the_top(self):
        g = bend.geometry(BASE)
        self.assertEqual((g["nBelow"], g["nOpen"], g["nAbove"]), (240, 10, 0))
        self.assertAlmostEqual(g["xLo"], 0.96, places=12)
        self.assertAlmostEqual(g["xHi"], 1.0, places=12)

    def test_second_choice_below_the_top(self):
        g = bend.geometry(dict(BASE, outletLength=0.02, outletGap=0.04))
        self.assertEqual((g["nBelow"], g["nOpen"], g["nAbove"]), (235, 5, 10))
        self.assertAlmostEqual(g["xHi"], 0.96, places=12)

    def test_off_the_cells_refused(self):
        with self.assertRaisesRegex(ValueError, "multiple of the cell length"):
            bend.geometry(dict(BASE, outletLength=0.041))
        with self.assertRaisesRegex(ValueError, "does not fit"):
            bend.geometry(dict(BASE, outletLength=1.0))

    def test_mesh_patches(self):
        for gap, nblocks in ((0.0, 2), (0.04, 3)):
            p = dict(BASE, outletGap=gap)
            txt = bend.block_mesh(p, bend.geometry(p))
            self.assertEqual(txt.count("hex ("), nblocks)
            side = re.search(r"sideOutlet \{ type patch; faces \( (\([^)]*\)) \); \}", txt)
            self.assertIsNotNone(side)
            walls = re.search(r"walls \{ type wall; faces \(([^;]*)\); \}", txt).group(1)
            # both side walls of every block, less the opening
            self.assertEqual(walls.count("("), 2 * nblocks - 1)
            self.assertNotIn(side.group(1), walls)


class Switch(unittest.TestCase):
    def test_written_field_switched(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "5"))
            with open(os.path.join(d, "5", "U"), "w") as fh:
                fh.write(U_WRITTEN)
            with open(os.path.join(d, "5", "p"), "w") as fh:
                fh.write(
                U_WRITTEN.replace("pressureInletOutletVelocity", "fixedValue")
                .replace("sideOutlet\n    {\n        type            noSlip;",
                         "sideOutlet\n    {\n        type            zeroGradient;"))
            bend.switch(d, "5")
            u = _read(os.path.join(d, "5", "U"))
            p = _read(os.path.join(d, "5", "p"))
            self.assertRegex(u, r"outlet\n    \{\n        type +noSlip;\n    \}")
            self.assertRegex(u, r"sideOutlet\n    \{\n        type +pressureInletOutletVelocity;")
            self.assertRegex(p, r"outlet\n    \{\n        type +zeroGradient;\n    \}")
            self.assertRegex(p, r"sideOutlet\n    \{\n        type +fixedValue;\n"
                                r"        value +uniform 0;")
            # the other patches as they were; a second switch changes nothing
            self.assertIn("inlet\n    {\n        type            fixedValue;", u)
            bend.switch(d, "5")
            self.assertEqual(u, _read(os.path.join(d, "5", "U")))


def row(step, orig, out0, fines=0.0, mass=None, m0=1.0, **kw):
    r = {k: 0.0 for k in bend.TALLY}
    r.update(step=step, origMass=orig, origOutletMass=out0, fines=fines, M0=m0,
             mass=orig + 0.1 * (m0 - orig) if mass is None else mass)
    r.update(kw)
    return r


class Tallies(unittest.TestCase):
    def test_resumed_segment_replaces_the_rows_after_its_start(self):
        with tempfile.TemporaryDirectory() as d:
            post = os.path.join(d, "DEM", "post")
            os.makedirs(post)

            def write(first, rows):
                with open(os.path.join(post, "breakage.%d.txt" % first), "w") as fh:
                    fh.write("# " + " ".join(bend.TALLY[1:]) + "\n")
                    for s, v in rows:
                        fh.write(" ".join([str(s)] + [str(v)] * (len(bend.TALLY) - 1)) + "\n")
            write(100, [(100, 1), (110, 2), (120, 3), (130, 4)])
            write(115, [(120, 30), (130, 40), (140, 50)])
            rows = bend.tallies(d)
            self.assertEqual([int(r["step"]) for r in rows], [100, 110, 120, 130, 140])
            self.assertEqual([r["chips"] for r in rows], [1, 2, 30, 40, 50])

    def test_w_columns(self):
        p = dict(BASE)
        dt, s0, _ = bend.steps(p)
        self.assertAlmostEqual(dt, 5e-5 / 150)
        self.assertEqual(s0, 100000 + 1000000)
        rows = [row(s0, 1.0, 0.0), row(s0 + 3000, 0.9, 0.05, fines=0.01, mass=0.93)]
        ser = bend.series(p, rows)
        self.assertEqual(ser[0]["time"], 0.0)
        self.assertAlmostEqual(ser[1]["time"], 3000 * dt)
        # broken off the originals wherever it went: 1 - 0.9 - 0.05
        self.assertAlmostEqual(ser[1]["W"], 0.05)
        # fines + pieces in the pipe: 0.01 + (0.93 - 0.9)
        self.assertAlmostEqual(ser[1]["W_inPipe"], 0.04)


class Stability(unittest.TestCase):
    def test_hooke_moduli_give_kn_to_both_pairs(self):
        y1, y2, ypp, ypw = bend.hooke_moduli(BASE)
        d, m = BASE["d"], BASE["rhoP"] * math.pi * BASE["d"] ** 3 / 6
        c = 1 - bend.POISSON ** 2
        self.assertAlmostEqual(1 / (c / y1 + c / y1), ypp, delta=1e-9 * ypp)
        self.assertAlmostEqual(bend.hooke_k(d / 4, m / 2, ypp), BASE["kn"], places=9)
        self.assertAlmostEqual(bend.hooke_k(d / 2, m, 1 / (c / y1 + c / y2)), BASE["kn"], places=9)

    def test_default_step_resolves_the_smallest_pieces_and_the_periodic_one_not(self):
        ratio, dmin, m = bend.stability(BASE)
        self.assertAlmostEqual(m, 1123 * math.pi * 1e-12 / 6)
        self.assertGreaterEqual(ratio, bend.STEPS_PER_CONTACT)
        r10, _, _ = bend.stability(dict(BASE, nDemBend=10))
        self.assertLess(r10, 1.0)


if __name__ == "__main__":
    unittest.main()
