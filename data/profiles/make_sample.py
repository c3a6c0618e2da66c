"""Makes sample-road.csv: a 200 m ISO 8608 class B road (Gd(n0) = 64e-6 m^3, w = 2) by harmonic
superposition over 0.01-10 cycles/m with seeded random phases, plus a 0.5 m long, 10 mm high
trapezoid bump (0.1 m ramps) starting at 120 m, sampled every 0.1 m, heights in millimetres above a
survey datum of 52.3 m (ride takes heights relative to the first point). Pure Python, no packages:
    python3 make_sample.py > sample-road.csv
"""
import math
import random

random.seed(8)
GD0, N0, W = 64e-6, 0.1, 2.0
N1, N2, DN = 0.01, 10.0, 0.005
harmonics = []
n = N1
while n <= N2:
    gd = GD0 * (n / N0) ** (-W)
    harmonics.append((n, math.sqrt(2.0 * gd * DN), random.uniform(0.0, 2.0 * math.pi)))
    n += DN


def bump(x):
    s = x - 120.0
    if s <= 0.0 or s >= 0.5:
        return 0.0
    return 0.01 * min(s / 0.1, 1.0, (0.5 - s) / 0.1)


print("# Sample measured profile for ride: made by data/profiles/make_sample.py (see its docstring).")
print("# 200 m, class B road + a 10 mm trapezoid bump at 120-120.5 m; heights above a 52.3 m datum.")
print("distance_m,height_mm")
for i in range(2001):
    x = 0.1 * i
    h = sum(a * math.cos(2.0 * math.pi * n * x + p) for n, a, p in harmonics) + bump(x)
    print(f"{x:.1f},{(52.3 + h) * 1000.0:.3f}")
