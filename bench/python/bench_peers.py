#!/usr/bin/env python3
"""Timing benchmarks of peer Python tools for the 8-DOF ride-comfort model.

Not run by CI. Run from the repository root with a throwaway venv, e.g.

    python3 -m venv /tmp/refvenv && /tmp/refvenv/bin/pip install numpy scipy mpmath control
    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /tmp/refvenv/bin/python bench/python/bench_peers.py

Writes bench/python/results.txt (overwrites). Options:
    --sections a,b,...   run only these sections (default: all of a b c d e f)
    --append             append to results.txt instead of overwriting
    --tag TEXT           label added to the header (e.g. "with slycot")

Accuracy figures are measured against the mpmath reference CSVs in tests/data/
(produced by tests/data/make_reference.py).

Timing protocol: time.perf_counter; every measurement is repeated >= 5 times
(each repeat runs the workload `number` times, chosen so a repeat lasts >= ~0.2 s
where the budget allows); best and median of the repeats are reported per unit.
"""

import argparse
import math
import os
import platform
import statistics
import sys
import time
import warnings

import numpy as np
import scipy
import scipy.integrate
import scipy.linalg
import scipy.signal as signal

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "..", "tests", "data")

DOFS = ["h", "ut", "lt", "tp", "st", "cf", "s", "u"]
MASS = [5.31, 28.49, 8.62, 12.78, 1.0, 15.0, 270.0, 27.0]
K_LINK = [310000.0, 183000.0, 162800.0, 90000.0, 18000.0, 31000.0, 20000.0]
C_LINK = [400.0, 4750.0, 4585.0, 2064.0, 200.0, 830.0, 2000.0]
K_TIRE = 160000.0
N0 = 0.1
N = 8


# ----------------------------------------------------------------------------
# model
# ----------------------------------------------------------------------------
def assemble(mass=MASS, k=K_LINK, c=C_LINK, ku=K_TIRE):
    n = len(mass)
    M = np.diag(np.asarray(mass, float))
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for i in range(n - 1):
        for X, v in ((K, k[i]), (C, c[i])):
            X[i, i] += v
            X[i + 1, i + 1] += v
            X[i, i + 1] -= v
            X[i + 1, i] -= v
    K[n - 1, n - 1] += ku
    b = np.zeros(n)
    b[n - 1] = ku
    return M, K, C, b


def state_space(M, K, C, b):
    n = M.shape[0]
    Mi = np.diag(1.0 / np.diag(M))
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ C]])
    B = np.concatenate([np.zeros(n), Mi @ b])[:, None]
    Cd = np.hstack([np.eye(n), np.zeros((n, n))])
    Dd = np.zeros((n, 1))
    Ca = np.hstack([-Mi @ K, -Mi @ C])
    Da = (Mi @ b)[:, None]
    return A, B, Cd, Dd, Ca, Da


M, K, C, b = assemble()
A, B, Cd, Dd, Ca, Da = state_space(M, K, C, b)


def np_frf(f):
    """Batched numpy direct solve: H (nf, 8) for frequencies f (Hz)."""
    w = 2 * np.pi * np.asarray(f)
    Z = K[None] - (w * w)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None]
    return np.linalg.solve(Z, np.broadcast_to(b.astype(complex)[None, :, None], (len(w), N, 1)))[..., 0]


_m = np.array(MASS)
_k = np.array(K_LINK)
_c = np.array(C_LINK)


def np_frf_thomas(f):
    """Vectorised (over frequency) complex Thomas algorithm on the tridiagonal Z."""
    w = 2 * np.pi * np.asarray(f)
    kd = np.r_[0, _k] + np.r_[_k, K_TIRE]
    cd = np.r_[0, _c] + np.r_[_c, 0.0]
    diag = kd[None, :] - (w * w)[:, None] * _m[None, :] + 1j * w[:, None] * cd[None, :]
    off = -_k[None, :] - 1j * w[:, None] * _c[None, :]
    nf = len(w)
    cp = np.empty((nf, N - 1), complex)
    dp = np.empty((nf, N), complex)
    cp[:, 0] = off[:, 0] / diag[:, 0]
    dp[:, 0] = 0.0
    for i in range(1, N):
        den = diag[:, i] - off[:, i - 1] * cp[:, i - 1]
        if i < N - 1:
            cp[:, i] = off[:, i] / den
        rhs = K_TIRE if i == N - 1 else 0.0
        dp[:, i] = (rhs - off[:, i - 1] * dp[:, i - 1]) / den
    x = np.empty((nf, N), complex)
    x[:, N - 1] = dp[:, N - 1]
    for i in range(N - 2, -1, -1):
        x[:, i] = dp[:, i] - cp[:, i] * x[:, i + 1]
    return x


