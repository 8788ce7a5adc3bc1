#!/usr/bin/python3
"""Coupling-step error of the conveying scene on replicate means.

One 5 s run's flow rate scatters by more than the 2 % the rule allows, so
single runs compare noise with noise. This pools every run at the studied
coupling steps (both divided share methods and the replicate seeds), takes
the per-step mean flow rate and mean concentration profile, and gives each
step's error against the 1e-5 s mean with its standard error from the
pooled within-step spread.

Inputs: the archived points (results/points/<stage>/<case>.json); replicate
runs not run by a trade stage are archived into results/points/replicates/
from their run directories when those exist (GF_RUNS/trade/...).
Writes results/coupling_step_pooled.{csv,md}.

Usage: pooledSteps.py [RUNS]   (RUNS default: $GF_RUNS or ../../../runs)
"""
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
from granularpost import tradestudy as T

POINTS = os.path.join(HERE, "results", "points")
# (coupling step, shares, seed, archive stage/case, run directory under trade/)
RUNS = [
    ("1e-5", "sampled", 0, "defaults/demPerFluid2", None),
    ("1e-5", "exact", 0, "exactShares/demPerFluid2", None),
    ("5e-5", "sampled", 0, "defaults/demPerFluid10", None),
    ("5e-5", "sampled", 1, "replicates/sampled_5e-5_seed1", "defaultsSeeds/seed1"),
    ("5e-5", "sampled", 2, "replicates/sampled_5e-5_seed2", "defaultsSeeds/seed2"),
    ("5e-5", "exact", 0, "exactShares/demPerFluid10", None),
    ("5e-5", "exact", 1, "replicates/exact_5e-5_seed1", "exactSeeds/seed1"),
    ("1e-4", "sampled", 0, "voidFraction/voidFractiondivided", None),
    ("1e-4", "exact", 0, "exactShares/demPerFluid20", None),
]
REF = "1e-5"


def load(archive, rundir):
    stage, name = os.path.split(archive)
    adir = os.path.join(POINTS, stage)
    if rundir and os.path.isdir(rundir):
        T.archive_run(adir, name, {"value": name}, T.conveying_metrics(rundir))
    rec = T.archived(adir, name)
    if rec is None:
        raise SystemExit("pooledSteps.py: %s: neither archived nor in %s" % (archive, rundir))
    return rec["metrics"]


def main(argv):
    runs = argv[1] if len(argv) > 1 else os.environ.get(
        "GF_RUNS", os.path.join(HERE, "..", "..", "..", "runs"))
    rows = []
    for step, shares, seed, archive, rd in RUNS:
        m = load(archive, os.path.join(runs, "trade", rd) if rd else None)
        rows.append({"step": step, "shares": shares, "seed": seed, "source": archive,
                     "flowRate": m["flowRate"], "profile": m["profile"]})
    steps = []
    for r in rows:
        if r["step"] not in steps:
            steps.append(r["step"])
    by = {s: [r for r in rows if r["step"] == s] for s in steps}
    stats = {}
    for s, rs in by.items():
        q = [r["flowRate"] for r in rs]
        n = len(q)
        mean = sum(q) / n
        ss = sum((x - mean) ** 2 for x in q)
        prof = [sum(r["profile"][i] for r in rs) / n for i in range(len(rs[0]["profile"]))]
        stats[s] = {"n": n, "mean": mean, "ss": ss, "profile": prof}
    dof = sum(v["n"] - 1 for v in stats.values())
    sp = math.sqrt(sum(v["ss"] for v in stats.values()) / dof)
    ref = stats[REF]
    out = []
    for s in steps:
        v = stats[s]
        err = (v["mean"] - ref["mean"]) / ref["mean"]
        se = sp * math.sqrt(1 / v["n"] + 1 / ref["n"]) / ref["mean"] if s != REF else 0.0
        num = sum((a - b) ** 2 for a, b in zip(v["profile"], ref["profile"]))
        den = sum(b * b for b in ref["profile"])
        out.append({"step": s, "n": v["n"], "meanFlowRate": v["mean"], "flowRateError": err,
                    "flowRateErrorSE": se, "profileError": math.sqrt(num / den)})
    res = os.path.join(HERE, "results")
    with open(os.path.join(res, "coupling_step_pooled.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["step", "shares", "seed", "source", "flowRate"])
        for r in rows:
            w.writerow([r["step"], r["shares"], r["seed"], r["source"], "%.6f" % r["flowRate"]])
        w.writerow([])
        w.writerow(["step", "n", "meanFlowRate", "flowRateError", "flowRateErrorSE", "profileError"])
        for o in out:
            w.writerow([o["step"], o["n"], "%.6f" % o["meanFlowRate"], "%.5f" % o["flowRateError"],
                        "%.5f" % o["flowRateErrorSE"], "%.5f" % o["profileError"]])
    lines = ["# Coupling step on replicate means (vertical scene, alpha 0.16, 14 m/s, 5 s)", "",
             "Pooled within-step sd of one run's flow rate: %.4f kg/s (%.1f %% of the %s mean), "
             "%d degrees of freedom." % (sp, 100 * sp / ref["mean"], REF, dof), "",
             "| coupling step | runs | mean Q kg/s | flow rate err | its SE | mean-profile err | within 2 % / 5 % |",
             "|---|---|---|---|---|---|---|"]
    for o in out:
        ok = abs(o["flowRateError"]) < 0.02 and o["profileError"] < 0.05
        lines.append("| %s s%s | %d | %.4f | %+.2f %% | %.2f %% | %.2f %% | %s |" % (
            o["step"], " (ref)" if o["step"] == REF else "", o["n"], o["meanFlowRate"],
            100 * o["flowRateError"], 100 * o["flowRateErrorSE"], 100 * o["profileError"],
            "ref" if o["step"] == REF else ("yes" if ok else "no")))
    lines += ["", "Runs: " + "; ".join("%s %s seed %d %.4f" % (r["step"], r["shares"], r["seed"],
                                                                r["flowRate"]) for r in rows)]
    with open(os.path.join(res, "coupling_step_pooled.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
