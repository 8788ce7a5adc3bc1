#!/usr/bin/python3
"""Speed/accuracy trade study of one numerical setting (results and
choices: tutorials/tradeStudy/README.md). Runs the template case once per
value (through the sweep runner: resumable, -j cases at once), then
measures each run's cost (CPU s of the coupled loop) and its errors against
the reference run (the finest value, or --reference), and writes into the
run directory:

  trade_<setting>.csv   value, what it means for the numerics, cost, errors
  trade_<setting>.md    the same as a table, Pareto front and the cheapest
                        value within the limits (--limit) marked
  trade_<setting>.png   cost versus error, Pareto front drawn

Settings and error metrics: see python/granularpost/tradestudy.py.

Examples (vertical conveying, alpha 0.16, 14 m/s, 4 s of flow):
  trade_study.py --template tutorials/pneumaticConveying/verticalPipe \\
      --scene conveying --run-dir runs/trade/demStep --setting demStep \\
      --values 5,10,20,50,100,200 --set endTime=4 -j 2
  trade_study.py ... --setting voidFraction --values centre,neighbourhood,divided
  trade_study.py --template tutorials/validation/settlingSphere --scene settling \\
      --params-file caseParameters.air --command "./Allrun air" \\
      --setting demPerFluid --values 1,5,10,50 --run-dir runs/trade/settling
Re-running the same command resumes; --collect-only only rebuilds the
tables from finished runs; --archive DIR keeps every finished run's figures
and the stage's definition (DIR/_stage.json; in the repository) so a study
can be finished on another machine and its tables rebuilt without any run
directory (tutorials/tradeStudy/figures.py). Column names and units: the
CSV's '# units:' line (tutorials/tools/README.md, "Tables").
"""
import argparse
import os
import sys

from granularpost import caseio, csvio, sweeprun, tradestudy as T


def parse_limits(specs, scene):
    out = {}
    for s in specs:
        k, _, v = s.partition("=")
        k = csvio.canonical_name(k)  # flowRateError is QError
        if k not in T.ERROR_KEYS[scene] or not v:
            raise T.SettingError("--limit %r: expected ERROR=FRACTION with ERROR one of %s"
                                 % (s, ", ".join(T.ERROR_KEYS[scene])))
        out[k] = float(v)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--template", required=True)
    ap.add_argument("--scene", required=True, choices=sorted(T.SCENES))
    ap.add_argument("--setting", required=True, choices=T.SETTINGS)
    ap.add_argument("--values", required=True, help="comma-separated values of the setting")
    ap.add_argument("--reference", help="the reference value (default: the finest)")
    ap.add_argument("--run-dir", required=True)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="fixed caseParameters edit for every run (repeat)")
    ap.add_argument("--params-file", default="caseParameters")
    ap.add_argument("--command", default="./Allrun")
    ap.add_argument("--limit", action="append", default=[], metavar="ERROR=FRACTION",
                    help="accuracy limit for choosing the cheapest value "
                         "(default conveying: QError=0.02 profileError=0.05)")
    ap.add_argument("-j", "--jobs", type=int, default=1)
    ap.add_argument("--collect-only", action="store_true")
    ap.add_argument("--archive", metavar="DIR",
                    help="keep each finished run's cost and metrics in DIR/<case>.json; "
                         "runs found there are not run again")
    a = ap.parse_args(argv)

    values = [v.strip() for v in a.values.split(",") if v.strip()]
    try:
        params = caseio.read_case_parameters(os.path.join(a.template, a.params_file),
                                             defaults=False)
        fixed = dict(kv.split("=", 1) for kv in a.set)
        params.update({k: caseio._convert(v) for k, v in fixed.items()})
        ref = a.reference or T.reference_value(a.setting, values)
        if ref not in values:
            raise T.SettingError("--reference %s is not one of --values" % ref)
        pfile = os.path.join(a.template, a.params_file)
        edits = {v: T.edits_for(a.setting, v, params, pfile) for v in values}
        limits = parse_limits(a.limit, a.scene) if a.limit else \
            ({"QError": 0.02, "profileError": 0.05} if a.scene == "conveying"
             else {T.PRIMARY[a.scene]: 0.02})
    except (T.SettingError, OSError, ValueError) as e:
        print("trade_study: %s" % e, file=sys.stderr)
        return 2

    def edit(dst, point):
        # the setting's own edits win over --set (a study pinned to a fluid
        # step still varies it when that is the setting)
        e = dict(fixed)
        e.update(edits[dict(point)[a.setting]])
        return T.apply_edits(dst, e, a.params_file)

    if not a.collect_only:
        sw = sweeprun.Sweep(a.template, a.run_dir, [(a.setting, values)], jobs=a.jobs,
                            command=a.command, edit=edit, params_file=a.params_file,
                            collected={sweeprun.case_name([(a.setting, v)]) for v in values
                                       if T.archived(a.archive, sweeprun.case_name(
                                           [(a.setting, v)]))})
        summary = sweeprun.run_until_interrupted(sw, "trade")
        if summary is None:
            return 130
        failed = [n for n, s in summary["run"] if s == "failed"]
        if failed:
            print("[trade] failed runs: %s (kept in %s)" % (", ".join(failed), a.run_dir))
    rows = T.collect(a.run_dir, a.scene, a.setting, values, ref, edits, limits,
                     archive=a.archive)
    out = T.write_outputs(a.run_dir, a.scene, a.setting, rows, ref, limits)
    print(open(out["md"]).read())
    return 0 if all(r.get("status") == "done" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
