#!/usr/bin/env python3
"""The high-accuracy references of the run-time-against-error study (reference.json).

Reads `jamflow table --workspace WS` (CSV on stdin or a file) and prints, per state point and
(N, tau_c*): seed means at dt = 0.02 and 0.2, the dt bias taken seed by seed (same start,
so the seeds' common transient cancels), and chi^2 of seed differences against the reported
error bars (their validation: chi^2/dof ~ 1 when the bars are right).
Usage: jamflow table --workspace WS | python3 bench/study/reference/analyse.py WS [study_knobs.csv]
(WS: the workspace, for the runs' `<obs>_err_converged` flags: chi^2 is also split by them.)
"""
import csv
import json
import math
import os
import sys
from collections import defaultdict

OBS = ["P_star", "eta_star", "T_star"]


def main():
    rows = list(csv.DictReader(sys.stdin))
    ws = sys.argv[1]
    knobs = sys.argv[2] if len(sys.argv) > 2 else None

    def converged(r, obs):
        with open(os.path.join(ws, "runs", r["id"], "summary.json")) as f:
            return json.load(f).get(obs + "_err_converged", False)
    split = defaultdict(lambda: [0.0, 0])  # (obs, both converged) -> [chi2, pairs]
    runs = defaultdict(dict)  # (state, N, tau_c, dt) -> seed -> row
    for r in rows:
        state = f"{r['dispersity']} phi {float(r['phi']):.2f} e {float(r['e']):g}"
        runs[(state, int(r["N"]), float(r["tau_c"]), float(r["dt"]))][int(r["seed"])] = r
    chi2 = defaultdict(lambda: [0.0, 0])
    print("| state | N | tau_c* | obs | dt 0.02: seeds (mean) | dt 0.2: seeds (mean) | dt 0.2 bias %, seed by seed | wall s/run 0.02 / 0.2 |")
    print("|---|---|---|---|---|---|---|---|")
    for (state, n, tau, dt) in sorted(runs):
        if dt != 0.02 or (state, n, tau, 0.2) not in runs:
            continue
        ref, fast = runs[(state, n, tau, 0.02)], runs[(state, n, tau, 0.2)]
        seeds = sorted(set(ref) & set(fast))
        for obs in OBS:
            def val(rs, s):
                return float(rs[s][obs]), float(rs[s][obs + "_err"])
            cells = []
            for rs in (ref, fast):
                vals = [val(rs, s) for s in sorted(rs)]
                mean = sum(v for v, _ in vals) / len(vals)
                cells.append(", ".join(f"{v:.4g} ± {e:.2g}" for v, e in vals) + f" ({mean:.4g})")
                if len(vals) == 2:  # seed difference against the bars
                    (a, ea), (b, eb) = vals
                    term = (a - b) ** 2 / (ea ** 2 + eb ** 2)
                    for c in (chi2[obs], split[(obs, all(converged(r, obs) for r in rs.values()))]):
                        c[0] += term
                        c[1] += 1
            # dt bias per seed: (fast - ref) / ref, error from both bars
            bias = []
            for s in seeds:
                (a, ea), (b, eb) = val(ref, s), val(fast, s)
                bias.append(f"{100 * (b - a) / a:+.2f} ± {100 * math.hypot(ea, eb) / a:.2f}")
            cost = [sum(float(rs[s]["wall_s"]) for s in rs) / len(rs) for rs in (ref, fast)]
            print(f"| {state} | {n} | {tau:g} | {obs} | {cells[0]} | {cells[1]} | {'; '.join(bias)} | {cost[0]:.0f} / {cost[1]:.0f} |")
    print()
    print("chi^2 of seed differences against the reported bars (dof = pairs):")
    for obs in OBS:
        c, d = chi2[obs]
        if d:
            print(f"  {obs}: chi2 = {c:.1f} over {d} pairs, chi2/dof = {c / d:.2f}", end="")
            for flag, name in ((True, "both flagged converged"), (False, "some flagged unconverged")):
                c2, d2 = split[(obs, flag)]
                if d2:
                    print(f"; {name}: {c2 / d2:.2f} over {d2}", end="")
            print()
    if knobs:  # finite-size bias at dt = 0.02: this N = 20000 against the study's N = 2401
        study = {}
        for k in csv.DictReader(open(knobs)):
            if k["group"] == "dt" and float(k["value"]) == 0.02:
                study[(k["state"], k["obs"])] = (float(k["mean"]), float(k["se_spread"]), float(k["err_run"]), int(k["n"]))
        print()
        print("| state | obs | N = 2401 (study, dt 0.02) | N = 20000 (here, dt 0.02) | N = 2401 bias % |")
        print("|---|---|---|---|---|")
        names = {"mono phi 0.50 e 0.99": "mono_phi0.50_e0.99", "bi phi 0.80 e 0.9": "bi_phi0.80_e0.9",
                 "bi phi 0.84 e 0.9": "bi_phi0.84_e0.9"}
        for (state, n, tau, dt), rs in sorted(runs.items()):
            if n != 20000 or dt != 0.02 or state not in names:
                continue
            for obs in OBS:
                if (names[state], obs) not in study:
                    continue
                m, spread, err_run, k = study[(names[state], obs)]
                vals = [(float(r[obs]), float(r[obs + "_err"])) for r in rs.values()]
                big = sum(v for v, _ in vals) / len(vals)
                big_err = max(math.sqrt(sum(e * e for _, e in vals)) / len(vals),
                              abs(vals[0][0] - vals[-1][0]) / 2)
                small_err = max(spread, err_run / math.sqrt(k))
                print(f"| {state} | {obs} | {m:.4g} ± {small_err:.2g} ({k} seeds) | {big:.4g} ± {big_err:.2g} ({len(vals)} seeds) | "
                      f"{100 * (m - big) / big:+.2f} ± {100 * math.hypot(small_err, big_err) / big:.2f} |")


if __name__ == "__main__":
    main()
