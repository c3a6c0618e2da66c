#!/usr/bin/env python3
"""SALib peer timing for `ride sobol`: 12-parameter Sobol study of the 8-DOF ride model.

Not run by CI. Run from the repository root with the throwaway venv of bench_peers.py
plus SALib:

    /tmp/refvenv/bin/pip install SALib
    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /tmp/refvenv/bin/python bench/python/bench_salib.py

Writes bench/python/results_salib.txt (overwrites). Options:
    --n N          Saltelli base samples (default 4096 -> N (k+2) = 57344 evaluations)
    --runs R       timed runs per variant (default 3; best is reported)
    --kron-runs R  timed runs of the (slow) batched Kronecker variant (default 2; 0 skips it)

Study: 12 body parameters (m_h m_ut m_lt m_tp k_h k_ut k_lt k_tp c_h c_ut c_lt c_tp), each
uniform on [0.8 p, 1.2 p]; SALib.sample.sobol.sample(calc_second_order=False, scramble=True,
seed=SEED); SALib.analyze.sobol.analyze(calc_second_order=False, num_resamples=100 (SALib
default), conf_level=0.95, seed=SEED) for each of the 10 outputs
(rms_h .. rms_u, seat = rms_st/rms_cf, stht = rms_h/rms_st).

Model evaluation: full-band RMS accelerations from the Lyapunov equation
    A P + P A^T + (L/2) B B^T = 0,  E[a_d^2] = P[8+d, 8+d],
L = (2 pi)^2 Gd(n0) n0^2 v (ISO 8608 class E, waviness 2, 80 km/h: white road velocity).

Evaluation variants (each timed separately, end to end with sampling and analysis):
  loop  : plain Python loop, per set build M, K, C, A, B and call
          scipy.linalg.solve_continuous_lyapunov (no balancing; that is what a user does --
          matrix_balance first improves accuracy, see bench_peers.py section f).
  eig   : vectorised numpy: batched np.linalg.eig of all A (chunks), P = V X V^H with
          X_ij = -(L/2) g_i conj(g_j) / (lam_i + conj(lam_j)), g = V^-1 B (diagonalisation
          Lyapunov solve; only the 8 needed diagonal entries are formed).
  kron  : vectorised numpy: batched Kronecker (A (x) I + I (x) A) restricted to the 136
          unknowns of symmetric P (vech), solved with stacked np.linalg.solve (chunks).
"""

import argparse
import math
import os
import platform
import sys
import time
import warnings

import numpy as np
import scipy
import scipy.linalg

from importlib.metadata import version as pkg_version
from SALib.analyze import sobol as sobol_analyze
from SALib.sample import sobol as sobol_sample

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "results_salib.txt")

DOFS = ["h", "ut", "lt", "tp", "st", "cf", "s", "u"]
MASS = np.array([5.31, 28.49, 8.62, 12.78, 1.0, 15.0, 270.0, 27.0])
K_LINK = np.array([310000.0, 183000.0, 162800.0, 90000.0, 18000.0, 31000.0, 20000.0])
C_LINK = np.array([400.0, 4750.0, 4585.0, 2064.0, 200.0, 830.0, 2000.0])
K_TIRE = 160000.0
GD0, N0, V = 4096e-6, 0.1, 80.0 / 3.6
L_ROAD = (2 * math.pi) ** 2 * GD0 * N0 ** 2 * V  # one-sided PSD of road velocity
REF_RMS_H = 5.9616635346878
SEED = 20240607
n = 8

NAMES = ["m_h", "m_ut", "m_lt", "m_tp", "k_h", "k_ut", "k_lt", "k_tp", "c_h", "c_ut", "c_lt", "c_tp"]
NOMINAL = np.concatenate([MASS[:4], K_LINK[:4], C_LINK[:4]])
PROBLEM = {
    "num_vars": 12,
    "names": NAMES,
    "bounds": [[0.8 * p, 1.2 * p] for p in NOMINAL],
}
OUTPUTS = [f"rms_{d}" for d in DOFS] + ["seat", "stht"]


