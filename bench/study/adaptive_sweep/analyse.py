#!/usr/bin/env python3
"""Adaptive stop against fixed strains over a phi sweep (issue 7). Standard library only.

    python3 analyse.py adaptive_table.csv fixed_table.csv [cpu_s.csv]

adaptive_table.csv, fixed_table.csv: `jamflow table` of the two workspaces.
cpu_s.csv (optional): id,cpu_s — each run's worker CPU seconds (user + system), measured
outside jamflow (the summary records only wall_s). Without it every cost is wall_s.

The needed fixed strain of a seed is 64 (e64 / 0.01)^2, e64 the worst relative error of that
seed's strain-64 run over the observables the adaptive stop looks at (Sampler::
worst_relative_error: P*, eta*, T, Z, collision rate). Its cost is read off the cost line of
that phi, a least-squares line of cost against sampled strain through the fixed runs (strain 16
and 64, four seeds each).
"""
import csv
import math
import statistics
import sys

TARGET = 0.01
STOP_OBS = ["P_star", "eta_star", "T", "Z", "collision_rate"]  # Sampler::worst_relative_error
CHI_OBS = ["P_star", "eta_star", "T_star"]
LABEL = {"P_star": "P*", "eta_star": "η*", "T_star": "T*", "T": "T", "Z": "Z", "collision_rate": "rate"}


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fnum(x):
    return float(x)


def sampled(r):
    return fnum(r["strain"]) - fnum(r["strain_equil"])


def worst_rel(r):
    return max(abs(fnum(r[o + "_err"]) / fnum(r[o])) for o in STOP_OBS)


def chi2_dof(rows, obs):
    xs = [fnum(r[obs]) for r in rows]
    es = [fnum(r[obs + "_err"]) for r in rows]
    m = statistics.fmean(xs)  # as study_analysis: the unweighted mean, n - 1 dof
    return sum((x - m) ** 2 / e**2 for x, e in zip(xs, es)) / (len(xs) - 1)


def line_fit(pts):
    n = len(pts)
    mx = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    b = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx
    return my - b * mx, b


def median(v):
    return statistics.median(v)


