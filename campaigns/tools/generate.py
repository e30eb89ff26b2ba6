#!/usr/bin/env python3
"""Writes the shipped campaign files campaigns/<scale>/<figure>.json and campaigns/<scale>.json.

The JSON files are what jamflow reads; this script only keeps the three scales consistent
(same strain policy in every campaign of a scale, so figures that share a state point share
its run: run identity is the hash of the resolved parameters, DESIGN.md section 6).
Run it from anywhere:  python3 campaigns/tools/generate.py [--budget]
--budget prints the estimated particle-steps per campaign and per scale (shared runs once).

Campaign names are "<figure>-<scale>", <figure> the paper's label with ':' written '_'
(fig:Z -> fig_Z); reports/ finds a figure's runs by that name.
"""
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

DT = 0.2


def contact_time(e):
    """t_c = pi / sqrt(2k/m - (zeta/m)^2), zeta from e (DESIGN.md section 1), m = k = 1."""
    l = -math.log(e)
    zeta = math.sqrt(2.0) * l / math.sqrt(math.pi ** 2 + l ** 2)
    return math.pi / math.sqrt(2.0 - zeta ** 2)


def rng(start, stop, step):
    n = int(round((stop - start) / step))
    return [round(start + i * step, 12) for i in range(n + 1)]


# ---------------------------------------------------------------- per-scale settings
SCALES = {
    # The test suite's scale: a handful of 64-disk runs, strains far too short for physics.
    "tiny": {
        "N_mono": 64, "N_poly": 64, "N_poly_e09": 64, "N_snap": 64,
        "tau_mono": [1.11e-3, 3.51e-4], "tau_stiff": 3.51e-4,
        "tau_poly": [1.11e-3, 3.51e-4], "tau_wide": [1.11e-3, 3.51e-4],
        "phi_mono": [0.3, 0.7], "phi_poly": [0.78, 0.81, 0.83, 0.845],
        "phi_wide": [0.5, 0.78, 0.81, 0.83],
        "e_elastic": [0.99, 0.999], "e_poly": [0.1, 0.9, 0.99, 0.998],
        "strain": lambda tau, e: (0.5, 1.0),
        "snap_strain": (0.5, 1.0),
        "checkpoint_interval_s": 30,
    },
    # Minutes on two cores. Budget: 15 min x 2 cores at the engine's measured ~8e7
    # particle-steps per CPU-second (whole runs, preparation included, measured on the quick
    # scale itself) is ~1.4e11 particle-steps; these campaigns plan ~3.1e10, leaving room for
    # a loaded or slower machine. e = 0.9 (the exponents, phi_J, the collapse) gets N = 512 and
    # seven tau_c* over 1.5 decades; the other e N = 256 and four tau_c*; the monodisperse
    # sweeps N = 128 (the shear-band runs N = 512).
    "quick": {
        "N_mono": 128, "N_poly": 256, "N_poly_e09": 512, "N_snap": 512,
        "tau_mono": [1.11e-3, 3.51e-4, 1.11e-4], "tau_stiff": 1.11e-4,
        "tau_poly": [1.11e-3, 3.51e-4, 1.11e-4, 3.51e-5],
        "tau_poly_e09": [1.11e-3, 6.24e-4, 3.51e-4, 1.97e-4, 1.11e-4, 6.24e-5, 3.51e-5],
        "tau_wide": [1.11e-3, 1.11e-4],
        "phi_mono": [0.1, 0.3, 0.5, 0.6, 0.65, 0.7, 0.72, 0.75, 0.8, 0.85],
        "phi_poly": [0.7, 0.75, 0.78, 0.8, 0.815, 0.825, 0.835, 0.84, 0.845, 0.85],
        "phi_wide": [0.2, 0.4, 0.6, 0.7, 0.75, 0.78, 0.8],
        "e_elastic": [0.99, 0.999, 0.9999], "e_poly": [0.1, 0.9, 0.99, 0.998],
        # softer runs are cheap per unit strain: give them longer averages
        "strain": lambda tau, e: (2.0, 8.0) if tau >= 1e-3 else (2.0, 5.0) if tau >= 5e-4 else
                  (1.5, 4.0) if tau >= 3e-4 else (1.5, 2.5) if tau >= 1.5e-4 else
                  (2.0, 4.0),
        "snap_strain": (3.0, 3.0),
        "checkpoint_interval_s": 60,
    },
    # The paper's parameters (section 3.1.3): for a cluster.
    "paper": {
        "N_mono": 2401, "N_poly": 2401, "N_poly_e09": 20000, "N_snap": 2401,
        "tau_mono": [1.11e-3, 1.11e-4, 1.11e-5, 1.11e-6], "tau_stiff": 1.11e-6,
        "tau_poly": [1.11e-3, 1.11e-4, 1.11e-5, 1.11e-6], "tau_wide": [1.11e-3, 1.11e-5],
        "phi_mono": rng(0.05, 0.6, 0.05) + rng(0.62, 0.9, 0.02),
        "phi_poly": [0.7, 0.75, 0.78] + rng(0.8, 0.86, 0.005),
        "phi_wide": rng(0.1, 0.75, 0.05) + [0.78] + rng(0.8, 0.85, 0.01),
        "e_elastic": [0.99, 0.999, 0.9995, 0.9999], "e_poly": [0.1, 0.9, 0.99, 0.998],
        "strain": lambda tau, e: (10.0 if e >= 0.99 else 5.0, 20.0),
        "snap_strain": (20.0, 20.0),
        "checkpoint_interval_s": 600,
    },
}

