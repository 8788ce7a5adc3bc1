"""The fluidized-bed check's weight share: the fluid's z force on the
particles over their weight, from the coupling's per-step totals of every
run segment (a killed segment's rows past the next segment's start were
redone by it and are not counted twice)."""
import math
import os

from tests.post import _util

from granularpost import fluidizedbed as fb

P = {"rhoP": 2500.0, "d": 1e-3, "averageFrom": 1.0}
MG = 2500.0 * math.pi * 1e-9 / 6 * 9.81


def write_segment(run, start, rows):
    d = os.path.join(run, "postProcessing", "coupling")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "momentum_%g.dat" % start), "w") as fh:
        fh.write("# time Ffluid(3) Fparticles(3) Pfluid(3) Pparticles(3) nParticles "
                 "nClippedCells\n")
        for t, share in rows:
            fz = share * 100 * MG
            fh.write("%g 0 0 %.17g 0 0 %.17g 0 0 0 0 0 0 100 0\n" % (t, -fz, fz))


def write_gravity(run, g):
    os.makedirs(os.path.join(run, "constant"), exist_ok=True)
    with open(os.path.join(run, "constant", "g"), "w") as fh:
        fh.write("FoamFile { version 2.0; format ascii; class uniformDimensionedVectorField; "
                 "object g; }\ndimensions [0 1 -2 0 0 0 0];\nvalue (0 0 -%.17g);\n" % g)


class WeightShare(_util.TmpDirCase):
    def setUp(self):
        super().setUp()
        write_gravity(self.tmp, 9.81)

    def test_gravity_of_the_run(self):
        # the same forces against half the gravity carry twice the share
        write_segment(self.tmp, 0, [(1.0, 1.0), (1.5, 1.0)])
        write_gravity(self.tmp, 4.905)
        self.assertAlmostEqual(fb.weight_share(self.tmp, P), 2.0, places=12)

    def test_no_totals(self):
        self.assertIsNone(fb.weight_share(self.tmp, P))

    def test_mean_after_average_from(self):
        # before averageFrom the bed is still settling (share 0.5): not counted
        write_segment(self.tmp, 0, [(0.5, 0.5), (1.0, 1.0), (1.5, 0.98), (2.0, 1.02)])
        self.assertAlmostEqual(fb.weight_share(self.tmp, P), 1.0, places=12)

    def test_restart_overlap_counted_once(self):
        # segment 1 killed at 2.5 s after its last write at 2.0 s; segment 2
        # redoes 2.0-2.5 s. Only segment 2's rows count from 2.0 s on.
        write_segment(self.tmp, 0, [(1.0, 0.9), (1.5, 0.9), (2.0, 0.0), (2.5, 0.0)])
        write_segment(self.tmp, 2, [(2.0, 0.8), (2.5, 0.8)])
        self.assertAlmostEqual(fb.weight_share(self.tmp, P), (0.9 + 0.9 + 0.8 + 0.8) / 4,
                               places=12)
