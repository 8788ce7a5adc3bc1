"""Trade-study tool: the numerics each setting value implies (against hand
calculations), errors against the reference, Pareto front and the cheapest
value within limits, and the whole command on a fake case whose 'solver'
has a known error law and cost."""
import json
import math
import os
import stat
import subprocess

from tests.post import _util
from granularpost import csvio, tradestudy as T

TRADE = os.path.join(_util.TOOLS, "trade_study.py")
PARAMS = {"d": 2.8e-3, "rhoP": 1123.0, "kn": 5000.0, "dtFluid": 1e-4, "nDem": 20,
          "Ugas": 14.0, "pipeLength": 1.0, "nCellsY": 250, "pipeWidth": 0.04}

# fake Allrun: flow rate 1 + 1/nDem^2 (converges as the DEM step shrinks),
# profile phi_i = 0.1 (1 + 0.5/nDem) on 4 strips, cost 2 nDem s
FAKE_ALLRUN = r"""#!/bin/bash
n=$(sed -n 's/^nDem *\([0-9]*\);.*/\1/p' caseParameters)
mkdir -p results
q=$(awk -v n=$n 'BEGIN{printf "%.12g", 1 + 1/(n*n)}')
phi=$(awk -v n=$n 'BEGIN{printf "%.12g", 0.1*(1 + 0.5/n)}')
cat > results/summary.json <<EOF
{"steady_state": {"mean": $q, "se": 0.001}, "pressure": {"dp_inlet_outlet": 500}}
EOF
{ echo "# profile"; echo "x,phi"; for x in 1 2 3 4; do echo "$x,$phi"; done; } > results/concentration_profile.csv
cpu=$((2 * n))
echo "Coupling timing (max over ranks) after 10 coupling steps, wall $((3 * n)) s, cpu (all ranks) $cpu s:" > log.voidFractionPimpleFoam
"""


class EditsTest(_util.TmpDirCase):
    def test_contact_time(self):
        m = 1123.0 * math.pi / 6 * 2.8e-3 ** 3
        self.assertAlmostEqual(T.contact_time(PARAMS), math.pi * math.sqrt(m / 2 / 5000.0),
                               places=12)

    def test_dem_step_fraction(self):
        tc = T.contact_time(PARAMS)
        for frac in (5, 20, 50, 200):
            e = T.edits_for("demStep", str(frac), PARAMS)
            # at least as fine as asked, and the next coarser whole number is not
            self.assertLessEqual(1e-4 / e["nDem"], tc / frac * (1 + 1e-12))
            self.assertGreater(1e-4 / (e["nDem"] - 1) if e["nDem"] > 1 else 1, tc / frac)

    def test_stiffness_keeps_fraction(self):
        frac0 = T.contact_time(PARAMS) / (1e-4 / 20)
        for kn in (1e3, 1e4, 1e5):
            e = T.edits_for("stiffness", str(kn), PARAMS)
            tc = T.contact_time(dict(PARAMS, kn=kn))
            self.assertEqual(float(e["kn"]), kn)
            self.assertGreaterEqual(tc / (1e-4 / e["nDem"]), frac0 * (1 - 1e-9))
            self.assertLess(tc / (1e-4 / (e["nDem"] - 1)), frac0)

    def test_courant_and_dem_per_fluid(self):
        e = T.edits_for("courant", "0.5", PARAMS)
        dtd = 1e-4 / 20
        self.assertEqual(e["nDem"], round(0.5 * 0.004 / 14 / dtd))
        self.assertAlmostEqual(float(e["dtFluid"]), e["nDem"] * dtd, places=15)
        e = T.edits_for("demPerFluid", "40", PARAMS)
        self.assertEqual((e["nDem"], float(e["dtFluid"])), (40, 40 * dtd))
        with self.assertRaises(T.SettingError):
            T.edits_for("demPerFluid", "2.5", PARAMS)

    def test_cell_size(self):
        e = T.edits_for("cellSize", "2", PARAMS)
        self.assertEqual((e["nCellsX"], e["nCellsY"]), (20, 500))
        with self.assertRaises(T.SettingError) as cm:
            T.edits_for("cellSize", "3", PARAMS)
        self.assertIn("does not divide", str(cm.exception))

    def test_bad_names_list_valid_ones(self):
        with self.assertRaises(T.SettingError) as cm:
            T.edits_for("dtDem", "1", PARAMS)
        self.assertIn("demStep", str(cm.exception))
        with self.assertRaises(T.SettingError) as cm:
            T.edits_for("voidFraction", "cloud", PARAMS)
        self.assertIn("centre, neighbourhood, divided", str(cm.exception))
        with self.assertRaises(T.SettingError) as cm:
            T.edits_for("courant", "0.5", {"dtFluid": 1e-4, "nDem": 2}, "caseX")
        self.assertIn("caseX", str(cm.exception))
        self.assertIn("Ugas", str(cm.exception))

    def test_categorical_edit_writes_coupling_file(self):
        case = os.path.join(self.tmp, "c")
        os.makedirs(os.path.join(case, "constant"))
        with open(os.path.join(case, "caseParameters"), "w") as fh:
            fh.write("nDem 20;\n")
        with open(os.path.join(case, "constant", "couplingProperties"), "w") as fh:
            fh.write("voidFractionModel   neighbourhood;\nneighbourhoodCoeffs { minVoidFraction 0.3; }\n")
        T.apply_edits(case, T.edits_for("voidFraction", "divided", PARAMS))
        txt = open(os.path.join(case, "constant", "couplingProperties")).read()
        self.assertIn("voidFractionModel   divided;", txt)
        self.assertIn("neighbourhoodCoeffs { minVoidFraction 0.3; }", txt)