FULL_MEASURE = ["stress", "temperature", "contacts", "collisions", "profile", "snapshots"]


def strain_overrides(s, taus, es):
    """The scale's strain policy as overrides, one per (tau_c, e) that needs a change."""
    out = []
    for tau in taus:
        for e in es:
            se, ss = s["strain"](tau, e)
            out.append({"where": {"tau_c": tau, "e": e},
                        "set": {"strain_equil": se, "strain_sample": ss}})
    return out


def campaign(scale, figure, description, base, axes, taus, es, extra_overrides=()):
    s = SCALES[scale]
    c = {
        "name": f"{figure}-{scale}",
        "description": description,
        "base": dict(base),
        "sweep": {"product": [{k: v} for k, v in axes]},
        "overrides": strain_overrides(s, taus, es) + list(extra_overrides),
        "run": {"checkpoint_interval_s": s["checkpoint_interval_s"]},
    }
    return c


def figures(scale):
    s = SCALES[scale]
    fid = "reduced fidelity: " if scale != "paper" else ""
    tau_note = ", ".join(f"{t:g}" for t in s["tau_mono"])
    stiff = s["tau_stiff"]
    out = {}

    mono = {"dispersity": "mono", "N": s["N_mono"]}
    # P_hard, eta_hard, fig:Z: the same monodisperse e = 0.999 runs at several tau_c*.
    for fig, what in [("P_hard", "P* against phi (a: phi < 0.6 with P_Q*, b: phi > 0.5)"),
                      ("eta_hard", "eta* and eta*/eta_E* against phi, with eta_L*, eta_K*"),
                      ("fig_Z", "Z and tau_cE*/Z against phi")]:
        out[fig] = campaign(
            scale, fig,
            f"Figure {fig.replace('fig_Z', 'fig:Z')} at {scale} scale: {what}; monodisperse, "
            f"N = {s['N_mono']}, e = 0.999, tau_c* = {tau_note}. The caption gives no phi grid: "
            f"{len(s['phi_mono'])} points from {s['phi_mono'][0]} to {s['phi_mono'][-1]}, denser "
            "around the ordering region 0.65-0.75. Shares its runs with P_hard, eta_hard, fig_Z.",
            dict(mono, e=0.999),
            [("phi", s["phi_mono"]), ("tau_c", s["tau_mono"])], s["tau_mono"], [0.999])

    # P_elastic, eta_elastic, T: tau_c* fixed (1.11e-5 in the paper), several e.
    tau_el = 1.11e-5 if scale == "paper" else stiff
    es_el = s["e_elastic"]
    snap_override = []
    if scale == "paper":  # the grad_snap runs are these runs at phi = 0.84: measure profiles there
        snap_override = [{"where": {"phi": 0.84}, "set": {"measure": FULL_MEASURE}}]
    for fig, what in [("P_elastic", "P* against phi with P_Q*"),
                      ("eta_elastic", "eta* and eta*/eta_E* against phi with eta_L*"),
                      ("T", "T* and T*/T_E* against phi with T_K*")]:
        note = "" if scale == "paper" else (
            f"{fid}tau_c* = {tau_el:g} stands in for the paper's 1.11e-5 (the stiffest tau_c* "
            f"of this scale); e = 0.9999 relaxes over strains far beyond this budget. ")
        out[fig] = campaign(
            scale, fig,
            f"Figure {fig} at {scale} scale: {what}; monodisperse, N = {s['N_mono']}, "
            f"tau_c* = {tau_el:g}, e = {', '.join(map(str, es_el))}. {note}"
            "phi grid as P_hard (not given in the caption); the e = 0.999 runs are shared with "
            "P_hard.",
            dict(mono, tau_c=tau_el),
            [("phi", s["phi_mono"]), ("e", es_el)], [tau_el], es_el, snap_override)

    # grad_snap_mono_e*: phi = 0.84 (caption; the text says 0.76), tau_c* = 1.11e-5.
    for e in [0.99, 0.999, 0.9999]:
        fig = f"grad_snap_mono_e{e}"
        se, ss = s["snap_strain"]
        if scale == "paper":
            se, ss = s["strain"](tau_el, e)
        note = "" if scale == "paper" else (
            f"{fid}N = {s['N_snap']} and tau_c* = {tau_el:g} instead of 2401 and 1.11e-5; a shear "
            "band needs a long strain to form, so its absence here is not evidence. ")
        out[fig] = {
            "name": f"{fig}-{scale}",
            "description": (
                f"Figure {fig} at {scale} scale: velocity profile u(y) and a snapshot; "
                f"monodisperse, phi = 0.84 (the caption's value; the text says 0.76), "
                f"tau_c* = {tau_el:g}, e = {e}. {note}"
                + ("Same run as P_elastic at phi = 0.84." if scale == "paper" else "")),
            "base": dict(mono, N=s["N_snap"], phi=0.84, tau_c=tau_el, e=e, strain_equil=se,
                         strain_sample=ss, measure=FULL_MEASURE),
            "run": {"checkpoint_interval_s": s["checkpoint_interval_s"]},
        }

    # Bidisperse ("polydisperse") figures.
    poly = {"dispersity": "bi", "size_ratio": 0.5, "small_fraction": 0.8}
    for e in s["e_poly"]:
        N = s["N_poly_e09"] if e == 0.9 else s["N_poly"]
        taus = s.get("tau_poly_e09", s["tau_poly"]) if e == 0.9 else s["tau_poly"]
        base = dict(poly, N=N, e=e)
        figs = [f"P_eta_poly_e{e}"]
        if e == 0.9:
            figs += ["P_eta_poly_log_e0.9", "scale_P_eta"]
        if e == 0.998:
            figs += ["P_eta_poly_log_e0.998"]
        for fig in figs:
            kind = {"P_eta_poly_log": "P* and eta* against phi_J - phi (log-log), phi < phi_J",
                    "scale_P_eta": "the collapse P* tau_c*^(4/5), eta* tau_c*^(6/5) against "
                                   "(phi_J - phi)/tau_c*^(2/5), and the plateau exponents",
                    "P_eta_poly_e": "P* and eta* against phi with P_d*, eta_d*, P_J*, eta_J*"}
            k = next(v for key, v in kind.items() if fig.startswith(key))
            out[fig] = campaign(
                scale, fig,
                f"Figure {fig} at {scale} scale: {k}; bidisperse (0.5/1 diameters, number "
                f"fractions 0.8/0.2), N = {N}, e = {e}, tau_c* = "
                f"{', '.join(f'{t:g}' for t in taus)}. The captions give no phi grid: "
                f"{len(s['phi_poly'])} points, dense near phi_J ~ 0.85 where the -1 and OH "
                f"scalings separate. Runs shared by every figure of e = {e}.",
                base, [("phi", s["phi_poly"]), ("tau_c", taus)], taus, [e])

    # At reduced scales e = 0.9 runs with the N of P_eta_poly_e0.9 everywhere, so the figures
    # below share its runs (the paper uses N = 2401 for them, 20000 only for e = 0.9's own).
    n09 = [] if scale == "paper" or s["N_poly_e09"] == s["N_poly"] else [
        {"where": {"e": 0.9}, "set": {"N": s["N_poly_e09"]}}]

    # P_eta_poly_wide: moderate densities, tau_c* 1.11e-3 and 1.11e-5, e = 0.9 and 0.99.
    tw = s["tau_wide"]
    axes = [("phi", s["phi_wide"]), ("tau_c", tw), ("e", [0.9, 0.99])]
    out["P_eta_poly_wide"] = campaign(
        scale, "P_eta_poly_wide",
        f"Figure P_eta_poly_wide at {scale} scale: P* and eta* against phi over a wide range "
        f"with P_d*, eta_d* (phi_max fitted); bidisperse, N = {s['N_poly']}, e = 0.9, 0.99, "
        f"tau_c* = {', '.join(f'{t:g}' for t in tw)} (the paper's commented values are 1.11e-3 "
        f"and 1.11e-5). phi grid (not in the caption): {s['phi_wide'][0]} to "
        f"{s['phi_wide'][-1]}.",
        dict(poly, N=s["N_poly"]), axes, tw, [0.9, 0.99], n09)

    # tauE/tauw and the phase diagram: every e at one stiff tau_c*.
    tau_t = 1.11e-5 if scale == "paper" else stiff
    for fig, what in [("tauE_poly_elastic", "tau_E* and tau_cE* against phi for several e"),
                      ("tauw_poly_elastic", "tau_omega* and tau_c_omega* against phi for several e")]:
        out[fig] = campaign(
            scale, fig,
            f"Figure {fig} at {scale} scale: {what}; bidisperse, N = {s['N_poly']}, tau_c* = "
            f"{tau_t:g} (paper: 1.1e-5), e = {', '.join(map(str, s['e_poly']))}, phi grid as "
            "P_eta_poly_e*.",
            dict(poly, N=s["N_poly"], tau_c=tau_t),
            [("phi", s["phi_poly"]), ("e", s["e_poly"])], [tau_t], s["e_poly"], n09)
    out["phase"] = campaign(
        scale, "phase",
        f"Figure phase at {scale} scale: the (phi, e) plane with the crossover phi_x(e) between "
        f"the -1 and OH regimes, phi_max(e), phi_J and the tau_omega* = 0.01 contour. The "
        f"stiffest tau_c* of the scale, {stiff:g}, is the rigid-limit proxy. Bidisperse, N = "
        f"{s['N_poly']}, e = {', '.join(map(str, s['e_poly']))}; the runs of P_eta_poly_e* at "
        "that tau_c* (the crossover fits use all tau_c* of those campaigns).",
        dict(poly, N=s["N_poly"], tau_c=stiff),
        [("phi", s["phi_poly"]), ("e", s["e_poly"])], [stiff], s["e_poly"], n09)
    return out


