"""Honest runs: the case copy carries no old outputs, caseParameters is
validated before anything runs, the run record refuses outputs made with
other parameters and sets half-written writes aside, a run that computed
nothing cannot pass its coverage check, and post-processing takes the
particle and fluid properties from the case that ran."""
import math
import os
import shutil
import subprocess

import numpy as np

from tests.post import _util
from granularpost import caseio, casecopy, parameters, pipeline, runrecord
from granularpost import synthetic as S

SCHEMA = os.path.join(_util.ROOT, "tutorials", "pneumaticConveying", "caseParameters.schema")
VERTICAL = os.path.join(_util.ROOT, "tutorials", "pneumaticConveying", "verticalPipe")
TRAILER = "// " + "*" * 73 + " //\n"


def pollute(case):
    """What ./Allrun leaves in a case directory."""
    for d in ("0.5", "1", "processor0/0", "postProcessing/x", "DEM/post", "DEM/restart",
              "constant/polyMesh", "results", "runRecord", "run-air"):
        os.makedirs(os.path.join(case, d), exist_ok=True)
        with open(os.path.join(case, d, "f"), "w") as fh:
            fh.write("old output\n")
    for f in ("log.voidFractionPimpleFoam", "log.liggghts", "DEM/in.params", "0/C"):
        with open(os.path.join(case, f), "w") as fh:
            fh.write("old output\n")


def tree(d):
    return sorted(os.path.relpath(os.path.join(r, f), d) for r, _, fs in os.walk(d) for f in fs)


class TestCaseCopy(_util.TmpDirCase):
    def _case(self, root):
        case = os.path.join(root, "tutorials", "pipe")
        for rel in ("Allrun", "caseParameters", "0/U", "system/controlDict", "DEM/in.liggghts"):
            os.makedirs(os.path.dirname(os.path.join(case, rel)), exist_ok=True)
            with open(os.path.join(case, rel), "w") as fh:
                fh.write("source %s\n" % rel)
        return case

    def test_git_copy_takes_tracked_files_only(self):
        repo = os.path.join(self.tmp, "repo")
        case = self._case(repo)
        git = ["git", "-C", repo, "-c", "user.name=t", "-c", "user.email=t@t"]
        subprocess.run(["git", "init", "-q", repo], check=True)
        subprocess.run(git + ["add", "."], check=True)
        subprocess.run(git + ["commit", "-qm", "case"], check=True)
        src = tree(case)
        pollute(case)
        self.assertGreater(len(tree(case)), len(src) + 10)
        dst = os.path.join(self.tmp, "copy")
        self.assertEqual(casecopy.copy_case(case, dst), "git")
        self.assertEqual(tree(dst), src)
        with open(os.path.join(dst, "0", "U")) as fh:
            self.assertEqual(fh.read(), "source 0/U\n")

    def test_plain_copy_leaves_outputs_out(self):
        case = self._case(os.path.join(self.tmp, "unpacked"))
        src = tree(case)
        pollute(case)
        dst = os.path.join(self.tmp, "copy")
        self.assertEqual(casecopy.copy_case(case, dst), "cleaned")
        self.assertEqual(tree(dst), src)

    def test_refuses_existing_destination(self):
        case = self._case(self.tmp)
        with self.assertRaises(FileExistsError):
            casecopy.copy_case(case, case)

    def test_tutorial_copy_is_a_fresh_clone(self):
        # the suite's own tutorial, copied the way every test copies it
        dst = os.path.join(self.tmp, "vp")
        casecopy.copy_case(VERTICAL, dst)
        for out in ("0.1", "1", "DEM/post", "DEM/restart", "log.voidFractionPimpleFoam",
                    "results", "constant/polyMesh", "runRecord"):
            self.assertFalse(os.path.exists(os.path.join(dst, out)), out)
        self.assertTrue(os.path.isfile(os.path.join(dst, "caseParameters")))