# ----------------------------------------------------------------------------
# reference data
# ----------------------------------------------------------------------------
def read_csv(name):
    lines = [l.strip() for l in open(os.path.join(DATA, name)) if l.strip() and not l.startswith("#")]
    cols = lines[0].split(",")
    rows = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    return cols, rows


_, _frf = read_csv("paper8_frf.csv")
REF_F = _frf[:, 0]
REF_H = _frf[:, 1::2] + 1j * _frf[:, 2::2]
_, _rms = read_csv("paper8_band_rms.csv")
REF_RMS0 = _rms[0, 5:]  # class E, w=2, 80 km/h, 0.5-80 Hz
RMS0_CASE = tuple(_rms[0, :5])
_, _modes = read_csv("paper8_modes.csv")
DAMPED_HZ = sorted(x / (2 * np.pi) for x in _modes[:, 1] if x > 0)
_, _fb = read_csv("paper8_fullband_rms.csv")
REF_FULL0 = _fb[0, 3:]


def relerr_frf(H):
    """worst over DOFs and the 81 reference frequencies of |H - H_ref|/|H_ref|."""
    return float(np.max(np.abs(H - REF_H) / np.abs(REF_H)))


# ----------------------------------------------------------------------------
# timing helpers
# ----------------------------------------------------------------------------
RESULTS = []


def measure(fn, repeat=5, min_repeat_time=0.2, budget=40.0):
    """Return (best, median) seconds per call of fn."""
    t0 = time.perf_counter()
    fn()
    t1 = time.perf_counter() - t0
    number = max(1, int(math.ceil(min_repeat_time / max(t1, 1e-9))))
    # keep total under budget
    while number > 1 and number * t1 * repeat > budget:
        number //= 2
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return min(times), statistics.median(times), number


def record(section, what, n_units, unit, fn, scale, accuracy="", repeat=5, budget=40.0):
    best, med, number = measure(fn, repeat=repeat, budget=budget)
    label = {1e6: "us", 1e9: "ns", 1e3: "ms"}[scale]
    row = (section, what, n_units, f"{label}/{unit}", best / n_units * scale, med / n_units * scale,
           accuracy, f"{repeat}x{number}")
    RESULTS.append(row)
    print(f"  {section:3s} {what:58s} n={n_units:<7g} best {row[4]:12.4g} med {row[5]:12.4g} {row[3]:14s} "
          f"{accuracy}", flush=True)
    return best, med


def logf(n):
    return np.logspace(-1, 2, int(n))


# ----------------------------------------------------------------------------
# a. scipy.signal.freqresp
# ----------------------------------------------------------------------------
def section_a():
    print("[a] scipy.signal.freqresp (8 SISO displacement outputs)")
    ss_list = [signal.StateSpace(A, B, Cd[i:i + 1], Dd[i:i + 1]) for i in range(N)]
    zpk_list = [signal.ZerosPolesGain(*signal.ss2zpk(A, B, Cd[i:i + 1], Dd[i:i + 1])) for i in range(N)]
    num, den = signal.ss2tf(A, B, Cd, Dd)
    tf_list = [signal.TransferFunction(num[i], den) for i in range(N)]

    def run(lst, w):
        return np.array([signal.freqresp(s, w)[1] for s in lst]).T

    wref = 2 * np.pi * REF_F
    acc_ss = relerr_frf(run(ss_list, wref))
    acc_zpk = relerr_frf(run(zpk_list, wref))
    acc_tf = relerr_frf(run(tf_list, wref))
    conv = lambda: [signal.ss2zpk(A, B, Cd[i:i + 1], Dd[i:i + 1]) for i in range(N)]
    record("a", "ss2zpk conversion of the 8 SISO outputs (one-off)", 1, "model", conv, 1e6)
    for n in (1e3, 1e4, 1e5):
        w = 2 * np.pi * logf(n)
        record("a", "freqresp, 8 SISO StateSpace (converts to ZPK each call)", n, "point",
               lambda: run(ss_list, w), 1e6, f"relerr {acc_ss:.2e}")
        record("a", "freqresp, 8 pre-converted ZerosPolesGain (ss2zpk)", n, "point",
               lambda: run(zpk_list, w), 1e6, f"relerr {acc_zpk:.2e}")
        record("a", "freqresp, 8 pre-converted TransferFunction (ss2tf)", n, "point",
               lambda: run(tf_list, w), 1e6, f"relerr {acc_tf:.2e}")


