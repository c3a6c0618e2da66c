#!/usr/bin/env python3
"""Independent reference for ride-time's ISO 2631-1 evaluation of a recording (numpy + scipy).

Run from the repository root (NOT run by CI; the Rust tests read the files it writes):

    python3 -m venv /tmp/venv-eval && /tmp/venv-eval/bin/pip install numpy scipy
    /tmp/venv-eval/bin/python crates/ride-time/tests/data/evaluate/make_reference.py

Writes, next to this script (deterministic: numpy's PCG64 with a fixed seed):
    recording.csv        10 s at 400 Hz: time_s, seat_x_m_s2, seat_y_m_s2, seat_z_g, floor_z_m_s2
                         (values written with 9 significant digits; the reference is computed on
                         the numbers as written, read back, and seat_z_g times 9.80665)
    reference.csv        method,channel,quantity,value: a_w, vdv, mtvv, peak, crest per channel for
                         the filter and the fft weighting, and seat_percent
    transmissibility.csv frequency_hz,magnitude,phase_deg,coherence of floor_z -> seat_z (unweighted),
                         and gxx, the floor's PSD (m^2/s^4/Hz; near 0 at Nyquist, where the
                         floor's Butterworth low-pass has its zero and H1 is ill-conditioned)

What is independent of ride:
  * the weightings are written here from ISO 2631-1:1997 Annex A (Table A.2 parameters): band
    limit (Butterworth high-pass f1, low-pass f2, Q = 1/sqrt 2), transition
    (1 + s/w3)/(1 + s/(Q4 w4) + s^2/w4^2), step (w5/w6)^2 (1 + s/(Q5 w5) + s^2/w5^2)/(1 + s/(Q6 w6)
    + s^2/w6^2), realised here as a series connection of controllable canonical sections;
  * the filter method is scipy.signal.lsim with interp=True, i.e. the exact response to the input
    joined by straight lines between samples (FOH), from rest;
  * the fft method multiplies numpy's FFT of the zero-padded record by W(j 2 pi f) (the conjugate at
    negative frequencies, the real part at Nyquist) and inverts. The padded length is ride's rule
    (n plus the time the slowest pole takes to decay by 1e-12, up to a power of two), because the
    band limit of W at Nyquist makes the discrete impulse response decay slowly and the result
    depends on the padded length at that level;
  * the metrics: a_w = sqrt(mean a_w^2), VDV = (sum a_w^4 / fs)^(1/4), MTVV = the largest mean
    square over 400 consecutive samples (1 s, linear window), square-rooted, peak max|a_w|,
    crest = peak / a_w, SEAT% = 100 a_w(seat_z) / a_w(floor_z);
  * the transmissibility: scipy.signal.csd(floor, seat) / welch(floor), coherence
    |Pxy|^2 / (Pxx Pyy), Hann window, nperseg 256, noverlap 128, detrend 'constant'.
"""

import math
import os

import numpy as np
from scipy import signal

HERE = os.path.dirname(os.path.abspath(__file__))
FS = 400.0
DURATION_S = 10.0
G = 9.80665
SEGMENT = 256

CURVES = {
    # f1, f2, (f3, f4, Q4), (f5, Q5, f6, Q6)
    "wk": (0.4, 100.0, (12.5, 12.5, 0.63), (2.37, 0.91, 3.35, 0.91)),
    "wd": (0.4, 100.0, (2.0, 2.0, 0.63), None),
}


def sections(curve):
    """Second-order sections (num [b2, b1, b0], den [1, a1, a0]) of ISO 2631-1 Annex A."""
    f1, f2, transition, step = CURVES[curve]
    w = lambda f: 2.0 * math.pi * f
    q = 1.0 / math.sqrt(2.0)
    w1, w2 = w(f1), w(f2)
    out = [
        ([1.0, 0.0, 0.0], [1.0, w1 / q, w1 * w1]),
        ([0.0, 0.0, w2 * w2], [1.0, w2 / q, w2 * w2]),
    ]
    f3, f4, q4 = transition
    w3, w4 = w(f3), w(f4)
    out.append(([0.0, w4 * w4 / w3, w4 * w4], [1.0, w4 / q4, w4 * w4]))
    if step is not None:
        f5, q5, f6, q6 = step
        w5, w6 = w(f5), w(f6)
        out.append(([1.0, w5 / q5, w5 * w5], [1.0, w6 / q6, w6 * w6]))
    return out


def response(curve, f):
    s = 2j * math.pi * np.asarray(f, dtype=float)
    h = np.ones_like(s)
    for num, den in sections(curve):
        h = h * np.polyval(num, s) / np.polyval(den, s)
    return h


def state_space(curve):
    """Series connection of the sections, each in controllable canonical form."""
    a = np.zeros((0, 0))
    b = np.zeros((0, 1))
    c = np.zeros((1, 0))
    d = np.array([[1.0]])
    for num, den in sections(curve):
        b2, b1, b0 = num
        _, a1, a0 = den
        ai = np.array([[0.0, 1.0], [-a0, -a1]])
        bi = np.array([[0.0], [1.0]])
        ci = np.array([[b0 - b2 * a0, b1 - b2 * a1]])
        di = np.array([[b2]])
        n = a.shape[0]
        a = np.block([[a, np.zeros((n, 2))], [bi @ c, ai]])
        b = np.vstack([b, bi @ d])
        c = np.hstack([di @ c, ci])
        d = di @ d
    return a, b, c, d


def weight_filter(curve, x):
    t = np.arange(len(x)) / FS
    _, y, _ = signal.lsim(state_space(curve), x, t, interp=True)
    return y


