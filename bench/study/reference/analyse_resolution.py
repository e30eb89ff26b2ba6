#!/usr/bin/env python3
"""Do a run's own flags tell which error bars pass chi^2 over seeds? (issue 7)

Reads a `jamflow table` CSV and the workspace it came from (for each run's summary.json) and
prints, per state point (the rows equal in every parameter but seed) and observable (P_star,
eta_star, T_star): the seeds' relative sd, the rms reported bar, chi^2/dof of the seed values
about their inverse-variance weighted mean with the reported bars and its p-value; how many
runs flag the error resolved (`<obs>_err_resolved`; for P_star and eta_star together with
T_err_resolved, as the engine does since 128c647) and converged (`<obs>_err_converged`); the
spans (`<obs>_correlation_times`); and, where `profile` was measured, the spread of
`mean_flow_energy_ratio` and its Pearson correlation with P_star over the seeds.
Then pooled: each run's squared normalised residual about its cell's weighted mean (times
n/(n-1)), averaged over the runs flagged resolved and over the rest; and chi^2 over the cells
whose runs are all resolved, and over the rest.
Usage: python3 bench/study/reference/analyse_resolution.py TABLE.csv WORKSPACE
Standard library only.
"""
import csv
import json
import math
import os
import statistics
import sys

from analyse_seeds import gammq  # the chi^2 p-value, Q(dof/2, chi^2/2)

OBS = ["P_star", "eta_star", "T_star"]
KEYS = ["dispersity", "phi", "e", "N", "tau_c", "dt", "strain_equil", "strain_sample", "restitution_calibration"]


def pearson(x, y):
    mx, my = statistics.fmean(x), statistics.fmean(y)
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    sx = math.sqrt(sum((a - mx) ** 2 for a in x))
    sy = math.sqrt(sum((b - my) ** 2 for b in y))
    return sxy / (sx * sy) if sx > 0 and sy > 0 else float("nan")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    table, ws = sys.argv[1], sys.argv[2]
    rows = list(csv.DictReader(open(table)))
    cells = {}
    for r in rows:
        with open(os.path.join(ws, "runs", r["id"], "summary.json")) as f:
            r["_summary"] = json.load(f)
        cells.setdefault(tuple(r[k] for k in KEYS), []).append(r)

    def resolved(s, obs):
        own = bool(s.get(obs + "_err_resolved", False))
        return own and (obs == "T_star" or bool(s.get("T_err_resolved", False)))

    print("| state | N, tau_c* | strain | obs | seeds | sd % | rms bar % | chi²/dof (p) | resolved | converged | spans |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    pooled = {True: [0.0, 0], False: [0.0, 0]}
    by_run = {True: [], False: []}  # per run: n/(n-1) ((v - wmean)/err)^2, by its own flag
    for key, rs in sorted(cells.items()):
        state = dict(zip(KEYS, key))
        rs.sort(key=lambda r: int(r["seed"]))
        n = len(rs)
        for obs in OBS:
            v = [float(r[obs]) for r in rs]
            e = [float(r[obs + "_err"]) for r in rs]
            w = [1 / x ** 2 for x in e]
            wm = sum(a * b for a, b in zip(w, v)) / sum(w)
            chi2 = sum(((a - wm) / b) ** 2 for a, b in zip(v, e))
            m = statistics.fmean(v)
            res = [resolved(r["_summary"], obs) for r in rs]
            conv = [bool(r["_summary"].get(obs + "_err_converged", False)) for r in rs]
            spans = [r["_summary"].get(obs + "_correlation_times", 0) for r in rs]
            all_res = all(res)
            for a, b, flag in zip(v, e, res):
                by_run[flag].append(n / (n - 1) * ((a - wm) / b) ** 2)
            pooled[all_res][0] += chi2
            pooled[all_res][1] += n - 1
            print(f"| {state['dispersity']} {float(state['phi']):.2f} e {state['e']} | {state['N']}, {state['tau_c']} | "
                  f"{state['strain_equil']} + {state['strain_sample']} | {obs} | {n} | {100 * statistics.stdev(v) / m:.2f} | "
                  f"{100 * math.sqrt(statistics.fmean([x * x for x in e])) / m:.2f} | "
                  f"{chi2 / (n - 1):.2f} ({gammq((n - 1) / 2, chi2 / 2):.2g}) | {sum(res)} of {n} | {sum(conv)} of {n} | "
                  f"{min(spans):.0f}–{max(spans):.0f} |")
        flows = [r["_summary"].get("mean_flow_energy_ratio") for r in rs]
        if all(f is not None for f in flows):
            ratio = [f["mean"] for f in flows]
            print(f"| | | | mean_flow_energy_ratio | {n} | {100 * min(ratio):.2f}–{100 * max(ratio):.2f} % of T | | "
                  f"Pearson with P* {pearson(ratio, [float(r['P_star']) for r in rs]):+.2f} | | | |")
    print()
    for flag, z2 in by_run.items():
        if z2:
            print(f"- runs flagged {'resolved' if flag else 'unresolved'} (each about its cell's weighted mean, "
                  f"times n/(n-1)): mean z² {statistics.fmean(z2):.2f} over {len(z2)} runs, "
                  f"{sum(z > 4 for z in z2)} beyond 2σ, {sum(z > 9 for z in z2)} beyond 3σ")
    for flag, (chi2, dof) in pooled.items():
        if dof:
            print(f"- cells whose runs are {'all resolved' if flag else 'not all resolved'}: "
                  f"chi²/dof {chi2 / dof:.2f} on {dof} dof (p = {gammq(dof / 2, chi2 / 2):.2g})")


if __name__ == "__main__":
    main()
