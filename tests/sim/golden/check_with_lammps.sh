#!/usr/bin/env bash
# Cross-checks tests/sim/golden_forces.hpp against LAMMPS (Debian's `lammps`, binary lmp):
# writes the golden configuration as a LAMMPS data file, runs in.golden, prints the largest
# force difference. Measured 2026-12-12: 2.0e-11 (the limit set by LAMMPS' finite-difference
# shear rate of the ghost images, see in.golden). Not run in CI: LAMMPS is no dependency.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - "$here/../golden_forces.hpp" "$dir" <<'PY'
import re, sys
src = open(sys.argv[1]).read()
def arr(n):
    return [float(v) for v in re.search(r'double %s\[\] = \{(.*?)\};' % n, src, re.S).group(1).split(',') if v.strip()]
scal = dict(re.findall(r'(\w+) = ([-0-9.e]+)', src))
d, x, y, vx, vy, fx, fy = (arr(n) for n in ('diameter', 'x', 'y', 'vx', 'vy', 'fx', 'fy'))
L, off = float(scal['L']), float(scal['offset'])
with open(sys.argv[2] + '/g.data', 'w') as f:
    f.write("golden\n\n%d atoms\n1 atom types\n\n0 %r xlo xhi\n%r %r ylo yhi\n-0.5 0.5 zlo zhi\n%r 0 0 xy xz yz\n\n"
            "Atoms # sphere\n\n" % (len(x), L, -L / 2, L / 2, off))
    f.writelines("%d 1 %r 1 %r %r 0\n" % (k + 1, d[k], x[k], y[k]) for k in range(len(x)))
    f.write("\nVelocities\n\n")
    f.writelines("%d %r %r 0 0 0 0\n" % (k + 1, vx[k], vy[k]) for k in range(len(x)))
with open(sys.argv[2] + '/ref.txt', 'w') as f:
    f.writelines("%d %r %r\n" % (k + 1, fx[k], fy[k]) for k in range(len(x)))
PY
lmp -in "$here/in.golden" -var dir "$dir" -log none -screen none
python3 - "$dir" <<'PY'
import sys
ref = {int(l.split()[0]): tuple(map(float, l.split()[1:])) for l in open(sys.argv[1] + '/ref.txt')}
step0 = open(sys.argv[1] + '/f.dump').read().split('ITEM: ATOMS id fx fy\n')[1].split('ITEM')[0]
worst = max(max(abs(float(a) - ref[int(i)][0]), abs(float(b) - ref[int(i)][1]))
            for i, a, b in (l.split() for l in step0.splitlines() if l.strip()))
print("largest |f_LAMMPS - f_golden| = %.3g" % worst)
PY