def budget(scale, camps):
    """Particle-steps N (strain_equil + strain_sample) t_c / (tau_c dt), shared runs once."""
    seen = {}
    per = {}
    for name, c in camps.items():
        runs = expand(c)
        cost = 0
        for p in runs:
            key = json.dumps(p, sort_keys=True)
            steps = p["N"] * (p["strain_equil"] + p["strain_sample"]) * contact_time(p["e"]) / (p["tau_c"] * DT)
            if key not in seen:
                seen[key] = steps
            cost += steps
        per[name] = (len(runs), cost)
    return per, sum(seen.values()), len(seen)


def expand(c):
    import itertools
    base = dict({"strain_equil": 2.0, "strain_sample": 5.0}, **c["base"])
    axes = [list(item.items())[0] for item in c.get("sweep", {"product": []})["product"]]
    runs = []
    for combo in itertools.product(*[v for _, v in axes]):
        p = dict(base)
        for (k, _), v in zip(axes, combo):
            p[k] = v
        for o in c.get("overrides", []):
            if all(p.get(k) == v for k, v in o["where"].items()):
                p.update(o["set"])
        runs.append(p)
    return runs


def main():
    for scale in SCALES:
        camps = figures(scale)
        os.makedirs(os.path.join(ROOT, scale), exist_ok=True)
        for fig, c in camps.items():
            with open(os.path.join(ROOT, scale, fig + ".json"), "w") as f:
                json.dump(c, f, indent=2)
                f.write("\n")
        top = {"name": scale,
               "description": f"Every figure of Otsuki, Hayakawa, Luding (2010) at {scale} scale.",
               "include": [f"{scale}/{fig}.json" for fig in camps]}
        with open(os.path.join(ROOT, scale + ".json"), "w") as f:
            json.dump(top, f, indent=2)
            f.write("\n")
        if "--budget" in sys.argv:
            per, total, n = budget(scale, camps)
            print(f"== {scale}: {n} distinct runs, {total:.3g} particle-steps")
            for name, (k, cost) in per.items():
                print(f"   {name:26s} {k:4d} runs {cost:10.3g}")


if __name__ == "__main__":
    main()