class TestParameters(_util.TmpDirCase):
    def check(self, edits=(), append=""):
        src = os.path.join(VERTICAL, "caseParameters")
        path = os.path.join(self.tmp, "caseParameters")
        shutil.copyfile(src, path)
        if edits:
            caseio.set_case_parameters(path, dict(edits))
        if append:
            with open(path, "a") as fh:
                fh.write(append)
        return parameters.validate(path, SCHEMA)

    def one_error(self, *must, **kw):
        _, err = self.check(**kw)
        self.assertEqual(len(err), 1, err)
        self.assertIn("caseParameters", err[0])
        for m in must:
            self.assertIn(m, err[0])
        return err[0]

    def test_tutorials_are_valid(self):
        for c in ("verticalPipe", "horizontalPipe"):
            _, err = parameters.validate(os.path.join(os.path.dirname(VERTICAL), c,
                                                      "caseParameters"), SCHEMA)
            self.assertEqual(err, [], c)

    def test_misspelt_key_is_named_with_its_correction(self):
        e = self.one_error("rampStrat", "did you mean rampStart", append="rampStrat 3.5;\n")
        self.assertIn("unknown keyword", e)

    def test_duplicated_key(self):
        self.one_error("restitution", "twice", "'0.9'", "'0.3'",
                       append="restitution 0.9;\nrestitution 0.3;\n")

    def test_non_numeric(self):
        self.one_error("Ugas", "fast", "not a number", edits={"Ugas": "fast"})

    def test_out_of_range(self):
        for key, bad in (("d", "0"), ("rhoP", "-1"), ("rhoF", "0"), ("nuF", "0"),
                         ("nParticles", "0"), ("nDem", "0"), ("friction", "-0.1"),
                         ("restitution", "0"), ("restitution", "1.5"), ("kn", "0")):
            e = self.one_error(key, bad, "out of range", edits={key: bad})
            self.assertIn("allowed", e)

    def test_integer_and_word(self):
        self.one_error("nDem", "2.5", "not an integer", edits={"nDem": "2.5"})
        self.one_error("insertion", "heap", "bottomBed, inletBlock", edits={"insertion": "heap"})
        self.one_error("inclination", "120", "out of range", edits={"inclination": "120"})

    def test_too_many_particles(self):
        # the random insertion fills at most area fraction 0.45 of the
        # centres' region (0.9972 x 0.0372 m): 2711 particles of d 2.8 mm
        e = self.one_error("nParticles", "2712", "at most 2711", edits={"nParticles": "2712"})
        self.assertIn("more than fit", e)
        _, err = self.check(edits={"nParticles": "2711"})
        self.assertEqual(err, [])

    def test_ramp_without_steps(self):
        self.one_error("rampTop", "no step", append="rampStart 3.5;\nrampTop 14;\n")
        self.one_error("rampStep", "without rampStart", append="rampStep 0.5;\n")

    def test_pressure_average_inside_run(self):
        self.one_error("pAverageFrom", "not inside the run", append="pAverageFrom 4;\n")

    def test_missing_required(self):
        path = os.path.join(self.tmp, "caseParameters")
        with open(os.path.join(VERTICAL, "caseParameters")) as fh:
            txt = "\n".join(l for l in fh.read().split("\n") if not l.startswith("Ugas"))
        with open(path, "w") as fh:
            fh.write(txt)
        _, err = parameters.validate(path, SCHEMA)
        self.assertTrue(any("Ugas missing" in e for e in err), err)

    def test_command_line_exit_code(self):
        path = os.path.join(self.tmp, "caseParameters")
        shutil.copyfile(os.path.join(VERTICAL, "caseParameters"), path)
        with open(path, "a") as fh:
            fh.write("Ugas 15;\n")
        env = dict(os.environ)
        r = subprocess.run([_util.PY, "-m", "granularpost.parameters", "check", path,
                            "--schema", SCHEMA], capture_output=True, text=True, env=env)
        self.assertEqual(r.returncode, 2)
        self.assertIn("keyword Ugas given twice", r.stderr)


def write_time(case, name, fields=("U", "p", "voidfraction", "phi"), cut=None, restart=True):
    d = os.path.join(case, name)
    os.makedirs(os.path.join(d, "uniform"), exist_ok=True)
    with open(os.path.join(d, "uniform", "time"), "w") as fh:
        fh.write("value %s;\n" % name + TRAILER)
    for f in fields:
        with open(os.path.join(d, f), "w") as fh:
            fh.write("FoamFile {}\ninternalField uniform 0;\n" + ("" if f == cut else TRAILER))
    if restart:
        os.makedirs(os.path.join(case, "DEM", "restart"), exist_ok=True)
        with open(os.path.join(case, "DEM", "restart", "liggghts.restart." + name), "w") as fh:
            fh.write("binary")