# ----------------------------------------------------------------------------
# plain per-set evaluation (what a user writes)
# ----------------------------------------------------------------------------
def assemble(mass, k, c, ku=K_TIRE):
    M = np.diag(mass)
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for i in range(n - 1):
        for X, val in ((K, k[i]), (C, c[i])):
            X[i, i] += val
            X[i + 1, i + 1] += val
            X[i, i + 1] -= val
            X[i + 1, i] -= val
    K[n - 1, n - 1] += ku
    b = np.zeros(n)
    b[n - 1] = ku
    return M, K, C, b


def rms_one(x, balance=False):
    mass = MASS.copy()
    k = K_LINK.copy()
    c = C_LINK.copy()
    mass[:4], k[:4], c[:4] = x[0:4], x[4:8], x[8:12]
    M, K, C, b = assemble(mass, k, c)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.concatenate([np.zeros(n), Minv @ b])
    Q = (L_ROAD / 2) * np.outer(B, B)
    if balance:
        Ab, T = scipy.linalg.matrix_balance(A, permute=False, separate=True)
        s = T[0]
        Pb = scipy.linalg.solve_continuous_lyapunov(Ab, -(Q / s[:, None]) / s[None, :])
        P = Pb * s[:, None] * s[None, :]
    else:
        P = scipy.linalg.solve_continuous_lyapunov(A, -Q)
    return np.sqrt(np.diag(P)[n:])


def metrics_from_rms(r):
    """r: (..., 8) RMS accelerations -> (..., 10) outputs."""
    seat = r[..., 4] / r[..., 5]
    stht = r[..., 0] / r[..., 4]
    return np.concatenate([r, seat[..., None], stht[..., None]], axis=-1)


def eval_loop(X):
    Y = np.empty((X.shape[0], 10))
    for i, x in enumerate(X):
        r = rms_one(x)
        Y[i, :8] = r
        Y[i, 8] = r[4] / r[5]
        Y[i, 9] = r[0] / r[4]
    return Y


