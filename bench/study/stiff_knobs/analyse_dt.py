#!/usr/bin/env python3
"""The Δt scan of bi φ 0.84 at τ_c* = 1.11e-4 (issue 7): bias of each Δt against Δt = 0.02.

Reads the `jamflow table` CSV of stiff_dt_phi084.json and prints, per Δt and observable (P_star,
eta_star, T_star): seeds, mean, relative seed sd and rms bar, χ²/dof of the seeds with the
reported bars (p), the bias against Δt = 0.02 from the seed means (the trajectories of one seed
at two Δt part at once, so the arms are independent: standard error from both spreads, or from
the bars where larger), and CPU seconds per run.
Usage: python3 analyse_dt.py stiff_dt_phi084_table.csv
Standard library only.
"""
import csv
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "reference"))
from analyse_seeds import seeds_chi2_dof  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[1])))
    by_dt = {}
    for r in rows:
        by_dt.setdefault(float(r["dt"]), []).append(r)
    ref = by_dt[0.02]
    print("| Δt | obs | seeds | mean | sd % | bar % | χ²/dof (p) | bias vs Δt = 0.02 % | CPU s/run |")
    print("|---|---|---|---|---|---|---|---|---|")
    for dt in sorted(by_dt):
        cell = by_dt[dt]
        cpu = statistics.fmean(float(r["cpu_s"]) for r in cell)
        for obs in ["P_star", "eta_star", "T_star"]:
            x = [float(r[obs]) for r in cell]
            e = [float(r[obs + "_err"]) for r in cell]
            m, sd = statistics.fmean(x), statistics.stdev(x)
            bar = math.sqrt(statistics.fmean([a * a for a in e]))
            c, p = seeds_chi2_dof(x, e)
            if dt == 0.02:
                bias = "reference"
            else:
                xr = [float(r[obs]) for r in ref]
                er = [float(r[obs + "_err"]) for r in ref]
                mr = statistics.fmean(xr)
                se = math.hypot(max(sd, bar) / math.sqrt(len(x)),
                                max(statistics.stdev(xr), math.sqrt(statistics.fmean([a * a for a in er]))) / math.sqrt(len(xr)))
                b = (m - mr) / mr
                mark = "**" if abs(b) > 2 * se / mr else ""
                bias = f"{mark}{100 * b:+.2f} ± {100 * se / mr:.2f}{mark}"
            print(f"| {dt:g} | {obs} | {len(x)} | {m:.5g} | {100 * sd / m:.2f} | {100 * bar / m:.2f} | "
                  f"{c:.2f} ({p:.2f}) | {bias} | {cpu:.1f} |")


if __name__ == "__main__":
    main()
