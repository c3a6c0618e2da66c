#!/usr/bin/env python3
"""Independent evaluation of the ISO 8041-1:2017 frequency weightings (a cross-check, not the standard).

Run from the repository root (needs numpy, scipy, mpmath; NOT run by CI):

    python3 -m venv /tmp/refvenv && /tmp/refvenv/bin/pip install numpy scipy mpmath
    /tmp/refvenv/bin/python crates/ride-iso/tests/data/make_iso8041_formula.py

What it is. ISO 8041-1 Formula (5), H(s) = Hh(s) Hl(s) Ht(s) Hs(s), written out here from the
standard's Formulae (1)-(4) and the Table 3 parameters below (typed for this script, not taken from
ride's code), with

    Hh = 1/(1 + w1/(Q1 s) + (w1/s)^2)                    high-pass,  Q1 = 1/sqrt(2)
    Hl = 1/(1 + s/(Q2 w2) + (s/w2)^2)                    low-pass,   Q2 = 1/sqrt(2)
    Ht = K (1 + s/w3)/(1 + s/(Q4 w4) + (s/w4)^2)         a-v transition with the gain K
    Hs = (w5/w6)^2 (1 + s/(Q5 w5) + (s/w5)^2)/(1 + s/(Q6 w6) + (s/w6)^2)   upward step

(w = 2 pi f; an infinite corner makes its factor 1). It is evaluated two ways: stage by stage in
mpmath at 30 digits (the values written out), and as scipy.signal.freqs of the expanded numerator
and denominator polynomials (numpy.polymul), which must agree to 1e-10.

Writes, next to this script (deterministic output):
    iso8041_formula.csv   curve, frequency_hz = 10^(k/20) for k = -60..76, re and im of H(j 2 pi f)

and prints how far the Annex B transcription (iso8041_annex_b.csv) lies from the formula, per curve,
in units of half the last printed digit (< 1 everywhere: the transcription has no typing error and
the tables are the rounded formula). The parameters are the doubles a Rust program parses
(mpf(float)), so the values are the exact answer for ride's f64 inputs.
"""

import csv
import math
import os

import mpmath as mp
import numpy as np
from scipy import signal

mp.mp.dps = 30
HERE = os.path.dirname(os.path.abspath(__file__))
INF = math.inf
TWO_PI = 2.0 * math.pi

# ISO 8041-1:2017 Table 3: f1, f2, f3, f4, Q4, f5, Q5, f6, Q6 (Hz) and the gain K.
# (The same table appears as "Table 3.1, source: ISO 8041" in the Larson Davis HVM200 reference
# manual.) Q1 = Q2 = 1/sqrt(2) for every curve. Wh and Wm use the exact corners of the standard.
TABLE3 = {
    "wb": (0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024),
    "wc": (0.4, 100.0, 8.0, 8.0, 0.63, INF, 1.0, INF, 1.0, 1.0),
    "wd": (0.4, 100.0, 2.0, 2.0, 0.63, INF, 1.0, INF, 1.0, 1.0),
    "we": (0.4, 100.0, 1.0, 1.0, 0.63, INF, 1.0, INF, 1.0, 1.0),
    "wf": (0.08, 0.63, INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1.0),
    "wh": (10**0.8, 10**3.1, 100 / TWO_PI, 100 / TWO_PI, 0.64, INF, 1.0, INF, 1.0, 1.0),
    "wj": (0.4, 100.0, INF, INF, 1.0, 3.75, 0.91, 5.32, 0.91, 1.0),
    "wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
    "wm": (10**-0.1, 100.0, 1 / (0.028 * TWO_PI), 1 / (0.028 * TWO_PI), 0.5, INF, 1.0, INF, 1.0, 1.0),
}
Q12 = 1.0 / math.sqrt(2.0)