# ----------------------------------------------------------------------------
# b. python-control
# ----------------------------------------------------------------------------
def section_b():
    import control
    try:
        import slycot  # noqa: F401
        sly = f"slycot {slycot.__version__} tb05ad"
    except ImportError:
        sly = "no slycot: per-point solve"
    print(f"[b] python-control {control.__version__}, {sly}")
    sys_ = control.ss(A, B, Cd, Dd)
    wref = 2 * np.pi * REF_F
    Href = np.asarray(sys_(1j * wref))[:, 0, :].T
    acc_call = relerr_frf(Href)
    fr = sys_.frequency_response(wref)
    Hfr = np.asarray(fr.complex)
    Hfr = Hfr.reshape(N, -1).T
    acc_fr = relerr_frf(Hfr)
    w = 2 * np.pi * logf(1e3)
    record("b", f"control frequency_response ({sly})", 1e3, "point",
           lambda: sys_.frequency_response(w), 1e6, f"relerr {acc_fr:.2e}")
    record("b", f"control sys(1j*w) evaluation ({sly})", 1e3, "point",
           lambda: sys_(1j * w), 1e6, f"relerr {acc_call:.2e}")
    record("b", "control.ss(A,B,C,D) construction (one-off)", 1, "model",
           lambda: control.ss(A, B, Cd, Dd), 1e6)


# ----------------------------------------------------------------------------
# c. numpy direct solve
# ----------------------------------------------------------------------------
def section_c():
    print("[c] numpy batched direct solve of the 8x8 complex dynamic stiffness (incl. building Z)")
    acc = relerr_frf(np_frf(REF_F))
    acc_t = relerr_frf(np_frf_thomas(REF_F))
    for n in (1e3, 1e4, 1e5):
        f = logf(n)
        record("c", "numpy.linalg.solve, stacked (nf,8,8)", n, "point", lambda: np_frf(f), 1e9,
               f"relerr {acc:.2e}")
        record("c", "numpy vectorised Thomas (tridiagonal), extra", n, "point",
               lambda: np_frf_thomas(f), 1e9, f"relerr {acc_t:.2e}")


# ----------------------------------------------------------------------------
# d. one spectral evaluation
# ----------------------------------------------------------------------------
def gy(f, gd0, wav, v):
    return gd0 * (f / (v * N0)) ** (-wav) / v


def rms_grid(n, rule, frf=np_frf):
    gd0, wav, v, f1, f2 = RMS0_CASE
    t = np.linspace(math.log(f1), math.log(f2), n)
    f = np.exp(t)
    H = frf(f)
    g = ((2 * np.pi * f) ** 4 * gy(f, gd0, wav, v) * f)[:, None] * (H.real ** 2 + H.imag ** 2)
    h = t[1] - t[0]
    if rule == "trap":
        I = h * (g.sum(axis=0) - 0.5 * (g[0] + g[-1]))
    else:  # composite Simpson, n odd
        I = h / 3 * (g[0] + g[-1] + 4 * g[1:-1:2].sum(axis=0) + 2 * g[2:-1:2].sum(axis=0))
    return np.sqrt(I)


def smallest_n(rule, tol=1e-6, nmax=4001):
    """Smallest grid size n such that every n' >= n (same parity rule) up to nmax meets tol."""
    ns = list(range(3, nmax + 1, 2)) if rule == "simpson" else list(range(2, nmax + 1))
    ok = [float(np.max(np.abs(rms_grid(n, rule) / REF_RMS0 - 1))) < tol for n in ns]
    if not ok[-1]:
        return None, None
    i = len(ns) - 1
    while i > 0 and ok[i - 1]:
        i -= 1
    first_ok = ns[ok.index(True)]
    return ns[i], first_ok


