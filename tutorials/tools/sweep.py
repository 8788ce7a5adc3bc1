#!/usr/bin/python3
"""Sweep runner: copy a template case for every point of a parameter grid
(case names encode the point), set the values in its caseParameters, run
./Allrun with up to -j cases at once, record status (done/failed) and wall
time per point in <rundir>/sweep_status.csv, and resume: a re-run skips
points already done and re-runs unfinished (and, unless --skip-failed,
failed) ones. --post collects steady flow rate, standard error, regime and
wall time of every point into <rundir>/sweep_results.csv.

Example:
  sweep.py --template tutorials/verticalConveying --run-dir runs/vertical \\
      --set nParticles=500,1000,1500,2000 --set Ugas=14,18,22 -j 2 --post
--fixed KEY=VALUE edits every case without entering its name (settings a
study is pinned to, so that changed defaults do not re-run or alter it).
"""
import argparse
import os
import sys

from granularpost import sweeprun, tradestudy


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--template", required=False, help="template case directory")
    ap.add_argument("--run-dir", required=True, help="directory holding the sweep's cases")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=V1,V2,...",
                    help="caseParameters key and its values (repeat; grid = product)")
    ap.add_argument("--fixed", action="append", default=[], metavar="KEY=VALUE",
                    help="edit written into every case but not part of its name (repeat); "
                         "KEY a caseParameters key or FILE:ENTRY, e.g. "
                         "constant/couplingProperties:voidFractionModel; a --set of the "
                         "same key wins")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                    help="cases run at once (default: number of cores, %(default)s)")
    ap.add_argument("--prefix", default="", help="prefix of the case names")
    ap.add_argument("--command", default="./Allrun",
                    help="command run in each case (default ./Allrun)")
    ap.add_argument("--skip-failed", action="store_true",
                    help="on resume keep failed points as they are (default: re-run them)")
    ap.add_argument("--clean", action="store_true",
                    help="delete the directory of a point that is re-run (default: keep it "
                         "as <case>.old<k>)")
    ap.add_argument("--timeout", type=float, default=None,
                    help="kill a case after this many seconds (counts as failed)")
    ap.add_argument("--collected", action="append", default=[], metavar="CSV",
                    help="results table of an earlier run directory (repeat): points it "
                         "lists as done are not run again")
    ap.add_argument("--post", action="store_true",
                    help="after the runs, post-process the done points and write "
                         "sweep_results.csv")
    ap.add_argument("--post-only", action="store_true",
                    help="only collect results of an existing sweep (no runs)")
    ap.add_argument("--list", action="store_true", help="print the points and exit")
    a = ap.parse_args(argv)
    if not a.post_only:
        if not a.template or not a.set:
            ap.error("--template and at least one --set are needed (or --post-only)")
        sets = sweeprun.parse_set(a.set)
        fixed = {}
        for f in a.fixed:
            k, eq, v = f.partition("=")
            if not k or not eq or not v:
                ap.error("--fixed %r: expected KEY=VALUE" % f)
            f_, sep, entry = k.partition(":")
            if sep and not os.path.isfile(os.path.join(a.template, f_)):
                ap.error("--fixed %r: %s not found in the template %s" % (f, f_, a.template))
            fixed[k] = v
        edit = None
        if fixed:
            def edit(dst, point):
                return tradestudy.apply_edits(dst, dict(fixed, **dict(point)))
        if a.list:
            for p in sweeprun.grid(sets):
                print(sweeprun.case_name(p, a.prefix))
            return 0
        sw = sweeprun.Sweep(a.template, a.run_dir, sets, jobs=a.jobs, prefix=a.prefix,
                            command=a.command, skip_failed=a.skip_failed, clean=a.clean,
                            timeout=a.timeout, edit=edit,
                            collected=sweeprun.collected_cases(a.collected))
        summ = sweeprun.run_until_interrupted(sw)
        if summ is None:
            return 130
        failed = [n for n, s in summ["run"] if s == "failed"]
        print("[sweep] finished: %d run, %d skipped (done), %d collected earlier, %d failed%s"
              % (len(summ["run"]), len(summ["skipped_done"]),
                 len(summ["skipped_collected"]), len(failed),
                 (": " + ", ".join(failed)) if failed else ""))
    if a.post or a.post_only:
        path, rows = sweeprun.collect(a.run_dir)
        print("[sweep] results of %d points in %s" % (len(rows), path))
    if not a.post_only and failed:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
