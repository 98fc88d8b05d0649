#!/usr/bin/env python3
"""Write a blade table for tailsit: constant geometric pitch, slow-flyer planform.

beta(x) = atan(P / (2 pi x R)) (chord-line pitch angle), and
c/R(x) = c_tip + k x (1 - x)^0.8, a planform like the APC Slow Flyer family
(widest near 0.5 R). No dependencies beyond the standard library.

    python tools/propellers/make_blade.py --diameter-in 11 --pitch-in 7 \
        --out data/propellers/ts11x7.csv
"""
import argparse, math, os, tempfile

p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
p.add_argument("--diameter-in", type=float, required=True)
p.add_argument("--pitch-in", type=float, required=True)
p.add_argument("--blades", type=int, default=2)
p.add_argument("--c-tip", type=float, default=0.06, help="c/R at the tip")
p.add_argument("--k", type=float, default=0.62, help="planform factor")
p.add_argument("--hub", type=float, default=0.15, help="r/R of the first station")
p.add_argument("--airfoil", default="../airfoils/naca4412_re100k.csv")
RE_TABLES = ",".join(
    f"../airfoils/naca4412_re{k}k_n6.csv" for k in (20, 30, 45, 65, 100, 140, 200)
)
p.add_argument(
    "--reynolds-airfoils",
    default=RE_TABLES,
    help="comma-separated tables of the section at several Reynolds numbers "
    "(sections = \"reynolds\"); empty: none",
)
p.add_argument("--out", required=True)
a = p.parse_args()
R = 0.5 * a.diameter_in * 0.0254
P = a.pitch_in * 0.0254
xs = [a.hub + i * (1.0 - a.hub) / 17 for i in range(18)]
lines = [
    "# tailsit propeller blade v1",
    f"# name: TS {a.diameter_in:g}x{a.pitch_in:g} (constant pitch, slow-flyer planform)",
    f"# diameter_m: {2 * R:.4f}",
    f"# blades: {a.blades}",
    f"# airfoil: {a.airfoil}",
    *([f"# reynolds_airfoils: {a.reynolds_airfoils}"] if a.reynolds_airfoils else []),
    "# beta_offset_deg: 0",
    f"# made by: python tools/propellers/make_blade.py --diameter-in {a.diameter_in:g} --pitch-in {a.pitch_in:g}",
    "r_over_R,c_over_R,beta_deg",
]
for x in xs:
    beta = math.degrees(math.atan(P / (2 * math.pi * x * R)))
    c = a.c_tip + a.k * x * (1 - x) ** 0.8
    lines.append(f"{x:.4f},{c:.4f},{beta:.3f}")
fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(a.out)), suffix=".tmp")
with os.fdopen(fd, "w") as f:
    f.write("\n".join(lines) + "\n")
os.replace(tmp, a.out)
print("wrote", a.out)