def section_d():
    gd0, wav, v, f1, f2 = RMS0_CASE
    print(f"[d] band RMS of all 8 DOFs, Gd0={gd0:g} w={wav:g} v={v:.4g} m/s, {f1:g}-{f2:g} Hz")
    for rule in ("trap", "simpson"):
        n, first = smallest_n(rule)
        err = float(np.max(np.abs(rms_grid(n, rule) / REF_RMS0 - 1)))
        name = "trapezoid" if rule == "trap" else "Simpson"
        note = f"n={n} (first pass n={first}); relerr {err:.2e}"
        record("d", f"log-grid {name}, numpy.linalg.solve H, n={n}", 1, "eval",
               lambda: rms_grid(n, rule), 1e6, note)
        record("d", f"log-grid {name}, numpy Thomas H, n={n} (extra)", 1, "eval",
               lambda: rms_grid(n, rule, np_frf_thomas), 1e6, note)

    bc = b.astype(complex)
    pts = [x for x in DAMPED_HZ if f1 < x < f2]

    def quad_all():
        out = []
        for d in range(N):
            def g(f):
                w = 2 * math.pi * f
                H = np.linalg.solve(K - w * w * M + 1j * w * C, bc)[d]
                return w ** 4 * (H.real ** 2 + H.imag ** 2) * gy(f, gd0, wav, v)
            val, _ = scipy.integrate.quad(g, f1, f2, points=pts, epsrel=1e-6, epsabs=0, limit=200)
            out.append(math.sqrt(val))
        return np.array(out)

    err = float(np.max(np.abs(quad_all() / REF_RMS0 - 1)))
    record("d", "scipy.integrate.quad per DOF, epsrel 1e-6, points=resonances", 1, "eval",
           quad_all, 1e6, f"relerr {err:.2e}")

    def quadvec_all():
        def g(f):
            w = 2 * math.pi * f
            H = np.linalg.solve(K - w * w * M + 1j * w * C, bc)
            return w ** 4 * (H.real ** 2 + H.imag ** 2) * gy(f, gd0, wav, v)
        val, _ = scipy.integrate.quad_vec(g, f1, f2, points=pts, epsrel=1e-6, epsabs=0, norm="max")
        return np.sqrt(val)

    err = float(np.max(np.abs(quadvec_all() / REF_RMS0 - 1)))
    record("d", "scipy.integrate.quad_vec all 8 DOFs, epsrel 1e-6 (extra)", 1, "eval",
           quadvec_all, 1e6, f"relerr {err:.2e}")


# ----------------------------------------------------------------------------
# e. time domain
# ----------------------------------------------------------------------------
def section_e():
    print("[e] time domain, 16 states, 8 acceleration outputs")
    fs = 200.0
    dt = 1 / fs
    T = np.arange(int(60 * fs) + 1) * dt
    rng = np.random.default_rng(12345)
    U = 0.005 * rng.standard_normal(len(T))
    steps = len(T) - 1
    sysc = signal.StateSpace(A, B, Ca, Da)
    record("e", "scipy.signal.lsim (FOH default), 60 s @ 200 Hz", steps, "step",
           lambda: signal.lsim(sysc, U, T), 1e6)
    record("e", "scipy.signal.cont2discrete ZOH (one-off)", 1, "model",
           lambda: signal.cont2discrete((A, B, Ca, Da), dt, method="zoh"), 1e6)
    Ad, Bd, Cdd, Ddd, _ = signal.cont2discrete((A, B, Ca, Da), dt, method="zoh")
    record("e", "scipy.signal.dlsim of ZOH system, 60 s @ 200 Hz", steps, "step",
           lambda: signal.dlsim((Ad, Bd, Cdd, Ddd, dt), U), 1e6)

    y0, f0 = 0.005, 2.0
    Bv = B[:, 0]
    teval = np.arange(int(5 * fs) + 1) * dt
    info = {}

    def ivp():
        fun = lambda t, x: A @ x + Bv * (y0 * math.sin(2 * math.pi * f0 * t))
        sol = solve = scipy.integrate.solve_ivp(fun, (0, 5), np.zeros(2 * N), method="RK45",
                                               t_eval=teval, rtol=1e-6, atol=1e-9)
        acc = Ca @ sol.y + Da * (y0 * np.sin(2 * np.pi * f0 * sol.t))[None, :]
        info["nfev"] = sol.nfev
        return acc

    ivp()
    record("e", "scipy.integrate.solve_ivp RK45 rtol1e-6 atol1e-9, 5 s sine", len(teval), "sample",
           ivp, 1e6, f"nfev={info['nfev']}")


# ----------------------------------------------------------------------------
# f. Lyapunov route
# ----------------------------------------------------------------------------
def lyap_rms(mass, k, c, ku, gd0, v, balance=False):
    Mx, Kx, Cx, bx = assemble(mass, k, c, ku)
    n = len(mass)
    Mi = 1.0 / np.diag(Mx)
    T = np.eye(n) - np.eye(n, k=1)
    # K T^-1 without forming T^-1 explicitly: T^-1 is upper-triangular ones
    Ti = np.triu(np.ones((n, n)))
    MKT = Mi[:, None] * (Kx @ Ti)
    MC = Mi[:, None] * Cx
    Az = np.block([[np.zeros((n, n)), T], [-MKT, -MC]])
    Bz = np.zeros((2 * n, 1))
    Bz[n - 1, 0] = -1.0
    Cz = np.hstack([-MKT, -MC])
    if balance:
        Az, (sc, _) = scipy.linalg.matrix_balance(Az, permute=False, separate=True)
        Bz = Bz / sc[:, None]
        Cz = Cz * sc[None, :]
    g0 = 4 * math.pi ** 2 * gd0 * N0 ** 2 * v
    P = scipy.linalg.solve_continuous_lyapunov(Az, -(g0 / 2) * (Bz @ Bz.T))
    return np.sqrt(np.einsum("ij,jk,ik->i", Cz, P, Cz))