class TestRunRecord(_util.TmpDirCase):
    def setUp(self):
        super().setUp()
        self.case = os.path.join(self.tmp, "vp")
        casecopy.copy_case(VERTICAL, self.case)
        self.msgs = []

    def prepare(self, end=1.0):
        return runrecord.prepare(self.case, SCHEMA, end, 5e-5, log=self.msgs.append)

    def segment(self, t0, t1):
        runrecord._append_segment_line(self.case, "start %g now" % t0)
        for k in range(1, int(round((t1 - t0) / 0.5)) + 1):
            write_time(self.case, "%g" % (t0 + 0.5 * k))
        return runrecord.finish(self.case, t0, 1.0, 5e-5, 0, log=self.msgs.append)

    def test_fresh_resume_complete(self):
        self.assertEqual(self.prepare(), ("fresh", 0.0))
        self.assertEqual(self.segment(0.0, 0.5), 1)   # stopped short of endTime
        self.assertEqual(self.prepare(), ("resume", 0.5))
        self.assertEqual(self.segment(0.5, 1.0), 0)
        self.assertEqual(self.prepare(), ("complete", 1.0))
        ok, msg = runrecord.coverage(self.case, 1.0, 5e-5)
        self.assertTrue(ok, msg)
        self.assertIn("20000 fluid steps computed in 2 segments", msg)

    def test_changed_parameter_is_refused_and_named(self):
        self.prepare()
        self.segment(0.0, 0.5)
        caseio.set_case_parameters(os.path.join(self.case, "caseParameters"), {"Ugas": 19})
        self.assertEqual(self.prepare()[0], "refuse")
        self.assertTrue(any("Ugas 14 -> 19" in m for m in self.msgs), self.msgs)
        self.assertTrue(any("-fresh" in m for m in self.msgs))
        # nothing of the earlier run was touched
        self.assertTrue(os.path.isdir(os.path.join(self.case, "0.5")))

    def test_changed_dictionary_is_refused(self):
        self.prepare()
        self.segment(0.0, 0.5)
        p = os.path.join(self.case, "constant", "couplingProperties")
        with open(p) as fh:
            txt = fh.read()
        with open(p, "w") as fh:
            fh.write(txt.replace("dragModel           DiFelice;", "dragModel ErgunWenYu;"))
        self.assertEqual(self.prepare()[0], "refuse")
        self.assertTrue(any("couplingProperties" in m for m in self.msgs))
        self.assertTrue(any("ErgunWenYu" in m for m in self.msgs))

    def test_end_time_may_change_on_resume(self):
        self.prepare()
        self.segment(0.0, 0.5)
        caseio.set_case_parameters(os.path.join(self.case, "caseParameters"), {"endTime": 2})
        self.assertEqual(self.prepare(end=2.0), ("resume", 0.5))

    def test_outputs_past_end_time_are_refused(self):
        self.prepare()
        self.segment(0.0, 1.0)
        self.assertEqual(self.prepare(end=0.02)[0], "refuse")
        self.assertTrue(any("past endTime" in m for m in self.msgs))

    def test_unrecorded_outputs_are_refused(self):
        write_time(self.case, "0.5")
        self.assertEqual(self.prepare()[0], "refuse")
        self.assertTrue(any("not recorded" in m for m in self.msgs))

    def test_half_written_time_is_set_aside(self):
        self.prepare()
        runrecord._append_segment_line(self.case, "start 0 now")
        write_time(self.case, "0.5")
        write_time(self.case, "1", cut="p")           # killed while writing p
        self.assertEqual(self.prepare(end=2.0), ("resume", 0.5))
        self.assertFalse(os.path.exists(os.path.join(self.case, "1")))
        kept = os.path.join(self.case, "runRecord", "incomplete", "1", "p")
        self.assertTrue(os.path.isfile(kept))
        self.assertTrue(any("incomplete write (p cut short" in m for m in self.msgs), self.msgs)
        # the killed segment is closed at the write it resumes from
        segs = runrecord.read_segments(self.case)
        self.assertEqual(segs[-1][:3], [0.0, 0.5, 10000])
        self.assertEqual(segs[-1][3], "interrupted")

    def test_resume_from_an_earlier_write_supersedes(self):
        self.prepare()
        self.segment(0.0, 1.0)
        # the write at 1.0 set aside: resumed from 0.5 and run again
        runrecord._append_segment_line(self.case, "start 0.5 now")
        runrecord._append_segment_line(self.case, "end 1 10000 complete")
        ok, msg = runrecord.coverage(self.case, 1.0, 5e-5)
        self.assertTrue(ok, msg)
        self.assertIn("0-0.5 s (10000 steps, resumed earlier), 0.5-1 s", msg)
        # a failed first attempt followed by a fresh one from 0
        runrecord._append_segment_line(self.case, "start 0 now")
        runrecord._append_segment_line(self.case, "end 1 20000 complete")
        ok, msg = runrecord.coverage(self.case, 1.0, 5e-5)
        self.assertTrue(ok, msg)
        self.assertIn("in 1 segment:", msg)

    def test_zero_step_run_cannot_pass(self):
        self.prepare()
        runrecord._append_segment_line(self.case, "start 0 now")
        self.assertEqual(runrecord.finish(self.case, 0.0, 1.0, 5e-5, 0, log=self.msgs.append), 1)
        self.assertTrue(any("advanced 0 fluid steps" in m for m in self.msgs))
        ok, msg = runrecord.coverage(self.case, 1.0, 5e-5)
        self.assertFalse(ok)
        ok, msg = runrecord.coverage(os.path.join(self.tmp, "nothing"), 1.0, 5e-5)
        self.assertFalse(ok)
        self.assertIn("nothing was computed", msg)