def h_mp(curve, f):
    """Formula (5) at f Hz, stage by stage, in mpmath."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6, k = TABLE3[curve]
    s = 2j * mp.pi * mp.mpf(f)
    w = lambda x: 2 * mp.pi * mp.mpf(x)  # noqa: E731
    q12 = 1 / mp.sqrt(2)
    hh = 1 / (1 + w(f1) / (q12 * s) + (w(f1) / s) ** 2)
    hl = 1 / (1 + s / (q12 * w(f2)) + (s / w(f2)) ** 2)
    ht = mp.mpf(k) * (1 if f3 == INF else 1 + s / w(f3))
    if f4 != INF:
        ht /= 1 + s / (mp.mpf(q4) * w(f4)) + (s / w(f4)) ** 2
    hs = 1
    if f5 != INF:
        num = 1 + s / (mp.mpf(q5) * w(f5)) + (s / w(f5)) ** 2
        den = 1 + s / (mp.mpf(q6) * w(f6)) + (s / w(f6)) ** 2
        hs = num / den * (w(f5) / w(f6)) ** 2
    return hh * hl * ht * hs


def polynomials(curve):
    """Numerator and denominator of Formula (5) in descending powers of s (numpy/scipy order)."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6, k = TABLE3[curve]
    w1, w2 = TWO_PI * f1, TWO_PI * f2
    num = np.array([1.0, 0.0, 0.0]) * w2**2 * k  # s^2 (high-pass) times w2^2 (low-pass) times K
    den = np.polymul([1.0, w1 / Q12, w1**2], [1.0, w2 / Q12, w2**2])
    if f3 != INF:
        num = np.polymul(num, [1.0 / (TWO_PI * f3), 1.0])
    if f4 != INF:
        w4 = TWO_PI * f4
        den = np.polymul(den, [1.0 / w4**2, 1.0 / (q4 * w4), 1.0])
    if f5 != INF:
        w5, w6 = TWO_PI * f5, TWO_PI * f6
        num = np.polymul(num, np.array([1.0 / w5**2, 1.0 / (q5 * w5), 1.0]) * (w5 / w6) ** 2)
        den = np.polymul(den, [1.0 / w6**2, 1.0 / (q6 * w6), 1.0])
    return num, den


def half_unit(v):
    """Half a unit of the 4th significant figure of v."""
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(v))) - 3)


def main():
    exponents = range(-60, 77)
    rows = []
    worst_scipy = 0.0
    for curve in TABLE3:
        freqs = [10.0 ** (k / 20.0) for k in exponents]
        num, den = polynomials(curve)
        _, h_sp = signal.freqs(num, den, worN=TWO_PI * np.array(freqs))
        for f, hs in zip(freqs, h_sp):
            h = h_mp(curve, f)
            worst_scipy = max(worst_scipy, float(abs(complex(h) - hs) / abs(h)))
            rows.append((curve, f, float(h.real), float(h.imag)))
    assert worst_scipy < 1e-10, worst_scipy
    with open(os.path.join(HERE, "iso8041_formula.csv"), "w", newline="") as out:
        out.write(
            "# ISO 8041-1 Formula (5) with the Table 3 parameters, evaluated in mpmath (30 digits) by\n"
            "# make_iso8041_formula.py; an independent cross-check of ride's weightings, NOT the\n"
            "# standard's tables (those are iso8041_annex_b.csv). scipy.signal.freqs of the expanded\n"
            f"# polynomials agrees to {worst_scipy:.1e} (relative).\n"
        )
        w = csv.writer(out, lineterminator="\n")
        w.writerow(["curve", "frequency_hz", "re", "im"])
        for curve, f, re, im in rows:
            w.writerow([curve, repr(f), repr(re), repr(im)])
    print(f"iso8041_formula.csv: {len(rows)} rows; mpmath vs scipy.signal.freqs {worst_scipy:.1e}")

    # The Annex B transcription against the formula.
    worst = {}
    with open(os.path.join(HERE, "iso8041_annex_b.csv")) as src:
        lines = (line for line in src if not line.startswith("#"))
        for r in csv.DictReader(lines):
            n = int(r["band_n"])
            h = h_mp(r["curve"], mp.mpf(10) ** (mp.mpf(n) / 10))
            factor, phase = float(r["factor"]), float(r["phase_deg"])
            dm = abs(float(abs(h)) - factor)
            dp = abs((float(mp.degrees(mp.arg(h))) - phase + 180.0) % 360.0 - 180.0)
            w = worst.setdefault(r["curve"], [0.0, 0.0, 0.0, 0.0])
            w[0] = max(w[0], dm / factor)
            w[1] = max(w[1], dp)
            w[2] = max(w[2], dm / half_unit(factor))
            w[3] = max(w[3], dp / half_unit(phase))
    print("Annex B transcription vs Formula (5):")
    for curve, (rel, deg, mu, pu) in worst.items():
        print(
            f"  {curve}: magnitude {rel:.2e} relative ({mu:.3f} half-units), "
            f"phase {deg:.4f} deg ({pu:.3f} half-units)"
        )
        assert mu < 1.0 and pu < 1.0, curve


if __name__ == "__main__":
    main()
