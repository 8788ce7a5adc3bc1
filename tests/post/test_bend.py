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

    def test_the_default_cut_allows_the_periodic_step_down_to_half_size_mothers(self):
        # dCut 2 mm: no piece is kept, the smallest body is a mother shrunk
        # to d/2; the default nDemBend 15 resolves a pair of them
        ratio, dmin, _ = bend.stability(dict(BASE, dCut=2e-3, nDemBend=15))
        self.assertAlmostEqual(dmin, 1.4e-3)
        self.assertGreaterEqual(ratio, bend.STEPS_PER_CONTACT)
        ratio, dmin, _ = bend.stability(dict(BASE, dCut=1e-3, nDemBend=15))
        self.assertAlmostEqual(dmin, 1e-3)
        self.assertGreaterEqual(ratio, bend.STEPS_PER_CONTACT)
        r, _, _ = bend.stability(dict(BASE, dCut=1e-4, nDemBend=15))
        self.assertLess(r, bend.STEPS_PER_CONTACT)

    def test_fines_pieces_from_the_event_log_add_up_to_its_fines(self):
        rho, d0 = 1123.0, 2.8e-3

        def m(d):
            return rho * math.pi * d ** 3 / 6

        def ev(mech, d0, ds, npieces, fines, vs=10.0):
            return {"mechanism": mech, "d0": d0, "ds": ds, "nPieces": npieces,
                    "fines": fines, "vs": vs, "step": 1}
        # a chip below the cut (eq. 13 at 10 m/s: 1.11 mm)
        ds = (2e-4 * rho * 100 * d0 ** 4) ** (1 / 3)
        chip = ev("chipping", d0, ds, 0, m(ds))
        # a fragmentation all below the cut (eq. 14 at 15 m/s: 1.05 mm): the
        # mother leaves as fines, floor((d0/ds)^3) fragments and a remainder
        df = d0 * math.sqrt(2e-4 * rho * 225 * d0)
        frag = ev("fragmentation", 2.5e-3, df, 0, m(2.5e-3), vs=15.0)
        # a kept fragmentation whose remainder alone is fines
        rem = ev("fragmentation", d0, 2.1e-3, 2, m(0.9e-3), vs=30.0)
        kept = ev("chipping", d0, 2.2e-3, 1, 0.0)
        drop = {"mechanism": "dropped", "d0": d0, "ds": 0, "nPieces": 0, "fines": 0,
                "vs": 5.0, "step": 1}
        pcs = bend.fines_pieces([chip, frag, rem, kept, drop], rho)
        n_frag = int((2.5e-3 / df) ** 3)
        self.assertEqual(len(pcs), 1 + n_frag + 1 + 1)
        self.assertAlmostEqual(pcs[0][0], ds, delta=1e-12)
        self.assertTrue(all(abs(p[0] - df) < 1e-15 for p in pcs[1:1 + n_frag]))
        self.assertLess(pcs[1 + n_frag][0], df)
        self.assertAlmostEqual(pcs[-1][0], 0.9e-3, delta=1e-12)
        total = chip["fines"] + frag["fines"] + rem["fines"]
        self.assertAlmostEqual(sum(p[1] for p in pcs), total, delta=1e-14 * total)

    def test_size_distribution_holds_the_particles_and_the_fines(self):
        d0 = 2.8e-3
        dem = [(2.8e-3, 4.0), (2.7e-3, 3.0), (1.4e-3, 1.0)]
        fines = [(1.1e-3, 1.5), (0.7e-3, 0.5)]
        rows = bend.size_distribution(d0, dem, fines)
        self.assertEqual(len(rows), len(bend.SIZE_EDGES) - 1)
        self.assertEqual(sum(r[2] for r in rows), 5)
        self.assertEqual(sum(r[4] for r in rows), 3)
        self.assertEqual(sum(r[5] for r in rows), 2)
        self.assertAlmostEqual(sum(r[3] for r in rows), 1.0)
        self.assertAlmostEqual(sum(r[6] for r in rows), 2.0 / 10.0)
        # x = 1 (the initial size) falls in the last bin, 0.25 and 0.39 in theirs
        self.assertEqual(rows[-1][4], 1)
        b = [r for r in rows if r[0] <= 1.1e-3 / d0 < r[1]][0]
        self.assertEqual((b[4], b[5]), (0, 1))
        self.assertAlmostEqual(b[6], 0.15)
        self.assertEqual(bend.size_distribution(d0, [], []), [[a, min(b, 1.0), 0, 0.0, 0, 0, 0.0]
                                                             for a, b in zip(bend.SIZE_EDGES,
                                                                             bend.SIZE_EDGES[1:])])


if __name__ == "__main__":
    unittest.main()