# ----------------------------------------------------------------------------
# vectorised variants
# ----------------------------------------------------------------------------
def batched_AB(X):
    """X: (m, 12) parameter sets -> A (m,16,16), B (m,16)."""
    m = X.shape[0]
    mass = np.broadcast_to(MASS, (m, n)).copy()
    k = np.broadcast_to(K_LINK, (m, n - 1)).copy()
    c = np.broadcast_to(C_LINK, (m, n - 1)).copy()
    mass[:, :4], k[:, :4], c[:, :4] = X[:, 0:4], X[:, 4:8], X[:, 8:12]

    def tridiag(links, ku):
        T = np.zeros((m, n, n))
        d = np.zeros((m, n))
        d[:, :-1] += links
        d[:, 1:] += links
        d[:, -1] += ku
        idx = np.arange(n)
        T[:, idx, idx] = d
        T[:, idx[:-1], idx[1:]] = -links
        T[:, idx[1:], idx[:-1]] = -links
        return T

    K = tridiag(k, K_TIRE)
    C = tridiag(c, 0.0)
    A = np.zeros((m, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :n] = -K / mass[:, :, None]
    A[:, n:, n:] = -C / mass[:, :, None]
    B = np.zeros((m, 2 * n))
    B[:, 2 * n - 1] = K_TIRE / mass[:, n - 1]
    return A, B


def eval_eig(X, chunk=4096):
    Y = np.empty((X.shape[0], 10))
    for s in range(0, X.shape[0], chunk):
        A, B = batched_AB(X[s:s + chunk])
        lam, Vm = np.linalg.eig(A)
        g = np.linalg.solve(Vm, B[:, :, None].astype(complex))[:, :, 0]
        Xm = (-(L_ROAD / 2)) * g[:, :, None] * g.conj()[:, None, :] / (lam[:, :, None] + lam.conj()[:, None, :])
        Vv = Vm[:, n:, :]
        p = np.einsum("mdi,mij,mdj->md", Vv, Xm, Vv.conj()).real
        Y[s:s + chunk] = metrics_from_rms(np.sqrt(p))
    return Y


# vech maps for the 16x16 symmetric Lyapunov unknown: unknown u <-> P[i,j] = P[j,i], i <= j (136)
_N2 = 2 * n
_IU, _JU = np.triu_indices(_N2)
_U = np.zeros((_N2, _N2), dtype=np.intp)
_U[_IU, _JU] = np.arange(_IU.size)
_U[_JU, _IU] = np.arange(_IU.size)
# equation r = (i,j), i <= j, of A P + P A^T:  sum_k A[i,k] P[k,j] + sum_k A[j,k] P[i,k]
_RR = np.repeat(np.arange(_IU.size), _N2)
_KK = np.tile(np.arange(_N2), _IU.size)
_IR, _JR = _IU[_RR], _JU[_RR]
_COL1 = _U[_KK, _JR]   # unknown holding P[k,j]  (distinct over k for fixed r)
_COL2 = _U[_IR, _KK]   # unknown holding P[i,k]
_DIAG_VEL = _U[np.arange(n, _N2), np.arange(n, _N2)]


def eval_kron(X, chunk=512):
    """Batched Kronecker solve: (A (x) I + I (x) A) vec P = -vec Q restricted to vech P
    (136 unknowns; the 136x136 coefficient matrices are scattered directly from A)."""
    Y = np.empty((X.shape[0], 10))
    for s in range(0, X.shape[0], chunk):
        A, B = batched_AB(X[s:s + chunk])
        m = A.shape[0]
        R = np.zeros((m, _IU.size, _IU.size))
        R[:, _RR, _COL1] = A[:, _IR, _KK]
        R[:, _RR, _COL2] += A[:, _JR, _KK]
        rhs = (-(L_ROAD / 2)) * (B[:, _IU] * B[:, _JU])
        p = np.linalg.solve(R, rhs[:, :, None])[:, :, 0]
        Y[s:s + chunk] = metrics_from_rms(np.sqrt(p[:, _DIAG_VEL]))
    return Y


# ----------------------------------------------------------------------------
def sample(N):
    return sobol_sample.sample(PROBLEM, N, calc_second_order=False, seed=SEED)


def analyze(Y):
    res = []
    for j in range(Y.shape[1]):
        res.append(sobol_analyze.analyze(PROBLEM, Y[:, j], calc_second_order=False, seed=SEED))
    return res


def timed_study(N, evaluator):
    t0 = time.perf_counter()
    X = sample(N)
    t1 = time.perf_counter()
    Y = evaluator(X)
    t2 = time.perf_counter()
    S = analyze(Y)
    t3 = time.perf_counter()
    return (t1 - t0, t2 - t1, t3 - t2, t3 - t0), X, Y, S


class blas_threads:
    """threadpoolctl limit on the BLAS/LAPACK pools (no-op for None or without threadpoolctl)."""

    def __init__(self, n_threads):
        self.n, self.ctx = n_threads, None

    def __enter__(self):
        if self.n is not None:
            from threadpoolctl import threadpool_limits
            self.ctx = threadpool_limits(limits=self.n, user_api="blas")
        return self

    def __exit__(self, *exc):
        if self.ctx is not None:
            self.ctx.unregister()
        return False


def cpu_model():
    info = {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if ":" in line:
                    key, val = (x.strip() for x in line.split(":", 1))
                    info.setdefault(key, val)
    except OSError:
        return platform.processor() or "unknown"
    flags = set(info.get("flags", "").split())
    simd = [x for x in ("avx2", "fma", "avx512f", "amx_tile") if x in flags]
    return (f"{info.get('model name', 'unknown')} (family {info.get('cpu family', '?')} model "
            f"{info.get('model', '?')} stepping {info.get('stepping', '?')}, {info.get('cpu MHz', '?')} MHz, "
            f"{' '.join(simd)}{', hypervisor' if 'hypervisor' in flags else ''}) ({os.cpu_count()} logical CPUs)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=4096)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--kron-runs", type=int, default=2)
    args = ap.parse_args()
    N = args.n
    k = PROBLEM["num_vars"]
    nev = N * (k + 2)

    lines = []

    def out(s=""):
        print(s, flush=True)
        lines.append(s)

    try:
        import pandas
        pdv = pandas.__version__
    except Exception:
        pdv = "n/a"
    try:
        import threadpoolctl
        tpv = threadpoolctl.__version__
    except Exception:
        tpv = "not installed"
    blas = "?"
    try:
        cfg = np.show_config(mode="dicts")
        blas = f"{cfg['Build Dependencies']['blas']['name']} {cfg['Build Dependencies']['blas']['version']}"
    except Exception:
        pass
    out("# SALib peer timing for `ride sobol` (bench/python/bench_salib.py)")
    out(f"# CPU: {cpu_model()}, {platform.machine()}, Linux {platform.release()}")
    out(f"# python {platform.python_version()}, numpy {np.__version__} ({blas}), scipy {scipy.__version__}, "
        f"SALib {pkg_version('SALib')}, pandas {pdv}, threadpoolctl {tpv}")
    out("# " + " ".join(f"{v}={os.environ.get(v, '<unset>')}" for v in
                        ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")))
    out(f"# study: k = {k} parameters, uniform [0.8 p, 1.2 p]; N = {N} base samples -> N (k+2) = {nev} evaluations;")
    out("#   SALib.sample.sobol.sample(calc_second_order=False, scramble=True, seed); "
        "SALib.analyze.sobol.analyze(calc_second_order=False, num_resamples=100 [SALib default], "
        "conf_level=0.95, parallel=False) x 10 outputs")
    out(f"# road: ISO 8608 class E Gd0 = {GD0:g} m^3, n0 = {N0}, w = 2, v = {V:.6f} m/s -> L = {L_ROAD:.10g} m^2/s")
    out("# single process, time.perf_counter, best of the runs per phase and for the total (total = best single run)")
    out()

    # --- nominal check -------------------------------------------------------
    r_plain = rms_one(NOMINAL)
    r_bal = rms_one(NOMINAL, balance=True)
    r_eig = eval_eig(NOMINAL[None, :])[0, :8]
    r_kron = eval_kron(NOMINAL[None, :])[0, :8]
    out("nominal check rms_h (reference 5.9616635346878 m/s^2):")
    for lab, r in (("loop (plain solve_continuous_lyapunov)", r_plain), ("loop + matrix_balance", r_bal),
                   ("eig (vectorised)", r_eig), ("kron (vectorised)", r_kron)):
        out(f"  {lab:42s} {r[0]:.13f}  relerr {abs(r[0] / REF_RMS_H - 1):.2e}")
    out("  nominal RMS (plain): " + ", ".join(f"{d} {v:.10g}" for d, v in zip(DOFS, r_plain)))
    out()

    # --- timed studies -------------------------------------------------------
    variants = [("loop", "plain Python loop + solve_continuous_lyapunov", eval_loop, args.runs, None),
                ("eig", "vectorised numpy batched eig (diagonalisation)", eval_eig, args.runs, None),
                ("kron", "vectorised numpy batched Kronecker vech solve [1]", eval_kron, args.kron_runs, 1)]
    results = {}
    loads = []
    for key, label, fn, runs, threads in variants:
        if runs <= 0:
            continue
        times = []
        for r in range(runs):
            with blas_threads(threads):
                t, X, Y, S = timed_study(N, fn)
            times.append(t)
            loads.append(os.getloadavg()[0])
            print(f"  [{key} run {r + 1}] sampling {t[0]:.3f} s, evaluation {t[1]:.3f} s, "
                  f"analysis {t[2]:.3f} s, total {t[3]:.3f} s, loadavg1 {loads[-1]:.2f}", flush=True)
        results[key] = (label, times, X, Y, S)

    Yref = results["loop"][3]
    out("timing (seconds; best of runs; us/eval = evaluation phase / N(k+2)):")
    out(f"{'variant':6s} | {'evaluation method':48s} | runs | {'sampling':>8s} | {'evaluation':>10s} | "
        f"{'analysis[2]':>11s} | {'total':>7s} | {'us/eval':>8s} | max relerr of Y vs loop")
    out("-" * 132)
    for key, (label, times, X, Y, S) in results.items():
        best = [min(t[i] for t in times) for i in range(3)]
        tot = min(t[3] for t in times)
        err = float(np.max(np.abs(Y / Yref - 1)))
        out(f"{key:6s} | {label:48s} | {len(times):4d} | {best[0]:8.3f} | {best[1]:10.3f} | {best[2]:11.3f} | "
            f"{tot:7.3f} | {best[1] / nev * 1e6:8.2f} | {err:.2e}")
    out()
    if "kron" in results:
        Xs = results["loop"][2][:512]
        t0 = time.perf_counter()
        eval_kron(Xs)
        t1 = time.perf_counter()
        with blas_threads(1):
            eval_kron(Xs)
        t2 = time.perf_counter()
        out("[1] kron runs with OpenBLAS limited to 1 thread (threadpoolctl): with the default 2-thread pool the "
            "stacked 136x136")
        out("    solves can slow down badly when the 2 CPUs are shared (seen up to ~40 ms/eval during other builds); "
            f"probe on 512 sets now:")
        out(f"    default threads {(t1 - t0) / 512 * 1e6:.0f} us/eval, 1 thread {(t2 - t1) / 512 * 1e6:.0f} us/eval.")
        out("    loop and eig use the default pool (16x16 LAPACK calls; a separate check with 1 thread showed no "
            "systematic difference).")
    out("[2] the analysis phase is the same computation in every variant. The loop runs come first in the process and")
    out("    see glibc's initial mmap threshold (SALib's bootstrap temporaries are fresh mmaps -> page faults); once the")
    out("    eig variant has freed its large chunk arrays glibc raises the threshold and the same analysis is ~2x faster.")
    out("    (Checked separately: MALLOC_MMAP_THRESHOLD_=268435456 gives the fast analysis from the start.)")
    out(f"1-min load average after each run: {', '.join(f'{x:.2f}' for x in loads)} "
        "(other engineers' builds share the 2 CPUs)")
    out()
    out("all runs (sampling, evaluation, analysis, total s):")
    for key, (label, times, X, Y, S) in results.items():
        for i, t in enumerate(times):
            out(f"  {key:5s} run {i + 1}: " + ", ".join(f"{x:.3f}" for x in t))
    out()

    # --- indices ---------------------------------------------------------------
    S = results["loop"][4]
    out(f"Sobol indices from the loop variant (N = {N}, 95% bootstrap CI half-widths, 100 resamples):")
    for j, name in enumerate(OUTPUTS):
        if name not in ("rms_h",):
            continue
        out(f"{name}: mean {np.mean(Yref[:, j]):.6g}, var {np.var(Yref[:, j]):.6g}")
        out(f"  {'param':6s} | {'S1':>9s} | {'S1_conf':>8s} | {'ST':>9s} | {'ST_conf':>8s}")
        for p, pn in enumerate(NAMES):
            out(f"  {pn:6s} | {S[j]['S1'][p]:9.5f} | {S[j]['S1_conf'][p]:8.5f} | {S[j]['ST'][p]:9.5f} | "
                f"{S[j]['ST_conf'][p]:8.5f}")
        out(f"  sum S1 = {np.sum(S[j]['S1']):.5f}, sum ST = {np.sum(S[j]['ST']):.5f}")
    out()
    out("largest first-order / total index per output (loop variant):")
    for j, name in enumerate(OUTPUTS):
        s1, st = S[j]["S1"], S[j]["ST"]
        o = np.argsort(-st)[:3]
        out(f"  {name:7s}: top ST " + ", ".join(f"{NAMES[p]} {st[p]:.4f} (S1 {s1[p]:.4f})" for p in o))

    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    warnings.simplefilter("default")
    sys.exit(main())