def settling_time_s(curve):
    slowest = math.inf
    for _, (_, a1, a0) in sections(curve):
        disc = a1 * a1 - 4.0 * a0
        rate = 0.5 * a1 if disc < 0 else a0 / (0.5 * (a1 + math.sqrt(disc)))
        slowest = min(slowest, rate)
    return math.log(1e12) / slowest


def weight_fft(curve, x):
    n = len(x)
    pad = math.ceil(settling_time_s(curve) * FS)
    length = 1 << (n + max(pad, 1) - 1).bit_length()
    spectrum = np.fft.fft(np.concatenate([x, np.zeros(length - n)]))
    k = np.arange(length)
    f = np.where(k <= length // 2, k, k - length) * FS / length
    w = response(curve, np.abs(f))
    w = np.where(f < 0, np.conj(w), w)
    w[length // 2] = w[length // 2].real
    return np.fft.ifft(spectrum * w).real[:n]


def metrics(y):
    a_w = math.sqrt(np.mean(y * y))
    vdv = (np.sum(y**4) / FS) ** 0.25
    window = int(round(FS))
    sq = np.convolve(y * y, np.ones(window), mode="valid") / window
    peak = float(np.max(np.abs(y)))
    return {
        "a_w": a_w,
        "vdv": vdv,
        "mtvv": math.sqrt(float(np.max(sq))),
        "peak": peak,
        "crest": peak / a_w,
    }


def main():
    rng = np.random.default_rng(2631)
    n = int(DURATION_S * FS)
    t = np.arange(n) / FS
    lp20 = signal.butter(2, 20.0, fs=FS)
    lp8 = signal.butter(2, 8.0, fs=FS)
    floor = 0.5 * np.sin(2 * math.pi * 1.5 * t) + signal.lfilter(*lp20, rng.standard_normal(n))
    # The seat: the floor through a 4 Hz, zeta 0.25 oscillator, a little independent noise and a
    # 40 ms half-sine shock of 6 m/s^2 at 6 s.
    w0, zeta = 2 * math.pi * 4.0, 0.25
    osc = signal.bilinear([w0 * w0], [1.0, 2 * zeta * w0, w0 * w0], fs=FS)
    seat = signal.lfilter(*osc, floor) + 0.05 * rng.standard_normal(n)
    k0, width = int(6.0 * FS), int(0.04 * FS)
    seat[k0 : k0 + width] += 6.0 * np.sin(math.pi * np.arange(width) / width)
    x = 0.3 * np.sin(2 * math.pi * 0.8 * t) + 0.4 * signal.lfilter(*lp8, rng.standard_normal(n))
    y = 0.2 * signal.lfilter(*lp8, rng.standard_normal(n))

    fmt = lambda v: "%.9g" % v
    # (channel, unit suffix, series in m/s^2); seat_z is written in g.
    columns = [("seat_x", "_m_s2", x), ("seat_y", "_m_s2", y), ("seat_z", "_g", seat),
               ("floor_z", "_m_s2", floor)]
    text = [[fmt(v / G if unit == "_g" else v) for v in series] for _, unit, series in columns]
    # The numbers as the reader sees them (g converted by one multiplication, as in ride).
    data = {}
    for (name, unit, _), cells in zip(columns, text):
        values = np.array([float(c) for c in cells])
        data[name] = values * G if unit == "_g" else values
    with open(os.path.join(HERE, "recording.csv"), "w") as f:
        f.write("# Made by make_reference.py (numpy PCG64 seed 2631): 10 s at 400 Hz.\n")
        f.write("time_s," + ",".join(name + unit for name, unit, _ in columns) + "\n")
        for k in range(n):
            f.write(repr(k / FS) + "," + ",".join(cells[k] for cells in text) + "\n")

    curve = {"seat_x": "wd", "seat_y": "wd", "seat_z": "wk", "floor_z": "wk"}
    rows = []
    for method, weigh in [("filter", weight_filter), ("fft", weight_fft)]:
        a_w = {}
        for name in ["seat_x", "seat_y", "seat_z", "floor_z"]:
            m = metrics(weigh(curve[name], data[name]))
            a_w[name] = m["a_w"]
            for q in ["a_w", "vdv", "mtvv", "peak", "crest"]:
                rows.append((method, name, q, m[q]))
        rows.append((method, "seat_z", "seat_percent", 100.0 * a_w["seat_z"] / a_w["floor_z"]))
    with open(os.path.join(HERE, "reference.csv"), "w") as f:
        f.write("method,channel,quantity,value\n")
        for method, name, q, v in rows:
            f.write(f"{method},{name},{q},{float(v)!r}\n")

    opts = dict(fs=FS, window="hann", nperseg=SEGMENT, noverlap=SEGMENT // 2, detrend="constant")
    freq, pxy = signal.csd(data["floor_z"], data["seat_z"], **opts)
    _, pxx = signal.welch(data["floor_z"], **opts)
    _, pyy = signal.welch(data["seat_z"], **opts)
    h1 = pxy / pxx
    coherence = np.abs(pxy) ** 2 / (pxx * pyy)
    with open(os.path.join(HERE, "transmissibility.csv"), "w") as f:
        f.write("frequency_hz,magnitude,phase_deg,coherence,gxx\n")
        for fk, h, g, p in zip(freq, h1, coherence, pxx):
            f.write(
                f"{float(fk)!r},{float(abs(h))!r},{math.degrees(np.angle(h))!r},{float(g)!r},"
                f"{float(p)!r}\n"
            )


if __name__ == "__main__":
    main()
