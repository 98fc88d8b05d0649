#!/usr/bin/env python3
"""Make a full-circle (-180..+180 deg) airfoil table for tailsit.

The attached range comes from NeuralFoil (a physics-informed neural network
trained on XFOIL, PyPI package ``neuralfoil``) at the given Reynolds number.
Outside it the table is blended into a post-stall model of a thin section
(the "modified NACA 0012" data of the paper's Section III.D, Step 1):

* post-stall (``--post-stall``): flat plate (default), cn = cd90 sin(a),
  cl = cn cos(a), cd = cd0 + cn sin(a); Lindenburg's stalled-section normal force,
  cn = cd90 sin(a) / (0.56 + 0.44 |sin a|) with a chordwise ct = cd0/2 cos(a);
  or Viterna & Corrigan from the attached range's ends. Chosen against Sheldahl &
  Klimas (NACA 0012, 0015) in tests/val_airfoils.rs,
* reverse flow near +-180 deg: the attached curve of the symmetric section
  at b = a -+ 180 deg, scaled by ``--reverse-scale`` (the sharp trailing edge
  now leads, so it stalls early), with its drag multiplied by 2.5
  (Sheldahl & Klimas measure cd(180) ~ 2.5 cd(0) for NACA 0012),
* pitching moment about the quarter chord from the normal force with the
  centre of pressure x_cp/c = 0.5 - 0.25 cos(a) (0.25 attached, 0.5 at 90 deg,
  0.75 in reverse flow).

Blends use a C1 smoothstep over ``--blend`` degrees beyond each end of the
attached range. Symmetric sections (``--symmetric``) are symmetrised exactly
(cl, cm odd; cd even).

Usage (the commands that made the committed tables are in data/airfoils/README.md):

    python tools/airfoils/make_table.py --airfoil naca4412 --re 2e5 \
        --attached -16 20 --out data/airfoils/naca4412_re200k.csv

Needs: pip install neuralfoil  (pulls numpy and aerosandbox).
"""
import argparse
import math
import os
import sys
import tempfile

import numpy as np


def smoothstep(t):
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def read_coordinates(path):
    """Section coordinates (x/c, y/c) from a text file: comma- or whitespace-separated
    rows, non-numeric lines (headers, comments) skipped, in the usual order (trailing
    edge over the upper surface to the leading edge and back along the lower one)."""
    rows = []
    with open(path) as f:
        for line in f:
            parts = line.replace(",", " ").split()
            try:
                v = [float(x) for x in parts]
            except ValueError:
                continue
            if len(v) == 2:
                rows.append(v)
    if len(rows) < 20:
        raise SystemExit(f"{path}: expected at least 20 coordinate rows (x/c y/c), got {len(rows)}")
    return np.asarray(rows)


def neuralfoil_polar(airfoil, alpha_deg, re, model_size, n_crit=9.0):
    """NeuralFoil polar of a named section (NACA 4-digit) or of an `asb.Airfoil`."""
    import aerosandbox as asb
    import neuralfoil as nf

    foil = airfoil if isinstance(airfoil, asb.Airfoil) else asb.Airfoil(airfoil)
    r = nf.get_aero_from_airfoil(
        airfoil=foil, alpha=alpha_deg, Re=re, model_size=model_size,
        n_crit=n_crit,
    )
    return np.asarray(r["CL"]), np.asarray(r["CD"]), np.asarray(r["CM"])


