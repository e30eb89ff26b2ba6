#!/usr/bin/env python3
"""The study's knob scans at the stiffer τ_c* = 1.11e-4 (issue 7): bias and error against cost.

Reads the `jamflow table --campaign NAME` CSVs of the four campaigns in this folder and prints,
per campaign (knob), state point, knob value and observable (P_star, eta_star, T_star): seeds,
mean, relative seed sd and rms reported bar of one run, χ²/dof of the seeds about their weighted
mean with the reported bars (p-value), the bias against the knob's reference value (largest N,
longest transient or sampled strain, skin 0.2) as the mean over seeds of the paired relative
difference (runs of one seed at two settings share their start, and for strain_equil and
strain_sample their whole trajectory, so pairing takes that correlation out) with its error, the
larger of the differences' standard error and the reported bars' (in bold when beyond 2 errors),
and the CPU seconds per run. Then, for bidisperse, the N = 2401 cells against the
Δt = 0.02 reference of ../reference/ (6 independent seeds, strain 2 + 8).
Usage: python3 analyse.py stiff_N_table.csv stiff_transient_table.csv stiff_sampling_table.csv \
           stiff_skin_table.csv
Standard library only.
"""
import csv
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "reference"))
from analyse_seeds import seeds_chi2_dof  # noqa: E402

OBS = ["P_star", "eta_star", "T_star"]
KNOBS = {"N": ("N", max), "transient": ("strain_equil", max), "sampling": ("strain_sample", max), "skin": ("skin", lambda v: 0.2)}
REFERENCE = ["reference_table.csv", "reference_stiff_seeds_table.csv", "reference_phi084_stiff_table.csv"]


def state_of(r):
    return f"{r['dispersity']} φ {float(r['phi']):g}"


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    tables = dict(zip(["N", "transient", "sampling", "skin"], sys.argv[1:]))
    for name, path in tables.items():
        knob, pick = KNOBS[name]
        rows = list(csv.DictReader(open(path)))
        print(f"\n### {name} (`{knob}`)\n")
        print("| state | value | obs | seeds | mean | sd % | bar % | χ²/dof (p) | bias vs reference % | CPU s/run |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for state in sorted({state_of(r) for r in rows}):
            rs = [r for r in rows if state_of(r) == state]
            values = sorted({float(r[knob]) for r in rs})
            ref_value = pick(values)
            ref = {r["seed"]: r for r in rs if float(r[knob]) == ref_value}
            for v in values:
                cell = sorted((r for r in rs if float(r[knob]) == v), key=lambda r: int(r["seed"]))
                cpu = statistics.fmean(float(r["cpu_s"]) for r in cell)
                for obs in OBS:
                    x = [float(r[obs]) for r in cell]
                    e = [float(r[obs + "_err"]) for r in cell]
                    mean = statistics.fmean(x)
                    sd = statistics.stdev(x) if len(x) > 1 else float("nan")
                    bar = math.sqrt(statistics.fmean([a * a for a in e]))
                    c, p = seeds_chi2_dof(x, e)
                    if v == ref_value:
                        bias = "reference"
                    else:
                        pairs = [(r, ref[r["seed"]]) for r in cell if r["seed"] in ref]
                        d = [(float(a[obs]) - float(b[obs])) / float(b[obs]) for a, b in pairs]
                        se = statistics.stdev(d) / math.sqrt(len(d)) if len(d) > 1 else float("nan")
                        # With 2–6 seeds the spread of the differences is itself uncertain: the
                        # error is the larger of it and the reported bars' (as the study's knobs.csv).
                        bars = math.sqrt(statistics.fmean([(float(a[obs + "_err"]) / float(b[obs])) ** 2 +
                                                           (float(b[obs + "_err"]) / float(b[obs])) ** 2 for a, b in pairs]))
                        se = max(se, bars / math.sqrt(len(d)))
                        mark = " **" if abs(statistics.fmean(d)) > 2 * se else ""
                        bias = f"{mark}{100 * statistics.fmean(d):+.2f} ± {100 * se:.2f}{mark.strip() and '**'}"
                    print(f"| {state} | {v:g} | {obs} | {len(x)} | {mean:.5g} | {100 * sd / mean:.2f} | {100 * bar / mean:.2f} | "
                          f"{c:.2f} ({p:.2f}) | {bias} | {cpu:.1f} |")
    # The N = 2401 cells of the N scan against the Δt = 0.02 reference (independent seeds).
    here = os.path.dirname(os.path.abspath(__file__))
    truth = []
    for f in REFERENCE:
        truth += [r for r in csv.DictReader(open(os.path.join(here, "..", "reference", f)))
                  if abs(float(r["tau_c"]) - 1.11e-4) < 1e-9 and float(r["dt"]) == 0.02 and r["N"] == "2401"]
    rows = [r for r in csv.DictReader(open(tables["N"])) if r["N"] == "2401" and r["dispersity"] == "bi"]
    print("\n### N = 2401, Δt = 0.2 against the Δt = 0.02 reference (bidisperse, strain 2 + 8)\n")
    print("| state | obs | seeds Δt 0.2 / 0.02 | bias of Δt = 0.2 % |")
    print("|---|---|---|---|")
    for state in sorted({state_of(r) for r in rows}):
        a = [r for r in rows if state_of(r) == state]
        b = [r for r in truth if state_of(r) == state]
        for obs in OBS:
            xa, xb = [float(r[obs]) for r in a], [float(r[obs]) for r in b]
            ma, mb = statistics.fmean(xa), statistics.fmean(xb)
            se = math.hypot(statistics.stdev(xa) / math.sqrt(len(xa)), statistics.stdev(xb) / math.sqrt(len(xb)))
            print(f"| {state} | {obs} | {len(xa)} / {len(xb)} | {100 * (ma - mb) / mb:+.2f} ± {100 * se / mb:.2f} |")


if __name__ == "__main__":
    main()