class ErrorsTest(_util.TmpDirCase):
    def test_conveying_errors(self):
        ref = {"Q": 2.0, "Q_se": 0.03, "profile": [1.0, 2.0], "dp": 100}
        m = {"Q": 2.1, "Q_se": 0.04, "profile": [1.0, 2.5], "dp": 90}
        e = T.errors("conveying", m, ref)
        self.assertEqual(sorted(e), ["QError", "QNoise", "dpError", "profileError"])
        self.assertAlmostEqual(e["QError"], 0.05)
        self.assertAlmostEqual(e["profileError"], 0.5 / math.sqrt(5))
        self.assertAlmostEqual(e["dpError"], 0.1)
        self.assertAlmostEqual(e["QNoise"], 0.05 / 2.0)
        # the metrics of archives written before (flowRate, flowRateSE,
        # pressureDrop) give the same errors
        old = {"flowRate": 2.0, "flowRateSE": 0.03, "profile": [1.0, 2.0], "pressureDrop": 100}
        self.assertEqual(T.errors("conveying", m, old), e)

    def test_pareto_and_choice(self):
        rows = [{"value": "a", "cpu": 10, "QError": 0.10, "profileError": 0.01},
                {"value": "b", "cpu": 20, "QError": 0.01, "profileError": 0.01},
                {"value": "c", "cpu": 30, "QError": 0.02, "profileError": 0.01},
                {"value": "d", "cpu": 40, "QError": 0.0, "profileError": 0.0}]
        self.assertEqual(T.pareto(rows, err="QError"), ["a", "b", "d"])
        self.assertEqual(T.cheapest_within(rows, {"QError": 0.02})["value"], "b")
        self.assertIsNone(T.cheapest_within(rows, {"QError": -1}))