def section_f():
    print("[f] Lyapunov full-band RMS, waviness 2 (white road velocity), incl. model assembly")
    gd0, v = 4096e-6, 80 / 3.6
    err = float(np.max(np.abs(lyap_rms(MASS, K_LINK, C_LINK, K_TIRE, gd0, v) / REF_FULL0 - 1)))
    errb = float(np.max(np.abs(lyap_rms(MASS, K_LINK, C_LINK, K_TIRE, gd0, v, True) / REF_FULL0 - 1)))
    rng = np.random.default_rng(7)
    nsets = 1000
    sets = [(np.array(MASS) * rng.uniform(0.8, 1.2, 8), np.array(K_LINK) * rng.uniform(0.8, 1.2, 7),
             np.array(C_LINK) * rng.uniform(0.8, 1.2, 7), K_TIRE * rng.uniform(0.8, 1.2))
            for _ in range(nsets)]

    def run(balance):
        for s in sets:
            lyap_rms(*s, gd0, v, balance)

    record("f", "solve_continuous_lyapunov, 1000 random parameter sets", nsets, "set",
           lambda: run(False), 1e6, f"relerr {err:.2e} (nominal vs mpmath)", budget=55.0)
    record("f", "same with scipy.linalg.matrix_balance first (extra)", nsets, "set",
           lambda: run(True), 1e6, f"relerr {errb:.2e} (nominal vs mpmath)", budget=55.0)


# ----------------------------------------------------------------------------
def cpu_model():
    info = {}
    try:
        for line in open("/proc/cpuinfo"):
            if ":" in line:
                key, val = (x.strip() for x in line.split(":", 1))
                info.setdefault(key, val)
    except OSError:
        return platform.processor() or "unknown"
    flags = set(info.get("flags", "").split())
    simd = [x for x in ("avx2", "fma", "avx512f", "amx_tile") if x in flags]
    return (f"{info.get('model name', 'unknown')} (family {info.get('cpu family', '?')} model "
            f"{info.get('model', '?')} stepping {info.get('stepping', '?')}, {' '.join(simd)}"
            f"{', hypervisor' if 'hypervisor' in flags else ''})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sections", default="a,b,c,d,e,f")
    ap.add_argument("--append", action="store_true")
    ap.add_argument("--tag", default="")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    try:
        import control
        cver = control.__version__
    except ImportError:
        cver = "not installed"
    try:
        import slycot
        sver = slycot.__version__
    except ImportError:
        sver = "not installed"
    hdr = [
        "# Peer-tool timings for the 8-DOF ride model (bench/python/bench_peers.py)"
        + (f" [{args.tag}]" if args.tag else ""),
        f"# CPU: {cpu_model()} ({os.cpu_count()} logical CPUs), {platform.machine()}, "
        f"{platform.system()} {platform.release()}",
        f"# python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"control {cver}, slycot {sver}",
        f"# OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '<unset>')} "
        f"OPENBLAS_L2_SIZE={os.environ.get('OPENBLAS_L2_SIZE', '<unset>')} "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', '<unset>')}",
        "# best/median over >=5 repeats (time.perf_counter); 'reps' = repeats x calls per repeat;",
        "# relerr = worst relative error vs the mpmath reference in tests/data (FRF: 81-point grid, all DOFs)",
    ]
    print("\n".join(hdr))
    for s in args.sections.split(","):
        globals()["section_" + s.strip()]()
    lines = hdr + [""] + [
        f"{'sec':3s} | {'benchmark':62s} | {'n':>7s} | {'unit':10s} | {'best':>11s} | {'median':>11s} | "
        f"{'reps':>7s} | accuracy / notes",
        "-" * 150,
    ]
    for sec, what, n, unit, best, med, acc, reps in RESULTS:
        lines.append(f"{sec:3s} | {what:62s} | {n:7g} | {unit:10s} | {best:11.4g} | {med:11.4g} | "
                     f"{reps:>7s} | {acc}")
    out = os.path.join(HERE, "results.txt")
    with open(out, "a" if args.append else "w") as fh:
        if args.append:
            fh.write("\n")
        fh.write("\n".join(lines) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
