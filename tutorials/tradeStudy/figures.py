#!/usr/bin/python3
"""Rebuilds every table and plot of the trade study from the archived
points (results/points/) alone, without any run directory
(`runTradeStudy.sh figures`):

  <stage>_trade_<setting>.{csv,md,png}  every stage with a stage record,
                                        points/<stage>/_stage.json
  coupling_step_pooled.{csv,md},        the coupling step on replicate
  coupling_step_pooled_runs.csv         means (pooledSteps.py --from-points)
  defaults_replicates.csv               re-written under the suite's names
                                        and units, values as they are: it was
                                        assembled from run directories and
                                        its tSteady is not archived

Usage: figures.py [--results DIR] [--out DIR] [--check DIR]
  --results  the results directory holding points/ (default: results/ next
             to this script)
  --out      where the files are written (default: --results)
  --check    compare the written tables with those of DIR (every number
             and string; the column names under the suite's names) and
             exit 1 when any differs
"""
import argparse
import glob
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
from granularpost import csvio, tradestudy as T

REHEADED = ["defaults_replicates.csv"]


def rebuild(results, out, log=print):
    """Writes every rebuilt file into out; returns their paths."""
    os.makedirs(out, exist_ok=True)
    written = []
    points = os.path.join(results, "points")
    for st in sorted(glob.glob(os.path.join(points, "*", T.STAGE_FILE))):
        stage = os.path.basename(os.path.dirname(st))
        files = T.rebuild(os.path.dirname(st), out, stage)
        written += [f for f in files.values() if os.path.exists(f)]
        log("%s: %s" % (stage, ", ".join(os.path.basename(f) for f in files.values()
                                         if os.path.exists(f))))
    r = subprocess.run([sys.executable, os.path.join(HERE, "pooledSteps.py"), "--from-points",
                        "--points", points, "--out", out], capture_output=True, text=True)
    if r.returncode:
        raise SystemExit("figures.py: pooledSteps.py failed:\n" + r.stdout + r.stderr)
    pooled = [os.path.join(out, f) for f in ("coupling_step_pooled.csv",
                                            "coupling_step_pooled_runs.csv",
                                            "coupling_step_pooled.md")]
    written += pooled
    log("pooled: %s" % ", ".join(os.path.basename(f) for f in pooled))
    for f in REHEADED:
        src = os.path.join(results, f)
        if os.path.exists(src):
            written.append(csvio.reheader(src, os.path.join(out, f)))
            log("%s: names and units (values as committed; not rebuildable from the "
                "points)" % f)
    return written


def check(written, ref_dir, log=print):
    """Differences of the written tables against those in ref_dir."""
    bad = 0
    for f in written:
        ref = os.path.join(ref_dir, os.path.basename(f))
        if f.endswith(".png"):
            continue
        if not os.path.exists(ref):
            log("%s: new (not in %s)" % (os.path.basename(f), ref_dir))
            continue
        diff = csvio.compare_csv(f, ref) if f.endswith(".csv") else csvio.compare_md(f, ref)
        if diff:
            bad += 1
            log("%s: DIFFERS from %s" % (os.path.basename(f), ref))
            for d in diff:
                log("    " + d)
        else:
            log("%s: same numbers as %s" % (os.path.basename(f), ref))
    names = {os.path.basename(f) for f in written}
    for ref in sorted(glob.glob(os.path.join(ref_dir, "*.csv")) +
                      glob.glob(os.path.join(ref_dir, "*.md"))):
        if os.path.basename(ref) not in names and os.path.basename(ref) != "README.md":
            log("%s: not rebuilt" % os.path.basename(ref))
    return bad


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", default=os.path.join(HERE, "results"))
    ap.add_argument("--out", default=None)
    ap.add_argument("--check", default=None, metavar="DIR")
    a = ap.parse_args(argv)
    written = rebuild(a.results, a.out or a.results)
    if a.check:
        return 1 if check(written, a.check) else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
