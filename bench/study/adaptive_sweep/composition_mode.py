#!/usr/bin/env python3
"""Box-scale composition fluctuations of a bidisperse run's snapshots (issue 7, phi = 0.70).

For each run directory given (result.h5 and summary.json: `jamflow sim --out DIR` or a workspace's
runs/<id>/, of a run with "snapshots" in its measure list) prints P*, its bar and
S(k) at every snapshot: the power of the concentration mode c(k) = (N_l rho_s(k) - N_s rho_l(k)) / N
(rho_a(k) = sum over species a of exp(i k.r)), normalised by its value for independently placed
species, N_s N_l / N (so a random placement gives S ~ Exp(1), mean 1). k = 2 pi (kx, ky) / L;
the default (0, 1) is a composition wave along the gradient direction y, the mode simple shear
cannot mix (modes with kx != 0 are tilted to ever larger ky and die by diffusion).
Standard library plus h5dump (Debian: hdf5-tools); no numpy.

  composition_mode.py [--k KX KY] RUN_DIR ... > composition_mode.csv
"""
import argparse
import cmath
import csv
import json
import math
import os
import re
import subprocess
import sys


def dataset(path, name):
    out = subprocess.run(["h5dump", "-d", name, "-w", "0", "-y", path], capture_output=True, text=True, check=True).stdout
    body = out.split("DATA {", 1)[1].rsplit("}", 2)[0]
    return [float(v) for v in re.findall(r"[-+0-9.eE]+(?=[,\s])", body)]


def attribute(path, name):
    out = subprocess.run(["h5dump", "-a", name, path], capture_output=True, text=True, check=True).stdout
    return float(re.findall(r"\(0\): ([-+0-9.eE]+)", out)[0])


def snapshot_count(path):
    out = subprocess.run(["h5dump", "-n", path], capture_output=True, text=True, check=True).stdout
    return len(re.findall(r"group\s+/snapshots/\d+\s", out))


def mode_power(x, y, diameter, L, kx, ky):
    cut = 0.5 * (min(diameter) + max(diameter))
    small = [i for i, d in enumerate(diameter) if d < cut]
    large = [i for i, d in enumerate(diameter) if d >= cut]
    n_s, n_l, n = len(small), len(large), len(diameter)
    if n_s == 0 or n_l == 0:
        raise SystemExit("composition_mode.py: needs two species (a bidisperse run)")
    rho = lambda idx: sum(cmath.exp(2j * math.pi * (kx * x[i] + ky * y[i]) / L) for i in idx)
    c = (n_l * rho(small) - n_s * rho(large)) / n
    return abs(c) ** 2 / (n_s * n_l / n)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--k", nargs=2, type=int, default=[0, 1], metavar=("KX", "KY"))
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    w = csv.writer(sys.stdout)
    header = None
    for run in a.runs:
        h5 = os.path.join(run, "result.h5")
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)
        L = attribute(h5, "/final_state/L")
        powers = []
        for k in range(snapshot_count(h5)):
            g = f"/snapshots/{k}/"
            powers.append(mode_power(dataset(h5, g + "x"), dataset(h5, g + "y"), dataset(h5, g + "diameter"), L, *a.k))
        if header is None:
            header = ["run", "seed", "P_star", "P_star_err", "T_star"] + [f"S_snapshot{k}" for k in range(len(powers))]
            w.writerow(header)
        w.writerow([run, summary["parameters"]["seed"], summary["P_star"]["mean"], summary["P_star"]["err"],
                    summary["T_star"]["mean"]] + [f"{p:.4f}" for p in powers])


if __name__ == "__main__":
    main()
