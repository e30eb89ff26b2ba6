#!/usr/bin/env python3
"""Where a large box's seed spread of P* and T* comes from (issue 7, bi phi = 0.80, N = 20000).

For runs with `profile` measured (result.h5 and summary.json: a workspace's runs/<id>/ or
`jamflow sim --out DIR`) prints per run P*, T, and E/T: the kinetic energy per particle of the
run's time-averaged mean flow about the imposed profile, (1/2) <(u(y) - gamma_dot y)^2> over the
20 bins of u(y), as a fraction of T. T is the paper's (peculiar momenta about gamma_dot y, eq.
S:calc), so a secondary flow's energy is part of it. Then the correlations over runs and the
spread of T with E taken out. With --windows, also the spread of P* over windows of the sampled
series (the same runs, every window length that divides the run into 1 ... 64 parts): if the
windows were independent beyond a short strain, sd * sqrt(w) would settle to a constant. With
--composition (runs with `snapshots` too), per run the correlation over the 20 bins of y between
the local shear rate's deviation, d(u - gamma_dot y)/dy / gamma_dot, and the deviation of the
small disks' number fraction in the bin, averaged over the snapshots.
Standard library plus h5dump (Debian: hdf5-tools).

  mean_flow.py [--windows] [--composition] RUN_DIR ...
"""
import argparse
import json
import math
import os
import statistics as st
import sys

# h5dump readers shared with the composition study (same script family, same h5dump parsing).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "adaptive_sweep"))
from composition_mode import dataset, snapshot_count  # noqa: E402


def pearson(x, y):
    mx, my = st.mean(x), st.mean(y)
    sxy = sum((u - mx) * (v - my) for u, v in zip(x, y))
    return sxy / math.sqrt(sum((u - mx) ** 2 for u in x) * sum((v - my) ** 2 for v in y))


def run_row(d):
    summary = json.load(open(d + "/summary.json"))
    seed = json.load(open(d + "/params.json"))["seed"]
    y = dataset(d + "/result.h5", "/profile/y")
    u = dataset(d + "/result.h5", "/profile/u")
    g = summary["gamma_dot"]
    energy = st.mean((ui - g * yi) ** 2 for yi, ui in zip(y, u)) / 2  # m = 1, x velocity only
    return {"dir": d, "seed": seed, "P_star": summary["P_star"]["mean"], "T": summary["T"]["mean"],
            "T_star": summary["T_star"]["mean"], "E": energy, "summary": summary}


def windows(rows):
    # n from the summary: P* = <P> / (n <T>) - 1
    series = []
    for r in rows:
        s = r["summary"]
        n = s["pressure"]["mean"] / ((s["P_star"]["mean"] + 1) * s["T"]["mean"])
        series.append((dataset(r["dir"] + "/result.h5", "/series/P"), dataset(r["dir"] + "/result.h5", "/series/T"), n))
    strain = rows[0]["summary"]["strain_sampled"]
    print("\nwindow strain w,windows,sd of window P* (%),sd*sqrt(w),within-run sd about the run mean (%)")
    for parts in (64, 32, 16, 8, 4, 2, 1):
        values, within = [], []
        for P, T, n in series:
            length = len(P) // parts
            v = [st.mean(P[k * length:(k + 1) * length]) / (n * st.mean(T[k * length:(k + 1) * length])) - 1 for k in range(parts)]
            values += v
            within += [100 * (x - st.mean(v)) / st.mean(v) for x in v]
        w = strain / parts
        sd = 100 * st.stdev(values) / st.mean(values)
        inside = math.sqrt(sum(x * x for x in within) / (len(within) - len(series))) if parts > 1 else float("nan")
        print(f"{w:.3f},{len(values)},{sd:.3f},{sd * math.sqrt(w):.3f},{inside:.3f}")


def composition(rows):
    print("\nseed,corr(local shear-rate deviation; small-fraction deviation),sd small fraction,sd shear-rate deviation")
    pooled_c, pooled_g = [], []
    for r in rows:
        h, s = r["dir"] + "/result.h5", r["summary"]
        L, g = s["L"], s["gamma_dot"]
        y, u = dataset(h, "/profile/y"), dataset(h, "/profile/u")
        bins = len(y)
        dev = [ui - g * yi for yi, ui in zip(y, u)]  # periodic in y: the Lees-Edwards jump is g L
        rate = [(dev[(k + 1) % bins] - dev[(k - 1) % bins]) / (2 * L / bins) / g for k in range(bins)]
        snaps = range(snapshot_count(h))
        if not snaps:
            raise SystemExit(f"mean_flow.py: {r['dir']} has no snapshots (measure them for --composition)")
        fraction = [0.0] * bins
        for k in snaps:
            ys, ds = dataset(h, f"/snapshots/{k}/y"), dataset(h, f"/snapshots/{k}/diameter")
            cut = 0.5 * (min(ds) + max(ds))
            small, total = [0] * bins, [0] * bins
            for yy, dd in zip(ys, ds):
                b = int((yy + L / 2) / L * bins) % bins  # y from the box centre (DESIGN.md section 1)
                total[b] += 1
                small[b] += dd < cut
            for b in range(bins):
                fraction[b] += small[b] / total[b] / len(snaps)
        c = [f - st.mean(fraction) for f in fraction]
        pooled_c += c
        pooled_g += rate
        print(f"{r['seed']},{pearson(rate, c):+.2f},{st.stdev(c):.4f},{st.stdev(rate):.4f}")
    slope = sum(a * b for a, b in zip(pooled_c, pooled_g)) / sum(a * a for a in pooled_c)
    print(f"pooled: corr {pearson(pooled_g, pooled_c):+.2f}, slope {slope:.2f} (relative shear rate per unit small fraction)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--windows", action="store_true")
    ap.add_argument("--composition", action="store_true")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    rows = sorted((run_row(d) for d in a.runs), key=lambda r: r["seed"])
    print("seed,P_star,T_star,T,mean_flow_E_over_T_percent")
    for r in rows:
        print(f"{r['seed']},{r['P_star']:.4f},{r['T_star']:.4f},{r['T']:.6g},{100 * r['E'] / r['T']:.3f}")
    P, T, E = [r["P_star"] for r in rows], [r["T"] for r in rows], [r["E"] for r in rows]
    if len(rows) > 2:
        mE = st.mean(E)
        slope = sum((e - mE) * (t - st.mean(T)) for e, t in zip(E, T)) / sum((e - mE) ** 2 for e in E)
        corrected = [t - e for t, e in zip(T, E)]
        print(f"\nruns {len(rows)}: pearson(E, P*) {pearson(E, P):.2f}, pearson(E, T) {pearson(E, T):.2f}, dT/dE {slope:.2f}")
        print(f"seed spread: P* {100 * st.stdev(P) / st.mean(P):.2f} %, T {100 * st.stdev(T) / st.mean(T):.2f} %, "
              f"T - E {100 * st.stdev(corrected) / st.mean(corrected):.2f} %")
    if a.windows:
        windows(rows)
    if a.composition:
        composition(rows)


if __name__ == "__main__":
    main()
