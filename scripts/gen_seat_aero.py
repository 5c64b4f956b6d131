#!/usr/bin/env python3
"""Writes the representative seat/man aerodynamic table of configs/systems/seu3a.yaml.

TR-3098 gives no SEU-3/A aero data (its refs. 4, 17-19 are wind-tunnel reports not
reproduced). This ASSUMED model is a bluff body:
  force coefficient along the relative wind, C_D(M) = 1.0 * (1 + 0.35 M^2) on S_S;
  body components C_X = -C_D cos(b) cos(a), C_Y = -C_D sin(b), C_Z = -C_D cos(b) sin(a)
  (a = atan2(w, u), b = asin(v/V), so the force opposes the relative wind exactly);
  weak static stability: C_m = -0.15 sin(a) cos(b), C_n = 0.10 sin(b), C_l = 0.
Usage: python3 scripts/gen_seat_aero.py > /tmp/aero.yaml (then paste under
aerodynamics.seat_man). The man-alone table of the same file is
  python3 scripts/gen_seat_aero.py --cm 0.05 --cn 0.0
(bluff body, nearly neutral in pitch and yaw). Deterministic: same output every run.
"""
import argparse
import math

ap = argparse.ArgumentParser()
ap.add_argument("--cd", type=float, default=1.0)
ap.add_argument("--cm", type=float, default=0.15)
ap.add_argument("--cn", type=float, default=0.10)
ap.add_argument("--indent", type=int, default=4)
args = ap.parse_args()

alpha = list(range(0, 361, 30))
beta = list(range(-90, 91, 30))
mach = [0.0, 0.4, 0.8, 1.2]


def coeffs(a_deg, b_deg, m):
    a, b = math.radians(a_deg), math.radians(b_deg)
    cd = args.cd * (1.0 + 0.35 * m * m)
    return {
        "C_X": -cd * math.cos(b) * math.cos(a),
        "C_Y": -cd * math.sin(b),
        "C_Z": -cd * math.cos(b) * math.sin(a),
        "C_l": 0.0,
        "C_m": -args.cm * math.sin(a) * math.cos(b),
        "C_n": args.cn * math.sin(b),
    }


def fmt(v):
    v = 0.0 if abs(v) < 5e-10 else v
    return f"{v:.6f}"


ind = " " * args.indent
print(f"{ind}alpha_deg: {{breakpoints: {alpha}, extrapolation: periodic}}")
print(f"{ind}beta_deg: {{breakpoints: {beta}, extrapolation: clamp}}")
print(f"{ind}mach: {{breakpoints: {mach}, extrapolation: clamp}}")
for name in ["C_X", "C_Y", "C_Z", "C_l", "C_m", "C_n"]:
    print(f"{ind}{name}:   # [alpha][beta][mach]")
    for a in alpha:
        rows = []
        for b in beta:
            rows.append("[" + ", ".join(fmt(coeffs(a, b, m)[name]) for m in mach) + "]")
        print(f"{ind}  - [" + ", ".join(rows) + "]")