def make(args):
    section = args.airfoil
    if args.coordinates:
        import aerosandbox as asb

        section = asb.Airfoil(name=args.airfoil, coordinates=read_coordinates(args.coordinates))
    # Output grid: fine in and near the attached range, coarser beyond.
    lo, hi = args.attached
    fine = np.arange(-40.0, 40.0 + 1e-9, 0.5)
    coarse = np.arange(-180.0, 180.0 + 1e-9, 2.0)
    alpha = np.unique(np.concatenate([coarse[np.abs(coarse) > 40.0], fine]))
    a = np.radians(alpha)

    # Attached data (NeuralFoil), evaluated only where it is used.
    pad = args.blend
    att_mask = (alpha >= lo - pad) & (alpha <= hi + pad)
    cl_att = np.zeros_like(alpha)
    cd_att = np.zeros_like(alpha)
    cm_att = np.zeros_like(alpha)
    cl_att[att_mask], cd_att[att_mask], cm_att[att_mask] = neuralfoil_polar(
        section, alpha[att_mask], args.re, args.model_size, args.ncrit
    )

    # Reverse-flow attached data of the symmetric base section.
    beta = (alpha + 180.0) % 360.0 - 180.0  # 0 at +-180 deg
    beta = np.where(alpha > 0, alpha - 180.0, alpha + 180.0)
    rev_lim = args.reverse_stall
    rev_mask = np.abs(beta) <= rev_lim + pad
    cl_rev = np.zeros_like(alpha)
    cd_rev = np.zeros_like(alpha)
    if rev_mask.any():
        c_l, c_d, _ = neuralfoil_polar(args.base, beta[rev_mask], args.re, args.model_size, args.ncrit)
        cl_rev[rev_mask] = args.reverse_scale * c_l
        cd_rev[rev_mask] = 2.5 * c_d

    # Post-stall model (the name keeps "fp" for the flat plate, the default).
    if args.post_stall == "flat_plate":
        cn_fp = args.cd90 * np.sin(a)
        cl_fp = cn_fp * np.cos(a)
        cd_fp = args.cd0_fp + cn_fp * np.sin(a)
    elif args.post_stall == "lindenburg":
        # Lindenburg (ECN-C--03-025, 2003), after Hoerner: the normal force of a stalled
        # section, cn = cd90 sin(a) / (0.56 + 0.44 |sin(a)|), and a small chordwise force
        # ct = 0.5 cd0 cos(a) (skin friction along the chord)
        sa = np.sin(a)
        cn = args.cd90 * sa / (0.56 + 0.44 * np.abs(sa))
        ct = 0.5 * args.cd0_fp * np.cos(a)
        cl_fp = cn * np.cos(a) - ct * sa
        cd_fp = cn * sa + ct * np.cos(a)
    elif args.post_stall == "viterna":
        # Viterna & Corrigan (1982): continuous with the attached data at the stall
        # angle a_s (the attached range's end), cd_max = cd90 at 90 deg; applied on
        # each side by the angle folded into [0, 90] deg, odd in cl
        def side(edge_deg):
            s_ = np.radians(edge_deg)
            cl_s, cd_s, _ = neuralfoil_polar(section, np.array([edge_deg]), args.re, args.model_size, args.ncrit)
            cl_s, cd_s = float(cl_s[0]), float(cd_s[0])
            b1 = args.cd90
            a1 = b1 / 2.0
            a2 = (cl_s - b1 * np.sin(s_) * np.cos(s_)) * np.sin(s_) / np.cos(s_) ** 2
            b2 = (cd_s - b1 * np.sin(s_) ** 2) / np.cos(s_)
            return a1, a2, b1, b2
        cl_fp = np.zeros_like(alpha)
        cd_fp = np.zeros_like(alpha)
        # the angle off the chord line folded into 0..90 deg (kept off 0 for 1/sin)
        f = np.maximum(np.abs(np.arcsin(np.clip(np.sin(a), -1, 1))), np.radians(1.0))
        # lift has the sign of sin(2a) (positive in the first and third quadrants)
        sgn = np.sign(np.sin(2 * a))
        for upper, edge in ((True, hi), (False, lo)):
            a1, a2, b1, b2 = side(edge)
            cl_side = a1 * np.sin(2 * f) + a2 * np.cos(f) ** 2 / np.sin(f)
            cd_side = b1 * np.sin(f) ** 2 + b2 * np.cos(f)
            use = (np.sin(a) >= 0) if upper else (np.sin(a) < 0)
            cl_fp = np.where(use, sgn * np.abs(cl_side), cl_fp)
            cd_fp = np.where(use, cd_side, cd_fp)
        cd_fp = np.maximum(cd_fp, args.cd0_fp)
    else:
        raise SystemExit(f"unknown --post-stall {args.post_stall}")

    # Blend weights.
    w_att = np.where(
        alpha > hi, 1.0 - smoothstep((alpha - hi) / pad),
        np.where(alpha < lo, 1.0 - smoothstep((lo - alpha) / pad), 1.0),
    )
    w_rev = 1.0 - smoothstep((np.abs(beta) - rev_lim) / pad)
    w_rev = np.where(np.abs(beta) <= rev_lim, 1.0, w_rev) * (1.0 - w_att)

    w_fp = 1.0 - w_att - w_rev
    cl = w_att * cl_att + w_rev * cl_rev + w_fp * cl_fp
    cd = w_att * cd_att + w_rev * cd_rev + w_fp * cd_fp
    # Moment: attached from NeuralFoil, elsewhere from the normal force.
    cn = cl * np.cos(a) + cd * np.sin(a)
    xcp = 0.5 - 0.25 * np.cos(a)
    cm_post = -cn * (xcp - 0.25)
    cm = w_att * cm_att + (1.0 - w_att) * cm_post

    if args.symmetric:
        # alpha grid is symmetric: index i <-> n-1-i
        cl = 0.5 * (cl - cl[::-1])
        cm = 0.5 * (cm - cm[::-1])
        cd = 0.5 * (cd + cd[::-1])
    # periodic closure
    cl[-1], cd[-1], cm[-1] = cl[0], cd[0], cm[0]
    return alpha, cl, cd, cm


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--airfoil", required=True,
                   help="NACA 4-digit name, e.g. naca4412 (with --coordinates: the section's name)")
    p.add_argument("--coordinates", default=None,
                   help="section coordinates file (x/c y/c rows) instead of a NACA name")
    p.add_argument("--re", type=float, required=True, help="Reynolds number")
    p.add_argument("--attached", type=float, nargs=2, required=True, metavar=("LO", "HI"),
                   help="attached range from NeuralFoil, deg")
    p.add_argument("--base", default="naca0012", help="symmetric section for reverse flow")
    p.add_argument("--blend", type=float, default=6.0, help="blend width, deg")
    p.add_argument("--cd90", type=float, default=1.8, help="flat-plate drag at 90 deg")
    p.add_argument("--cd0-fp", type=float, default=0.02, help="flat-plate skin friction")
    p.add_argument("--post-stall", default="flat_plate", choices=["flat_plate", "lindenburg", "viterna"],
                   help="post-stall model beyond the attached range")
    p.add_argument("--reverse-stall", type=float, default=8.0, help="reverse-flow stall, deg off 180")
    p.add_argument("--reverse-scale", type=float, default=0.8, help="reverse-flow lift factor")
    p.add_argument("--symmetric", action="store_true", help="symmetrise (symmetric sections)")
    p.add_argument("--model-size", default="large", help="NeuralFoil model size")
    p.add_argument("--ncrit", type=float, default=9.0,
                   help="transition criterion (e^N); 9 = XFOIL's average wind tunnel")
    p.add_argument("--out", required=True, help="output CSV file")
    args = p.parse_args(argv)
    if not args.attached[0] < 0.0 < args.attached[1]:
        p.error("--attached must bracket 0 deg")

    alpha, cl, cd, cm = make(args)
    import neuralfoil

    header = [
        "# tailsit airfoil table v1",
        f"# airfoil: {args.airfoil}",
        f"# reynolds: {args.re:.0f}",
    ] + ([f"# ncrit: {args.ncrit:g}"] if args.ncrit != 9.0 else []) + [
        f"# attached_deg: {args.attached[0]:g} {args.attached[1]:g}",
        f"# source: NeuralFoil {getattr(neuralfoil, '__version__', '?')} ({args.model_size}) "
        f"attached; {args.post_stall.replace('_', ' ')} cd90={args.cd90:g} post-stall; reverse flow from {args.base}",
        "# made by: python tools/airfoils/make_table.py " + " ".join(sys.argv[1:] if argv is None else argv),
        "alpha_deg,cl,cd,cm",
    ]
    out_dir = os.path.dirname(os.path.abspath(args.out))
    fd, tmp = tempfile.mkstemp(dir=out_dir, suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write("\n".join(header) + "\n")
        for row in zip(alpha, cl, cd, cm):
            f.write("%.2f,%.5f,%.5f,%.5f\n" % row)
    os.replace(tmp, args.out)
    print(f"wrote {args.out}: {len(alpha)} rows, cl_max {cl.max():.3f}, cd(0) {np.interp(0, alpha, cd):.4f}")


if __name__ == "__main__":
    main()
