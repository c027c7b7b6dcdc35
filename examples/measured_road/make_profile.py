#!/usr/bin/env python3
"""Writes profile.csv: a stand-in for a profilometer's record, so that the example runs anywhere.

It is not a measured road: two wheel tracks 1.8 m apart drawn from ISO 8608's class C spectrum
(G_d(0.1) = 256e-6 m^3, waviness 2, A_r = 0.02 pi^2 G_d(0.1)), coherent at long wavelengths
(gamma^2 = 1 / (1 + (n / 0.15)^2)), with a 1.2 % grade and a 31.2 m level, at stations 0.1 m
apart from x = -420 m to 150 m (deck coordinates: the first support at 0), written to 0.1 mm
as a profilometer would. Replace it by your own record: `x,left,right` in m.
"""
import math
import random

random.seed(8608)
GD, PERIOD, NMAX = 256e-6, 570.0, 2.83
A_R = 0.02 * math.pi ** 2 * GD
N = math.ceil(NMAX * PERIOD)
dn = 1.0 / PERIOD
terms = []
for i in range(1, N + 1):
    n = i * dn
    a = math.sqrt(4 * A_R * (n * 2 * math.pi) ** -2 * dn)
    left = random.uniform(0, 2 * math.pi)
    gamma = 1.0 / math.sqrt(1 + (n / 0.15) ** 2)
    # The right track's phase: the left's turned by a uniform delta with sin(w) / w = gamma.
    lo, hi = 0.0, math.pi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if math.sin(mid) / mid > gamma else (lo, mid)
    terms.append((2 * math.pi * n, a, left, left + lo * random.uniform(-1, 1)))

with open("profile.csv", "w") as out:
    out.write("# synthetic class C record (make_profile.py); x, left and right elevation in m\n")
    out.write("x,left,right\n")
    for j in range(5701):
        x = -420.0 + 0.1 * j
        base = 31.2 + 0.012 * x
        zl = base + sum(a * math.cos(k * x + t) for k, a, t, _ in terms)
        zr = base + sum(a * math.cos(k * x + t) for k, a, _, t in terms)
        out.write(f"{x:.1f},{zl:.4f},{zr:.4f}\n")