class CostTest(_util.TmpDirCase):
    def log(self, name, t0, t1, report=None):
        lines = ["Progress: t = %g s (0 %%), wall 0 s, ETA 0 s, continuity 0" % t0,
                 "Progress: t = %g s (60 %%), wall 240 s, ETA 9 s, continuity 0" % t1]
        if report:
            lines.append("Coupling timing (max over ranks) after 20 coupling steps, wall "
                         "%g s, cpu (all ranks) %g s:" % report)
        with open(os.path.join(self.tmp, name), "w") as fh:
            fh.write("\n".join(lines) + "\n")

    def test_killed_segment_costed_at_the_reported_rate(self):
        # segment 1 killed at t = 3.05 s before its report; segment 2 resumed
        # from the write at 3.0 s and reported 100 CPU s for 2 s: 50 CPU s per
        # simulated second, so 3.05 s more are 152.5 CPU s (wall from the
        # killed segment's last progress line)
        self.log("log.voidFractionPimpleFoam.1", 0.0, 3.05)
        self.log("log.voidFractionPimpleFoam", 3.0, 5.0, report=(120, 100))
        cpu, wall, n = T.solver_cost(self.tmp, detail=True)
        self.assertAlmostEqual(cpu, 252.5, places=6)
        self.assertAlmostEqual(wall, 360.0, places=6)
        self.assertEqual(n, 1)
        self.assertEqual(T.solver_cost(self.tmp), (cpu, wall))

    def test_run_total_report_stands_alone(self):
        # the coupling carried the first segment's totals over the restart
        self.log("log.voidFractionPimpleFoam.1", 0.0, 3.05)
        self.log("log.voidFractionPimpleFoam", 3.0, 5.0, report=(400, 300))
        with open(os.path.join(self.tmp, "log.voidFractionPimpleFoam")) as fh:
            txt = fh.read().replace("(max over ranks)",
                                    "(max over ranks; run total over 2 segments)")
        with open(os.path.join(self.tmp, "log.voidFractionPimpleFoam"), "w") as fh:
            fh.write(txt)
        self.assertEqual(T.solver_cost(self.tmp, detail=True), (300.0, 400.0, 0))

    def test_no_report_at_all_is_no_cost(self):
        self.log("log.voidFractionPimpleFoam", 0.0, 3.05)
        self.assertIsNone(T.solver_cost(self.tmp))


class FailedCheckTest(_util.TmpDirCase):
    def test_validation_miss_still_counts(self):
        # a validation case exits 1 when its own target misses: its figures
        # are still the study's; a run with no figures stays failed
        import json
        rd = self.tmp
        with open(os.path.join(rd, "sweep_status.csv"), "w") as fh:
            fh.write("case,demPerFluid,status\ndemPerFluid5,5,done\n"
                     "demPerFluid20,20,failed\ndemPerFluid40,40,failed\n")
        for name, eps in (("demPerFluid5", 0.62), ("demPerFluid20", 0.6138)):
            d = os.path.join(rd, name, "run-A", "results")
            os.makedirs(d)
            with open(os.path.join(d, "metrics.json"), "w") as fh:
                json.dump({"porosity": eps}, fh)
        os.makedirs(os.path.join(rd, "demPerFluid40"))
        edits = {v: {"note": "n %s" % v} for v in ("5", "20", "40")}
        rows = T.collect(rd, "fluidizedBed", "demPerFluid", ["5", "20", "40"], "5", edits,
                         {"porosityError": 0.02})
        by = {r["value"]: r for r in rows}
        self.assertEqual(by["20"]["status"], "done")
        self.assertIn("check: FAIL", by["20"]["note"])
        self.assertAlmostEqual(by["20"]["porosityError"], (0.62 - 0.6138) / 0.62, places=9)
        self.assertEqual(by["40"]["status"], "failed")