def main():
    ad = read(sys.argv[1])
    fx = read(sys.argv[2])
    cpu, cpu_rows = {}, {}
    if len(sys.argv) > 3:
        for r in read(sys.argv[3]):
            cpu[r["id"]] = float(r["cpu_s"])
            cpu_rows[r["id"]] = r
    missing = [r["id"] for r in ad + fx if r["id"] not in cpu]
    use_cpu = bool(cpu) and not missing
    unit = "CPU s" if use_cpu else "wall s"

    def cost(r):
        return cpu[r["id"]] if use_cpu else fnum(r["wall_s"])

    phis = sorted({fnum(r["phi"]) for r in ad})
    at = lambda rows, phi: sorted((r for r in rows if fnum(r["phi"]) == phi), key=lambda r: int(r["seed"]))
    f64 = lambda phi: [r for r in at(fx, phi) if abs(fnum(r["strain_sample"]) - 64) < 1e-9]
    f16 = lambda phi: [r for r in at(fx, phi) if abs(fnum(r["strain_sample"]) - 16) < 1e-9]

    print(f"Costs in **{unit}** per run" + ("" if use_cpu else (" (no cpu_s.csv given)" if not cpu else f" (CPU missing for {len(missing)} runs)")) + ".")
    print()

    # Cost lines.
    lines = {}
    print("#### Cost line of the fixed runs (cost = a + b × sampled strain, strain 16 and 64, 4 seeds each)")
    print()
    print(f"| φ | a ({unit}) | b ({unit} per strain) | rms residual ({unit}) | wall s per strain (same fit) |")
    print("|---|---|---|---|---|")
    for phi in phis:
        rows = f64(phi) + f16(phi)
        a, b = line_fit([(sampled(r), cost(r)) for r in rows])
        aw, bw = line_fit([(sampled(r), fnum(r["wall_s"])) for r in rows])
        res = math.sqrt(statistics.fmean([(cost(r) - a - b * sampled(r)) ** 2 for r in rows]))
        lines[phi] = (a, b)
        print(f"| {phi:.2f} | {a:.2f} | {b:.4f} | {res:.2f} | {bw:.4f} |")
    print()
    on_line = lambda phi, s: lines[phi][0] + lines[phi][1] * s

    # Per state point.
    need = {}
    print("#### Per state point (4 seeds each)")
    print()
    print(f"| φ | stopped before the cap | adaptive strain mean (max) | adaptive {unit}/run, measured (on the fixed cost line) "
          f"| χ²/dof P* / η* / T*, adaptive (3 dof) | χ²/dof P* / η* / T*, strain 64 | fixed strain needed, median (max) seed "
          f"| fixed {unit}/run, median (max) seed | worst obs. at strain 64 | seeds where adaptive is cheaper |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for phi in phis:
        a_rows, x_rows = at(ad, phi), f64(phi)
        assert [r["seed"] for r in a_rows] == [r["seed"] for r in x_rows], phi
        s_a = [sampled(r) for r in a_rows]
        cap = [fnum(r["strain_max"]) - fnum(r["strain_equil"]) for r in a_rows]
        stopped = sum(s < c - 0.25 for s, c in zip(s_a, cap))
        c_a = [cost(r) for r in a_rows]
        c_a_line = [on_line(phi, s) for s in s_a]
        n_s = [64 * (worst_rel(r) / TARGET) ** 2 for r in x_rows]
        need[phi] = n_s
        worst_obs = sorted({LABEL[max(STOP_OBS, key=lambda o: abs(fnum(r[o + "_err"]) / fnum(r[o])))] for r in x_rows})
        cheaper = sum(ca < on_line(phi, n) for ca, n in zip(c_a, n_s))
        chia = " / ".join(f"{chi2_dof(a_rows, o):.2f}" for o in CHI_OBS)
        chix = " / ".join(f"{chi2_dof(x_rows, o):.2f}" for o in CHI_OBS)
        print(f"| {phi:.2f} | {stopped} of {len(a_rows)} | {statistics.fmean(s_a):.1f} ({max(s_a):.1f}) "
              f"| {statistics.fmean(c_a):.2f} ({statistics.fmean(c_a_line):.2f}) | {chia} | {chix} "
              f"| {median(n_s):.1f} ({max(n_s):.1f}) | {on_line(phi, median(n_s)):.2f} ({on_line(phi, max(n_s)):.2f}) "
              f"| {', '.join(worst_obs)} | {cheaper} of {len(a_rows)} |")
    print()
    print("Per seed, sampled strain adaptive / needed fixed (from strain 64):")
    print()
    for phi in phis:
        print(f"- φ {phi:.2f}: " + ", ".join(f"{sampled(r):.1f} / {n:.1f}" for r, n in zip(at(ad, phi), need[phi])))
    print()

    # Campaign totals.
    n_runs = {phi: len(at(ad, phi)) for phi in phis}

    def totals(costfn, pts):
        ln = {phi: line_fit([(sampled(r), costfn(r)) for r in f64(phi) + f16(phi)]) for phi in pts}
        c = lambda phi, s: ln[phi][0] + ln[phi][1] * s
        s_all = max(max(need[p]) for p in pts)
        return (sum(costfn(r) for r in ad if fnum(r["phi"]) in pts),
                sum(c(fnum(r["phi"]), sampled(r)) for r in ad if fnum(r["phi"]) in pts),
                sum(n_runs[p] * c(p, s_all) for p in pts),
                sum(n_runs[p] * c(p, max(need[p])) for p in pts),
                sum(n_runs[p] * c(p, median(need[p])) for p in pts))

    tot_a, tot_a_line, tot_b, tot_c, tot_d = totals(cost, phis)
    s_all = max(max(v) for v in need.values())
    arg = max(phis, key=lambda p: max(need[p]))
    print(f"#### Campaign totals ({sum(n_runs.values())} runs, {unit})")
    print()
    print(f"| arm | strain | total {unit} | adaptive / arm (measured) | adaptive / arm (on the fixed cost line) |")
    print("|---|---|---|---|---|")
    print(f"| (a) adaptive, measured | per run | {tot_a:.1f} | 1 | |")
    print(f"| (a') adaptive strains on the fixed cost line | per run | {tot_a_line:.1f} | | 1 |")
    for lab, s, t in [
        ("(b) one fixed strain for all (max need over all points and seeds)", f"{s_all:.1f} (set at φ {arg:.2f})", tot_b),
        ("(c) per-point fixed strain covering every seed (hindsight per point)",
         ", ".join(f"{max(need[p]):.1f}" for p in phis), tot_c),
        ("(d) per-point fixed strain of the median seed", ", ".join(f"{median(need[p]):.1f}" for p in phis), tot_d),
    ]:
        print(f"| {lab} | {s} | {t:.1f} | {tot_a / t:.2f} | {tot_a_line / t:.2f} |")
    print()
    print("Sensitivity of the ratios adaptive (measured) / (b), (c), (d):")
    print()
    variants = [("each run's CPU as above", cost, phis)]
    if use_cpu and all(k in next(iter(cpu_rows.values())) for k in ("cpu_s_first", "cpu_s_repeat")):
        def pick(first):
            def f(r):
                row = cpu_rows[r["id"]]
                a, b = row["cpu_s_first"], row["cpu_s_repeat"]
                v = (a or b) if first else (b or a)
                return float(v)
            return f
        variants += [("first pass's CPU only (repeat where the first was not measured)", pick(True), phis),
                     ("repeat's CPU only (first where the repeat was not measured)", pick(False), phis)]
    variants += [("without φ 0.70 (bars too small there, see χ²)", cost, [p for p in phis if abs(p - 0.70) > 1e-9])]
    if use_cpu:
        variants += [("wall_s of the summaries instead of CPU (load-inflated)", lambda r: fnum(r["wall_s"]), phis)]
    for lab, fn, pts in variants:
        ta, _, tb, tc, td = totals(fn, pts)
        print(f"- {lab}: {ta / tb:.2f}, {ta / tc:.2f}, {ta / td:.2f} (adaptive {ta:.1f}; (b) {tb:.1f}, (c) {tc:.1f}, (d) {td:.1f})")
    print()

    # Bias against strain 64, seed by seed.
    print("#### Bias of the adaptive means against the strain-64 means (same seed), in units of the combined bar")
    print()
    print("d = (x_adaptive − x_64) / √(err_a² + err_64²), per seed; mean relative difference over the seeds ± its standard error."
          " The adaptive series is a prefix of the strain-64 one when it stopped before 64, so the combined bar"
          " overstates the spread of d.")
    print()
    print("| φ | " + " | ".join(f"{LABEL[o]}: d per seed; mean rel. diff." for o in CHI_OBS) + " |")
    print("|---|" + "---|" * len(CHI_OBS))
    all_d = {o: [] for o in CHI_OBS}
    nested = {o: [] for o in CHI_OBS}
    for phi in phis:
        cells = []
        for o in CHI_OBS:
            ds, rel = [], []
            for ra, rx in zip(at(ad, phi), f64(phi)):
                xa, ea, xx, ex = fnum(ra[o]), fnum(ra[o + "_err"]), fnum(rx[o]), fnum(rx[o + "_err"])
                ds.append((xa - xx) / math.hypot(ea, ex))
                ratio = sampled(ra) / sampled(rx)
                if ratio < 1 / 1.5 or ratio > 1.5:
                    nested[o].append((xa - xx) / math.sqrt(abs(ea * ea - ex * ex)))
                rel.append((xa - xx) / xx)
            all_d[o] += ds
            se = statistics.stdev(rel) / math.sqrt(len(rel))
            cells.append(" ".join(f"{d:+.2f}" for d in ds) + f"; {100 * statistics.fmean(rel):+.2f} ± {100 * se:.2f} %")
        print(f"| {phi:.2f} | " + " | ".join(cells) + " |")
    print("| all | " + " | ".join(f"mean d {statistics.fmean(all_d[o]):+.2f}, rms d {math.sqrt(statistics.fmean([d * d for d in all_d[o]])):.2f}"
                                   for o in CHI_OBS) + " |")
    print()
    print("Nested reading (one series a prefix of the other, so var(x_a − x_64) ≈ |err_a² − err_64²|; runs whose"
          " strains differ by less than 1.5× left out): rms of (x_a − x_64) / √|err_a² − err_64²| = "
          + ", ".join(f"{LABEL[o]} {math.sqrt(statistics.fmean([d * d for d in nested[o]])):.2f} ({len(nested[o])} runs)"
                      for o in CHI_OBS) + " (1 for right bars).")
    print()


if __name__ == "__main__":
    main()
