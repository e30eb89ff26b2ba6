#!/usr/bin/env python3
"""The Δt = 0.2 bias against a long-sampled Δt = 0.02 reference, seed mean against seed mean (issue 7).

Reads two `jamflow table` CSVs of the same state points (reference_long_dt002.json at Δt = 0.02
and reference_resolution_long.json at Δt = 0.2; the seeds are independent realisations, so the
two arms are compared through their seed means) and prints, per state point and observable
(P_star, eta_star, T_star): each arm's seeds, mean, seed sd, rms reported bar and chi^2/dof of the
seeds about their inverse-variance weighted mean with the reported bars (p-value); then the bias
of Δt = 0.2, (mean_0.2 - mean_0.02) / mean_0.02, with its standard error from the two seed
spreads (sd / sqrt(n) each) and its 95 % interval (Student t on the Welch degrees of freedom).
Usage: python3 bench/study/reference/analyse_long_dt.py TABLE_DT002.csv TABLE_DT02.csv
Standard library only.
"""
import csv
import math
import statistics
import sys

from analyse_seeds import seeds_chi2_dof

OBS = ["P_star", "eta_star", "T_star"]


def t95(dof):
    """Two-sided 95 % Student t quantile (table values, linear in 1/dof between them)."""
    table = [(1, 12.706), (2, 4.303), (3, 3.182), (4, 2.776), (5, 2.571), (6, 2.447), (7, 2.365),
             (8, 2.306), (10, 2.228), (12, 2.179), (15, 2.131), (20, 2.086), (30, 2.042), (1e9, 1.960)]
    if dof <= 1:
        return table[0][1]
    for (d0, t0), (d1, t1) in zip(table, table[1:]):
        if d0 <= dof <= d1:
            w = (1 / dof - 1 / d0) / (1 / d1 - 1 / d0)
            return t0 + w * (t1 - t0)
    return 1.960


def cells(path):
    out = {}
    for r in csv.DictReader(open(path)):
        out.setdefault((r["dispersity"], float(r["phi"]), float(r["e"])), []).append(r)
    return out


def arm(rows, obs):
    v = [float(r[obs]) for r in rows]
    err = [float(r[obs + "_err"]) for r in rows]
    n = len(v)
    mean = statistics.fmean(v)
    sd = statistics.stdev(v) if n > 1 else float("nan")
    chi2, p = seeds_chi2_dof(v, err)
    return {"n": n, "mean": mean, "sd": sd, "se": sd / math.sqrt(n), "bar": math.sqrt(statistics.fmean([e * e for e in err])),
            "chi2": chi2, "p": p, "strain": rows[0]["strain_equil"] + " + " + rows[0]["strain_sample"]}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    ref, test = cells(sys.argv[1]), cells(sys.argv[2])
    print("| state | obs | Δt = 0.02: seeds, strain, mean, sd %, bar %, χ²/dof (p) | Δt = 0.2: seeds, strain, mean, sd %, bar %, χ²/dof (p) | bias of Δt = 0.2 (95 %) |")
    print("|---|---|---|---|---|")
    for key in sorted(ref):
        if key not in test:
            continue
        for obs in OBS:
            a, b = arm(ref[key], obs), arm(test[key], obs)
            bias = (b["mean"] - a["mean"]) / a["mean"]
            se = math.hypot(a["se"], b["se"]) / a["mean"]
            welch = (a["se"] ** 2 + b["se"] ** 2) ** 2 / (a["se"] ** 4 / (a["n"] - 1) + b["se"] ** 4 / (b["n"] - 1))
            half = t95(welch) * se

            def cell(x):
                return (f"{x['n']}, {x['strain']}, {x['mean']:.5g}, {100 * x['sd'] / x['mean']:.2f}, "
                        f"{100 * x['bar'] / x['mean']:.2f}, {x['chi2']:.2f} ({x['p']:.2f})")

            state = f"{key[0]} φ {key[1]:g}, e {key[2]:g}"
            print(f"| {state} | {obs} | {cell(a)} | {cell(b)} | {100 * bias:+.2f} ± {100 * se:.2f} % "
                  f"({100 * (bias - half):+.2f} … {100 * (bias + half):+.2f}) |")


if __name__ == "__main__":
    main()