class CommandTest(_util.TmpDirCase):
    def fake_template(self):
        """A case template whose Allrun is FAKE_ALLRUN."""
        tpl = os.path.join(self.tmp, "tpl")
        os.makedirs(tpl)
        with open(os.path.join(tpl, "caseParameters"), "w") as fh:
            fh.write("d 2.8e-3;\nrhoP 1123;\nkn 5000;\ndtFluid 1e-4;\nnDem 20;\n")
        with open(os.path.join(tpl, "Allrun"), "w") as fh:
            fh.write(FAKE_ALLRUN)
        os.chmod(os.path.join(tpl, "Allrun"), 0o755 | stat.S_IXUSR)
        return tpl

    def test_whole_command(self):
        tpl = self.fake_template()
        rd = os.path.join(self.tmp, "runs")
        cmd = [_util.PY, TRADE, "--template", tpl, "--scene", "conveying", "--setting",
               "demPerFluid", "--values", "2,5,10,50", "--run-dir", rd, "-j", "2"]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        table = os.path.join(rd, "trade_demPerFluid.csv")
        rows = {x["value"]: x for x in csvio.read_rows(table, canonical=False)}
        self.assertEqual(csvio.read_columns(table, canonical=False), [
            "value", "note", "status", "cpu", "wall", "speedup", "Q", "Q_se", "dp", "QError",
            "profileError", "dpError", "QNoise", "pareto", "chosen"])
        units = csvio.read_units(table)
        self.assertEqual(set(units), set(csvio.read_columns(table)))
        self.assertEqual((units["value"], units["cpu"], units["Q"], units["dp"],
                          units["QError"]), ("-", "s", "kg/s", "Pa", "-"))
        # reference = finest = 2 DEM steps per fluid step
        qref = 1 + 1 / 4.0
        for n in (2, 5, 10, 50):
            row = rows[str(n)]
            self.assertAlmostEqual(float(row["cpu"]), 2 * n)
            self.assertAlmostEqual(float(row["Q"]), 1 + 1.0 / n ** 2, places=5)
            self.assertAlmostEqual(float(row["QError"]),
                                   abs(1 + 1.0 / n ** 2 - qref) / qref, places=6)
            pe = abs((1 + 0.5 / n) - 1.25) / 1.25
            self.assertAlmostEqual(float(row["profileError"]), pe, places=6)
        # errors: 5 -> 16.8 % flow / 10 % profile; all coarser are worse:
        # nothing but the reference is within 2 % / 5 %
        self.assertEqual(rows["2"]["chosen"], "True")
        self.assertTrue(os.path.exists(os.path.join(rd, "trade_demPerFluid.png")))
        md = open(os.path.join(rd, "trade_demPerFluid.md")).read()
        self.assertIn("| 2 (ref) |", md)
        self.assertIn("| Q err % | profile err % | dp err % | Q noise % |", md)
        self.assertIn("with QError <= 2 %, profileError <= 5 %", md)
        # a re-run resumes: nothing is run again, the tables are the same
        r2 = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        self.assertEqual(r2.returncode, 0, r2.stderr)
        self.assertIn("4 done (skipped)", r2.stdout + r2.stderr)

    def test_archive_finishes_on_another_run_directory(self):
        tpl = self.fake_template()
        arch = os.path.join(self.tmp, "archive")

        def run(rd, values):
            cmd = [_util.PY, TRADE, "--template", tpl, "--scene", "conveying", "--setting",
                   "demPerFluid", "--values", values, "--run-dir", rd, "-j", "2",
                   "--archive", arch]
            return subprocess.run(cmd, capture_output=True, text=True, timeout=120)

        # the first machine finishes two values, the second the rest
        first = os.path.join(self.tmp, "runs1")
        r = run(first, "2,10")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(sorted(os.listdir(arch)),
                         ["_stage.json", "demPerFluid10.json", "demPerFluid2.json"])
        second = os.path.join(self.tmp, "runs2")
        r = run(second, "2,5,10,50")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("2 collected earlier (skipped)", r.stdout + r.stderr)
        self.assertEqual(sorted(d for d in os.listdir(second) if d.startswith("demPerFluid")),
                         ["demPerFluid5", "demPerFluid50"])
        table = os.path.join(second, "trade_demPerFluid.csv")
        rows = {x["value"]: x for x in csvio.read_rows(table)}
        qref = 1 + 1 / 4.0
        for n in (2, 5, 10, 50):
            self.assertEqual(rows[str(n)]["status"], "done")
            self.assertAlmostEqual(float(rows[str(n)]["cpu"]), 2 * n)
            self.assertAlmostEqual(float(rows[str(n)]["QError"]),
                                   abs(1 + 1.0 / n ** 2 - qref) / qref, places=6)
        # the stage's definition is archived: its tables are rebuilt from the
        # archive alone, the same as the run directory's, with both run
        # directories gone
        st = T.read_stage(arch)
        self.assertEqual((st["scene"], st["setting"], st["reference"]),
                         ("conveying", "demPerFluid", "2"))
        self.assertEqual([v["value"] for v in st["values"]], ["2", "5", "10", "50"])
        self.assertEqual(st["limits"], {"QError": 0.02, "profileError": 0.05})
        import shutil
        for d in (first, second + "_copy"):
            shutil.rmtree(d, ignore_errors=True)
        shutil.copytree(second, second + "_copy")
        shutil.rmtree(second)
        out = os.path.join(self.tmp, "rebuilt")
        files = T.rebuild(arch, out, "fake")
        self.assertEqual(os.path.basename(files["csv"]), "fake_trade_demPerFluid.csv")
        for ext in ("csv", "md"):
            with open(files[ext]) as fh, \
                    open(os.path.join(second + "_copy", "trade_demPerFluid." + ext)) as ref:
                self.assertEqual(fh.read(), ref.read(), ext)
        self.assertTrue(os.path.exists(files["png"]))

    def test_old_archive_names(self):
        # points archived before the names changed (flowRate, flowRateSE,
        # pressureDrop; no numerics note) rebuild under the new ones
        arch = os.path.join(self.tmp, "points", "old")
        os.makedirs(arch)
        for v, q in (("2", 1.0), ("10", 1.05)):
            with open(os.path.join(arch, "demPerFluid%s.json" % v), "w") as fh:
                json.dump({"value": v, "status": "done", "cpu": 10.0 / float(v), "wall": 1.0,
                           "cpu_is_wall": False,
                           "metrics": {"flowRate": q, "flowRateSE": 0.01,
                                       "profile": [0.1, 0.2], "pressureDrop": 100.0}}, fh)
        with open(os.path.join(arch, "_stage.json"), "w") as fh:
            json.dump({"scene": "conveying", "setting": "demPerFluid", "reference": "2",
                       "limits": {"flowRateError": 0.02, "profileError": 0.05},
                       "values": [{"value": v, "case": "demPerFluid" + v, "note": "n" + v,
                                   "status": "done"} for v in ("2", "10")] +
                       [{"value": "40", "case": "demPerFluid40", "note": "n40",
                         "status": "failed"}]}, fh)
        st, rows = T.collect_archived(arch)
        self.assertEqual(st["limits"], {"QError": 0.02, "profileError": 0.05})
        by = {r["value"]: r for r in rows}
        self.assertEqual(by["10"]["Q"], 1.05)
        self.assertAlmostEqual(by["10"]["QError"], 0.05)
        self.assertAlmostEqual(by["10"]["speedup"], 5.0)
        self.assertEqual((by["40"]["status"], by["40"]["note"]), ("failed", "n40"))
        self.assertNotIn("QError", by["40"])
        self.assertTrue(by["2"]["chosen"])

    def test_bad_setting_value(self):
        tpl = os.path.join(self.tmp, "tpl")
        os.makedirs(tpl)
        with open(os.path.join(tpl, "caseParameters"), "w") as fh:
            fh.write("dtFluid 1e-4;\nnDem 20;\n")
        r = subprocess.run([_util.PY, TRADE, "--template", tpl, "--scene", "conveying",
                            "--setting", "cellSize", "--values", "2,4",
                            "--run-dir", os.path.join(self.tmp, "r")],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 2)
        self.assertIn("pipeWidth", r.stderr)
        self.assertIn("caseParameters", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "r")))
