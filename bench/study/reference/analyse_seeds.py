#!/usr/bin/env python3
"""Seed-pooled dt = 0.2 bias at one reference state point (issue 7).

The state point is chosen with --dispersity --phi --e --N --tau_c; the defaults are bi phi = 0.84,
e = 0.9, N = 2401, tau_c* = 1.11e-4, the point that reference.json's two seeds left unresolved
(seeds 3-6 in reference_phi084_stiff_table.csv). The other tables of more seeds:
reference_n20000_seeds_table.csv (seeds 3-4, bi phi = 0.80 and mono phi = 0.50, N = 20000,
tau_c* = 1.11e-3), reference_n20000_phi084_seeds_table.csv (seeds 3-4, bi phi = 0.84, N = 20000,
tau_c* = 1.11e-3) and reference_stiff_seeds_table.csv (seeds 3-6, mono phi = 0.50 and bi phi =
0.80, N = 2401, tau_c* = 1.11e-4).

Reads one or more `jamflow table` CSVs (reference_table.csv holds seeds 1-2 of every reference
point), keeps the rows of the chosen state point, and prints
markdown: per dt and observable (P_star, eta_star, T_star)
  - each seed's value +- its reported bar,
  - the mean over seeds with its standard error from the seed spread (sd / sqrt(n)),
  - chi^2 of the seed values about their inverse-variance weighted mean using the reported
    bars, dof = n - 1, and its p-value (validates the bars: chi^2/dof ~ 1 when they are right);
the dt = 0.2 bias, seed by seed (fast - ref) / ref (same seed = same start, so what the dts
share cancels): mean over seeds, its standard error from the spread of the differences
(dof = n - 1) and a 95 % interval (Student t), plus chi^2 of the differences against their
propagated bars; the mean wall_s per run at each dt and the ratio, per source table; and, for runs whose
workspace is given, how many flag each observable's error converged (`<obs>_err_converged`
in runs/<id>/summary.json) and resolved (`<obs>_err_resolved`, with `<obs>_correlation_times`).
Usage: python3 bench/study/reference/analyse_seeds.py TABLE.csv [TABLE.csv ...] [--workspace WS ...]
           [--dispersity mono|bi] [--phi PHI] [--e E] [--N N] [--tau_c TAU_C]
e.g. bi phi 0.80 at N = 20000:
  python3 bench/study/reference/analyse_seeds.py bench/study/reference/reference_table.csv \
      bench/study/reference/reference_n20000_seeds_table.csv --phi 0.80 --N 20000 --tau_c 1.11e-3
Standard library only.
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys

OBS = ["P_star", "eta_star", "T_star"]
# The state point analysed unless the options choose another (bi 0.84 at the stiffer tau_c*).
DEFAULT_STATE = {"dispersity": "bi", "phi": 0.84, "e": 0.9, "N": 2401, "tau_c": 1.11e-4}
# Keys that must agree between every row pooled here (the protocol of reference.json).
PROTOCOL = ["skin", "restitution_calibration", "threads", "strain_equil", "strain_sample",
            "strain_max", "target_rel_error", "sample_every", "measure", "initial_temperature",
            "size_ratio", "small_fraction"]
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
        9: 2.262, 10: 2.228, 11: 2.201, 12: 2.179}


def gammq(a, x):
    """Regularised upper incomplete gamma Q(a, x) (Numerical Recipes' series / continued fraction)."""
    if x <= 0:
        return 1.0
    lg = math.lgamma(a)
    if x < a + 1:
        term = total = 1.0 / a
        ap = a
        for _ in range(1000):
            ap += 1
            term *= x / ap
            total += term
            if abs(term) < abs(total) * 1e-15:
                break
        return 1.0 - total * math.exp(-x + a * math.log(x) - lg)
    b, c, d = x + 1 - a, 1e300, 1.0 / (x + 1 - a)
    h = d
    for i in range(1, 1000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1.0 / d
        h *= d * c
        if abs(d * c - 1) < 1e-15:
            break
    return math.exp(-x + a * math.log(x) - lg) * h


def chi2_p(chi2, dof):
    """P(chi^2_dof >= chi2)."""
    return gammq(dof / 2.0, chi2 / 2.0)


def seeds_chi2_dof(values, errors):
    """chi^2/dof of seed values about their inverse-variance weighted mean with their reported
    errors, and its p-value; (nan, nan) for a single seed."""
    dof = len(values) - 1
    if dof < 1:
        return float("nan"), float("nan")
    w = [1 / e ** 2 for e in errors]
    m = sum(a * b for a, b in zip(w, values)) / sum(w)
    c = sum(((a - m) / e) ** 2 for a, e in zip(values, errors))
    return c / dof, chi2_p(c, dof)


def is_state(r, state):
    """Whether table row r belongs to the state point (dispersity, phi, e, N, tau_c)."""
    return (r["dispersity"] == state["dispersity"] and int(r["N"]) == state["N"]
            and math.isclose(float(r["phi"]), state["phi"]) and math.isclose(float(r["e"]), state["e"])
            and math.isclose(float(r["tau_c"]), state["tau_c"], rel_tol=1e-6))


def describe(state):
    """The state point as printed in the output's first line."""
    return (f"{state['dispersity']} phi {state['phi']} e {state['e']}, N = {state['N']}, "
            f"tau_c* = {state['tau_c']:g}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("tables", nargs="+", help="jamflow table CSVs")
    ap.add_argument("--workspace", action="append", default=[],
                    help="workspace(s) holding runs/<id>/summary.json, for the converged flags")
    st = ap.add_argument_group("state point (default: %s)" % describe(DEFAULT_STATE))
    st.add_argument("--dispersity", choices=["mono", "bi"], default=DEFAULT_STATE["dispersity"])
    st.add_argument("--phi", type=float, default=DEFAULT_STATE["phi"], help="packing fraction")
    st.add_argument("--e", type=float, default=DEFAULT_STATE["e"], help="restitution coefficient")
    st.add_argument("--N", type=int, default=DEFAULT_STATE["N"], help="number of disks")
    st.add_argument("--tau_c", type=float, default=DEFAULT_STATE["tau_c"], help="contact time tau_c*")
    args = ap.parse_args()
    state = {k: getattr(args, k) for k in DEFAULT_STATE}

    runs = {}  # (dt, seed) -> row
    for path in args.tables:
        with open(path) as f:
            for r in csv.DictReader(f):
                if not is_state(r, state):
                    continue
                key = (float(r["dt"]), int(r["seed"]))
                if key in runs:
                    sys.exit(f"dt {key[0]} seed {key[1]} appears twice ({path})")
                r["_source"] = os.path.basename(path)
                runs[key] = r
    if not runs:
        sys.exit(f"no rows of the state point {describe(state)}")
    for k in PROTOCOL:
        vals = {r[k] for r in runs.values() if k in r}
        if len(vals) > 1:
            sys.exit(f"rows differ in {k}: {sorted(vals)}; not one protocol")
    dts = sorted({dt for dt, _ in runs})
    ref_dt, fast_dt = min(dts), max(dts)
    seeds = sorted({s for _, s in runs})
    for dt in dts:
        missing = [s for s in seeds if (dt, s) not in runs]
        if missing:
            sys.exit(f"dt {dt}: seeds {missing} missing")
    n = len(seeds)
    any_r = next(iter(runs.values()))

    def val(dt, s, obs):
        r = runs[(dt, s)]
        return float(r[obs]), float(r[obs + "_err"])

    def summary_key(r, key):
        for ws in args.workspace:
            p = os.path.join(ws, "runs", r["id"], "summary.json")
            if os.path.exists(p):
                with open(p) as f:
                    return json.load(f).get(key)
        return None

    def flag(r, obs):
        x = summary_key(r, obs + "_err_converged")
        return None if x is None else bool(x)

    print(f"State point {describe(state)}; strain {any_r['strain_equil']} + {any_r['strain_sample']}, "
          f"skin {any_r['skin']}, calibration {any_r['restitution_calibration']}, threads {any_r['threads']}; "
          f"seeds {', '.join(map(str, seeds))} (n = {n}) at dt = {ref_dt:g} (reference) and {fast_dt:g}.")
    print()
    print("Sources: " + "; ".join(f"seed {s}: {runs[(ref_dt, s)]['_source']}" for s in seeds))
    print()

    print("## Per seed and pooled, at each dt")
    print()
    print("mean: plain mean of the seeds, +- sd/sqrt(n). chi^2: seed values about their "
          f"inverse-variance weighted mean (wmean) with the reported bars, dof = n - 1 = {n - 1}.")
    print()
    print("| dt | obs | " + " | ".join(f"seed {s}" for s in seeds) + " | mean ± SE | wmean | chi²/dof (p) |")
    print("|---|---|" + "---|" * n + "---|---|---|")
    chi2_tot = {obs: [0.0, 0] for obs in OBS}
    for dt in dts:
        for obs in OBS:
            v = [val(dt, s, obs) for s in seeds]
            xs = [x for x, _ in v]
            mean = statistics.fmean(xs)
            se = statistics.stdev(xs) / math.sqrt(n)
            w = [1 / e ** 2 for _, e in v]
            wmean = sum(wi * x for wi, x in zip(w, xs)) / sum(w)
            chi2 = sum((x - wmean) ** 2 / e ** 2 for x, e in v)
            chi2_tot[obs][0] += chi2
            chi2_tot[obs][1] += n - 1
            cells = " | ".join(f"{x:.4g} ± {e:.2g}" for x, e in v)
            print(f"| {dt:g} | {obs} | {cells} | {mean:.4g} ± {se:.2g} | {wmean:.4g} | "
                  f"{chi2:.1f}/{n - 1} = {chi2 / (n - 1):.2f} (p = {chi2_p(chi2, n - 1):.2g}) |")
    print()
    print("chi² over both dts (dof = 2(n - 1)): " + "; ".join(
        f"{obs} {c:.1f}/{d} = {c / d:.2f} (p = {chi2_p(c, d):.2g})" for obs, (c, d) in chi2_tot.items()))
    print()

    print(f"## dt = {fast_dt:g} bias, seed by seed: (fast - ref) / ref, in %")
    print()
    print(f"mean ± SE: SE from the spread of the {n} differences (dof = {n - 1}); 95 %: mean ± "
          f"t(0.975, {n - 1}) SE. chi²: the differences about their plain mean against their bars "
          "(both runs' bars in quadrature, relative to ref), dof = n - 1. ratio of means: "
          "(mean fast - mean ref) / mean ref, unpaired, SE from both seed spreads.")
    print()
    print("| obs | " + " | ".join(f"seed {s}" for s in seeds) + " | mean ± SE | 95 % | mean/SE | chi²/dof (p) | ratio of means |")
    print("|---|" + "---|" * n + "---|---|---|---|---|")
    t = T975.get(n - 1, 1.96)
    for obs in OBS:
        d, de = [], []
        for s in seeds:
            (a, ea), (b, eb) = val(ref_dt, s, obs), val(fast_dt, s, obs)
            d.append(100 * (b - a) / a)
            de.append(100 * math.hypot(ea, eb) / a)
        m = statistics.fmean(d)
        se = statistics.stdev(d) / math.sqrt(n)
        chi2 = sum((x - m) ** 2 / e ** 2 for x, e in zip(d, de))
        ra = [val(ref_dt, s, obs)[0] for s in seeds]
        rb = [val(fast_dt, s, obs)[0] for s in seeds]
        ma, mb = statistics.fmean(ra), statistics.fmean(rb)
        sa, sb = statistics.stdev(ra) / math.sqrt(n), statistics.stdev(rb) / math.sqrt(n)
        rm = 100 * (mb - ma) / ma
        rse = 100 * math.hypot(sb / ma, mb * sa / ma ** 2)
        cells = " | ".join(f"{x:+.2f} ± {e:.2f}" for x, e in zip(d, de))
        print(f"| {obs} | {cells} | {m:+.2f} ± {se:.2f} | [{m - t * se:+.2f}, {m + t * se:+.2f}] | "
              f"{m / se:+.2f} | {chi2:.1f}/{n - 1} = {chi2 / (n - 1):.2f} (p = {chi2_p(chi2, n - 1):.2g}) | "
              f"{rm:+.2f} ± {rse:.2f} |")
    print()

    print("## Cost")
    print()
    print("wall_s per run at each dt, by source table (each table's runs were made with its own "
          "engine build and machine load, so their wall times are not pooled); steps are the same.")
    print()
    print("| source | dt | seeds | wall s per seed | mean wall s | steps | mean particle-steps/s |")
    print("|---|---|---|---|---|---|---|")
    srcs = sorted({r["_source"] for r in runs.values()})
    walls = {}
    for src in srcs:
        for dt in dts:
            ss = [s for s in seeds if runs[(dt, s)]["_source"] == src]
            if not ss:
                continue
            w = [float(runs[(dt, s)]["wall_s"]) for s in ss]
            ps = [float(runs[(dt, s)]["particle_steps_per_s"]) for s in ss]
            walls[(src, dt)] = statistics.fmean(w)
            print(f"| {src} | {dt:g} | {', '.join(map(str, ss))} | " + ", ".join(f"{x:.0f}" for x in w) +
                  f" | {walls[(src, dt)]:.0f} | {runs[(dt, ss[0])]['steps']} | {statistics.fmean(ps):.3g} |")
    print()
    print(f"wall ratio dt {ref_dt:g} / {fast_dt:g}: " + "; ".join(
        f"{src}: {walls[(src, ref_dt)]:.0f} / {walls[(src, fast_dt)]:.0f} s = {walls[(src, ref_dt)] / walls[(src, fast_dt)]:.1f}x"
        for src in srcs if (src, ref_dt) in walls and (src, fast_dt) in walls))
    print()

    print("## Error flags (`<obs>_err_converged`)")
    print()
    for dt in dts:
        parts = []
        for obs in OBS:
            f = [flag(runs[(dt, s)], obs) for s in seeds]
            known = [(s, x) for s, x in zip(seeds, f) if x is not None]
            if known:
                parts.append(f"{obs} {sum(x for _, x in known)} of {len(known)} "
                             f"(unconverged: seeds {', '.join(str(s) for s, x in known if not x) or 'none'})")
        unknown = [s for s in seeds if flag(runs[(dt, s)], OBS[0]) is None]
        print(f"- dt {dt:g}: " + ("; ".join(parts) if parts else "no flags") +
              (f"; not available for seeds {', '.join(map(str, unknown))} (workspace gone)" if unknown else ""))
    # The Γ-method span and resolved flag (`<obs>_err_resolved`, `<obs>_correlation_times`; runs
    # of the engine since they were added, absent before).
    print()
    print("## Resolution (`<obs>_err_resolved`: >= 30 Gamma-method tau_int at every prefix; "
          "`<obs>_correlation_times` = n / tau_int)")
    print()
    for dt in dts:
        parts = []
        for obs in OBS:
            res = [(s, summary_key(runs[(dt, s)], obs + "_err_resolved"),
                    summary_key(runs[(dt, s)], obs + "_correlation_times")) for s in seeds]
            known = [(s, bool(x), c) for s, x, c in res if x is not None]
            if known:
                parts.append(f"{obs} {sum(x for _, x, _ in known)} of {len(known)} resolved, spans " +
                             ", ".join(f"{c:.0f}" for _, _, c in known))
        print(f"- dt {dt:g}: " + ("; ".join(parts) if parts else "no resolution recorded"))


if __name__ == "__main__":
    main()