class TestRunRecordParallel(_util.TmpDirCase):
    """A decomposed case (nProcs 2): its writes are the processor
    directories', the case's own time directories reconstructions of them."""

    def setUp(self):
        super().setUp()
        self.case = os.path.join(self.tmp, "vp")
        casecopy.copy_case(VERTICAL, self.case)
        caseio.set_case_parameters(os.path.join(self.case, "caseParameters"), {"nProcs": 2})
        self.msgs = []

    def prepare(self, end=1.0):
        out = runrecord.prepare(self.case, SCHEMA, end, 5e-5, log=self.msgs.append)
        # decomposePar, after a fresh start's prepare
        for p in ("processor0", "processor1"):
            os.makedirs(os.path.join(self.case, p, "0"), exist_ok=True)
        return out

    def write(self, name, cut=None, reconstruct=True):
        """One parallel write: both processors, the DEM restart, and (after
        reconstructPar) the case's own time directory."""
        write_time(os.path.join(self.case, "processor0"), name, restart=False)
        write_time(os.path.join(self.case, "processor1"), name, cut=cut, restart=False)
        os.makedirs(os.path.join(self.case, "DEM", "restart"), exist_ok=True)
        with open(os.path.join(self.case, "DEM", "restart", "liggghts.restart." + name), "w") as fh:
            fh.write("binary")
        if reconstruct:
            write_time(self.case, name, restart=False)

    def test_resume_reads_the_processor_directories(self):
        from granularpost import pipecase
        self.assertEqual(self.prepare(), ("fresh", 0.0))
        # written by pipecase after the record was made: no change to refuse
        values, _ = parameters.validate(os.path.join(self.case, "caseParameters"), SCHEMA)
        with open(os.path.join(self.case, "system", "decomposeParDict"), "w") as fh:
            fh.write(pipecase.decompose_par_dict(values))
        runrecord._append_segment_line(self.case, "start 0 now")
        # killed after the write at 0.5, before reconstructPar
        self.write("0.5", reconstruct=False)
        self.assertEqual(self.prepare(), ("resume", 0.5))
        self.assertEqual(runrecord.read_segments(self.case)[-1][1:], [0.5, 10000, "interrupted"])
        runrecord._append_segment_line(self.case, "start 0.5 now")
        self.write("1")
        self.assertEqual(runrecord.finish(self.case, 0.5, 1.0, 5e-5, 0, log=self.msgs.append), 0)
        self.assertEqual(self.prepare(), ("complete", 1.0))
        ok, msg = runrecord.coverage(self.case, 1.0, 5e-5)
        self.assertTrue(ok, msg)

    def test_half_written_processor_time_is_set_aside_with_its_reconstruction(self):
        self.prepare()
        runrecord._append_segment_line(self.case, "start 0 now")
        self.write("0.5")
        self.write("1", cut="p")                      # processor1 killed while writing p
        self.assertEqual(self.prepare(end=2.0), ("resume", 0.5))
        for p in ("processor0", "processor1"):
            self.assertFalse(os.path.exists(os.path.join(self.case, p, "1")))
            self.assertTrue(os.path.isdir(os.path.join(self.case, "runRecord", "incomplete", p, "1")))
        self.assertFalse(os.path.exists(os.path.join(self.case, "1")))
        self.assertTrue(any("processor1/p cut short" in m for m in self.msgs), self.msgs)

    def test_cut_short_reconstruction_is_removed(self):
        self.prepare()
        runrecord._append_segment_line(self.case, "start 0 now")
        self.write("0.5")
        os.remove(os.path.join(self.case, "0.5", "U"))  # reconstructPar killed
        self.assertEqual(self.prepare(end=2.0), ("resume", 0.5))
        self.assertFalse(os.path.exists(os.path.join(self.case, "0.5")))
        self.assertTrue(os.path.isdir(os.path.join(self.case, "processor1", "0.5")))


