"""The studies' figures rebuilt from committed data alone, each on a copy of
the committed results into a temporary directory, with no run directory:

* the trade study (`runTradeStudy.sh figures`: tutorials/tradeStudy/
  figures.py) from results/points/: every <stage>_trade_<setting> table
  and plot, the pooled coupling-step tables, the re-written replicate table;
* the conveying study (`runStudy.sh figures`: collectStudy.py
  --from-results) from its committed tables: sweep tables, phase diagrams,
  sensitivity tables and plots, runs.csv, summary.md.

The rebuilt CSV and markdown tables are the committed ones byte for byte
(and the comparison tool finds the same numbers); every committed CSV has a
unit for each column and the suite's names only."""
import filecmp
import glob
import os
import shutil
import subprocess

from tests.post import _util
from granularpost import csvio

TRADE = os.path.join(_util.ROOT, "tutorials", "tradeStudy")
CONVEYING = os.path.join(_util.ROOT, "tutorials", "pneumaticConveying")
COMPARE = os.path.join(_util.TOOLS, "compare_tables.py")


def tables(d):
    return sorted(os.path.basename(f) for f in glob.glob(os.path.join(d, "*.csv")) +
                  glob.glob(os.path.join(d, "*.md")) if not f.endswith("README.md"))


class FiguresTest(_util.TmpDirCase):
    def run_tool(self, argv):
        # a run directory that does not exist: nothing may need it
        runs = os.path.join(self.tmp, "no_runs")
        env = dict(os.environ, GF_RUNS=runs)
        r = subprocess.run([_util.PY] + argv, capture_output=True, text=True, timeout=300,
                           env=env)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertFalse(os.path.exists(runs))
        return r

    def same_tables(self, out, committed, names):
        for n in names:
            self.assertTrue(os.path.exists(os.path.join(out, n)), "%s not rebuilt" % n)
            self.assertTrue(filecmp.cmp(os.path.join(out, n), os.path.join(committed, n),
                                        shallow=False),
                            "%s differs from the committed one:\n%s" % (
                                n, "\n".join(csvio.compare_csv(os.path.join(out, n),
                                                               os.path.join(committed, n))
                                             if n.endswith(".csv") else
                                             csvio.compare_md(os.path.join(out, n),
                                                              os.path.join(committed, n)))))
        r = subprocess.run([_util.PY, COMPARE, out, committed], capture_output=True,
                           text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertNotIn("DIFFERS", r.stdout)

    def test_trade_study_from_points(self):
        committed = os.path.join(TRADE, "results")
        src = os.path.join(self.tmp, "results")
        shutil.copytree(committed, src)
        out = os.path.join(self.tmp, "out")
        r = self.run_tool([os.path.join(TRADE, "figures.py"), "--results", src, "--out", out,
                           "--check", committed])
        self.assertNotIn("DIFFERS", r.stdout)
        names = tables(committed)
        # every committed table is rebuilt: the stages' from their points
        self.assertEqual(tables(out), names)
        self.assertIn("coupling_step_pooled.csv", names)
        self.assertIn("demStep_trade_demStep.csv", names)
        self.same_tables(out, committed, names)
        for png in glob.glob(os.path.join(committed, "*_trade_*.png")):
            new = os.path.join(out, os.path.basename(png))
            self.assertGreater(os.path.getsize(new), 10000, new)
        # the points were only read
        cmp = filecmp.dircmp(os.path.join(committed, "points"), os.path.join(src, "points"))
        self.assertEqual((cmp.left_only, cmp.right_only), ([], []))

    def test_conveying_study_from_tables(self):
        # the e = 0.9 lattice-start study, kept as a labelled variant
        committed = os.path.join(CONVEYING, "results", "e0.9-lattice")
        src = os.path.join(self.tmp, "results")
        shutil.copytree(committed, src)
        out = os.path.join(self.tmp, "out")
        r = self.run_tool([os.path.join(CONVEYING, "collectStudy.py"), "--from-results", src,
                           out])
        self.assertIn("hysteresis.png and its plateau table need the hysteresis run's series",
                      r.stdout)
        names = tables(committed)
        self.assertEqual(tables(out), names)
        self.same_tables(out, committed, names)
        for png in ("vertical_phase_diagram.png", "horizontal_phase_diagram.png",
                    "sensitivity_friction.png", "sensitivity_restitution.png"):
            self.assertGreater(os.path.getsize(os.path.join(out, png)), 10000, png)
        # the time series of the hysteresis run and the snapshots are not
        # committed: those figures are not redrawn
        self.assertFalse(os.path.exists(os.path.join(out, "hysteresis.png")))
        self.assertFalse(os.path.exists(os.path.join(out, "contact_sheets")))

    def test_committed_tables_carry_units_and_one_name(self):
        old = {k for k, v in csvio.ALIASES.items() if k != v}
        paths = glob.glob(os.path.join(TRADE, "results", "*.csv")) + \
            glob.glob(os.path.join(CONVEYING, "results", "*.csv")) + \
            glob.glob(os.path.join(CONVEYING, "results", "e0.9-lattice", "*.csv"))
        self.assertGreater(len(paths), 20)
        for p in paths:
            cols = csvio.read_columns(p, canonical=False)
            units = csvio.read_units(p, canonical=False)
            self.assertEqual(list(units), cols, p)
            self.assertNotIn(csvio.UNKNOWN, units.values(), p)
            self.assertEqual(old & set(cols), set(), p)
            for c, u in (("Q", "kg/s"), ("Q_se", "kg/s"), ("Qstar", "-"), ("dp", "Pa"),
                         ("cpu", "s"), ("tSteady", "s")):
                if c in units:
                    self.assertEqual(units[c], u, (p, c))


class UnitsTest(_util.TmpDirCase):
    def test_units_line_round_trip_and_refusal(self):
        path = os.path.join(self.tmp, "t.csv")
        csvio.write_csv(path, ["time", "Q", "dp", "p_t0.5", "kappa"], [[0.1, 0.2, 0.2, 3.0, 1]],
                        header_comment="a table", units={"kappa": "1/s"})
        with open(path) as fh:
            lines = fh.read().split("\n")
        self.assertEqual(lines[:3], ["# a table",
                                     "# units: time=s Q=kg/s dp=Pa p_t0.5=Pa kappa=1/s",
                                     "time,Q,dp,p_t0.5,kappa"])
        self.assertEqual(csvio.read_csv(path), [{"time": 0.1, "Q": 0.2, "dp": 0.2,
                                                 "p_t0.5": 3.0, "kappa": 1.0}])
        with self.assertRaises(csvio.UnitError):
            csvio.write_csv(path, ["time", "kappa"], [])
        with self.assertRaises(csvio.UnitError):
            csvio.write_csv(path, ["a b"], [], units={"a b": "-"})
        # an older table: read under the one names, re-written with units
        old = os.path.join(self.tmp, "old.csv")
        with open(old, "w") as fh:
            fh.write("case,flowRate,flowRateSE,pressureDrop\nc,0.18591918055056844,0.0013,1733\n")
        self.assertEqual(csvio.read_rows(old), [{"case": "c", "Q": "0.18591918055056844",
                                                 "Q_se": "0.0013", "dp": "1733"}])
        new = csvio.reheader(old, os.path.join(self.tmp, "new.csv"))
        self.assertEqual(csvio.read_units(new), {"case": "-", "Q": "kg/s", "Q_se": "kg/s",
                                                 "dp": "Pa"})
        self.assertEqual(csvio.read_rows(new), csvio.read_rows(old))
        self.assertEqual(csvio.compare_csv(new, old), [])


class StudyTablesTest(_util.TmpDirCase):
    """Issue 19's side-by-side tables (collectStudy.comparison_tables) from
    sweep rows: every row where it belongs, nothing invented for a point
    that has not run."""

    def test_comparison_tables(self):
        import importlib.util
        spec = importlib.util.spec_from_file_location(
            "collectStudy", os.path.join(CONVEYING, "collectStudy.py"))
        cs = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(cs)

        def row(case, **kw):
            r = dict(case=case, status="done", nParticles="1000", Ugas="14", friction="0.3",
                     Q="0.18", Q_se="0.001", Qstar="1.0", regime="plug", QstarBound="1.1")
            r.update({k: str(v) for k, v in kw.items()})
            return r
        table = {"vertical": [row("base"), row("other", nParticles=500)],
                 "friction": [row("f8", friction=0.8, Q="0.07"),
                              row("f5", friction=0.5, Q="0.12")],
                 "frictionParticle": [row("pp", friction=0.8, frictionWall=0.3, Q="0.17")],
                 "frictionWall": [row("pw", friction=0.3, frictionWall=0.8, Q="0.08",
                                      status="failed")],
                 "diagnostic": [row("d3", Q="0.25"), row("d8", friction=0.8, Q="0.2")],
                 "steady15": [row("u15", Ugas=15, Q="0.2")]}
        cs.comparison_tables(self.tmp, table)
        split = csvio.read_rows(os.path.join(self.tmp, "friction_split.csv"), canonical=False)
        self.assertEqual([r["case"] for r in split], ["base", "f8", "pp"])  # pw failed
        diag = csvio.read_rows(os.path.join(self.tmp, "diagnostic_continuity.csv"),
                               canonical=False)
        self.assertEqual([(r["friction"], r["Q"], r["Q_diagnostic"]) for r in diag],
                         [("0.3", "0.18", "0.25"), ("0.8", "0.07", "0.2")])
        steady = csvio.read_rows(os.path.join(self.tmp, "steady_14_15.csv"), canonical=False)
        self.assertEqual([r["Ugas"] for r in steady], ["14", "15"])
        with open(os.path.join(self.tmp, "diagnostic_continuity.md")) as fh:
            md = fh.read().split("\n")
        self.assertEqual(md[2].split(" | ")[:2], ["| 0.3", "0.18 ± 0.001"])