class TestParallelRefusals(_util.TmpDirCase):
    """nProcs is checked before anything runs, naming caseParameters and
    the key: above the cells along the pipe, or with a serial-only fix."""

    def setUp(self):
        super().setUp()
        self.case = os.path.join(self.tmp, "vp")
        casecopy.copy_case(VERTICAL, self.case)
        self.path = os.path.join(self.case, "caseParameters")

    def test_more_ranks_than_cells(self):
        caseio.set_case_parameters(self.path, {"nProcs": 251})
        _, err = parameters.validate(self.path, SCHEMA)
        self.assertTrue(any("keyword nProcs value 251" in e and "nCellsX 250" in e
                            and e.startswith(self.path) for e in err), err)
        caseio.set_case_parameters(self.path, {"nProcs": 250})
        self.assertEqual(parameters.validate(self.path, SCHEMA)[1], [])

    def test_breakage_is_refused_in_parallel(self):
        from granularpost import pipecase
        with open(os.path.join(self.case, "DEM", "in.liggghts"), "a") as fh:
            fh.write("# fix old all breakage/ghadiri (a comment: not used)\n"
                     "fix             brk all breakage/ghadiri file DEM/post/events.txt\n")
        values, _ = parameters.validate(self.path, SCHEMA)
        self.assertEqual(pipecase.check_parallel(self.case, values), [])   # nProcs 1: fine
        values["nProcs"] = 2
        err = pipecase.check_parallel(self.case, values)
        self.assertEqual(len(err), 1, err)
        self.assertIn("caseParameters: keyword nProcs value 2", err[0])
        self.assertIn("DEM/in.liggghts", err[0])
        self.assertIn("breakage/ghadiri", err[0])
        with self.assertRaises(ValueError):
            pipecase.prepare(self.case, values)

    def test_decomposition_along_the_pipe(self):
        from granularpost import pipecase
        values, _ = parameters.validate(self.path, SCHEMA)
        values["nProcs"] = 3
        txt = pipecase.decompose_par_dict(values)
        self.assertIn("numberOfSubdomains 3;", txt)
        self.assertIn("method          manual;", txt)
        self.assertIn('dataFile "cellDecomposition";', txt)

    def test_cell_ranks_whole_columns(self):
        """250 columns on 4 ranks: whole columns, 63/62/63/62, each rank's
        first column within half a column of the DEM's equal cut"""
        from granularpost import pipecase
        nx, L = 250, 1.0
        # two cells per column, centres at (i + 1/2) L / nx
        xs = [(i + 0.5) * L / nx for i in range(nx) for _ in range(2)]
        ranks = pipecase.cell_ranks(xs, L, nx, 4)
        self.assertEqual([ranks.count(k) // 2 for k in range(4)], [63, 62, 63, 62])
        for i in range(nx):
            self.assertEqual(ranks[2 * i], ranks[2 * i + 1])  # a column is never cut
        self.assertEqual(sorted(ranks), ranks)  # slabs in order along x
        for k in range(1, 4):
            first = ranks.index(k) // 2
            self.assertLessEqual(abs(first * L / nx - k * L / 4), 0.5 * L / nx + 1e-12)
        self.assertEqual(pipecase.cell_ranks(xs, L, nx, 1), [0] * len(xs))


class TestPostprocessReadsCase(_util.TmpDirCase):
    """d and rhoF of the case, not SPEC's 2.8 mm and 1.205 kg/m3."""

    def make(self, d, rho_f):
        params = dict(caseio.DEFAULT_PARAMETERS, nParticles=600, Ugas=14, pipeAxis="y",
                      pipeLength=1.0, pipeWidth=0.04, settleTime=0.0, d=d, rhoP=2000.0,
                      rhoF=rho_f)
        geom = caseio.Geometry(params)
        xa, xt = S.random_uniform(600, geom, seed=3)
        frames = []
        for k in range(12):
            fr = S.make_frame(geom, xa, xt, vaxial=2.0, step=100 * k)
            frames.append(fr)
        case = os.path.join(self.tmp, "d%g_rho%g" % (d, rho_f))
        S.write_case(case, params, frames, dt=1e-4)
        # a kinematic pressure p/rhoF = 10 (1 - x) m2/s2
        S.write_fluid(case, geom, [0.001], lambda x, t: 10.0 * (1 - x) * rho_f, rho=rho_f)
        return case, geom

    def test_alpha_profile_and_pressure_follow_the_case(self):
        out = {}
        for d, rho_f in ((2.8e-3, 1.205), (2.0e-3, 1000.0)):
            case, geom = self.make(d, rho_f)
            c = pipeline.Case(case)
            self.assertEqual(c.geom.d, d)
            prof = pipeline.concentration_step(c, os.path.join(self.tmp, "o"), t_start=0.0)
            pr = pipeline.pressure_step(c, os.path.join(self.tmp, "o"), t_start=0.0)
            vp = math.pi / 6 * d ** 3
            phi = 600 * vp / (1.0 * 0.04 * d)
            out[d] = (float(np.mean(prof["phi"])), pr["p_mean"][0])
            self.assertAlmostEqual(np.mean(prof["phi"]), phi, delta=1e-9 * phi + 1e-12)
            self.assertAlmostEqual(c.geom.alpha_of(600), phi / 0.64, places=12)
            # the pressure in Pa: p/rhoF scaled back by the case's rhoF
            np.testing.assert_allclose(pr["p_mean"], 10.0 * (1 - pr["x"]) * rho_f, rtol=1e-8)
        # the two cases differ by the factors their parameters imply
        self.assertAlmostEqual(out[2.0e-3][0] / out[2.8e-3][0], (2.0 / 2.8) ** 2, places=9)
        self.assertAlmostEqual(out[2.0e-3][1] / out[2.8e-3][1], 1000 / 1.205, places=6)

    def test_metrics_json_has_units(self):
        from granularpost import metrics
        case, _ = self.make(2.0e-3, 1000.0)
        pipeline.postprocess(case, log=lambda *a: None)
        scene, m = metrics.read(case)
        self.assertEqual(scene, "conveying")
        for name, unit in (("Q", "kg/s"), ("Qstar", "-"), ("tSteady", "s"), ("dp", "Pa"),
                           ("phiProfile", "-"), ("regime", "-")):
            self.assertEqual(m[name]["unit"], unit, name)
        # 600 particles moving at 2 m/s in a 1 m pipe: Q = N m v / L
        mass = 2000.0 * math.pi / 6 * 2.0e-3 ** 3
        # (dumps hold masses to 10 digits)
        self.assertAlmostEqual(m["Q"]["value"] / (600 * mass * 2.0 / 1.0), 1.0, places=9)
        self.assertAlmostEqual(m["Qstar"]["value"], 2.0 / 14, places=9)

    def test_missing_physical_key_is_named(self):
        case, _ = self.make(2.8e-3, 1.205)
        p = os.path.join(case, "caseParameters")
        with open(p) as fh:
            txt = "\n".join(l for l in fh.read().split("\n") if not l.startswith("rhoF"))
        with open(p, "w") as fh:
            fh.write(txt)
        with self.assertRaises(KeyError) as cm:
            pipeline.Case(case)
        self.assertIn("rhoF", str(cm.exception))
        self.assertIn("caseParameters", str(cm.exception))


if __name__ == "__main__":
    import unittest
    unittest.main()
