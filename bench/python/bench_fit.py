#!/usr/bin/env python3
"""scipy.optimize on an independent numpy model: the reference data of ride fit and ride optimise,
and their timings (issue 19).

Run from the repository root in a throwaway venv (NOT run by CI):

    python3 -m venv /tmp/fitvenv && /tmp/fitvenv/bin/pip install numpy scipy
    /tmp/fitvenv/bin/python bench/python/bench_fit.py

Writes (deterministic, seed 19):
    tests/data/fit/apparent_mass_noisy.csv  paper-8dof body apparent mass, 200 log-spaced
        frequencies 0.5-20 Hz, times exp(0.05 N(0,1))  (frequency_hz,magnitude)
    tests/data/fit/scipy_reference.json     least_squares optimum of k_tp,c_tp,m_ut,c_ut on it;
        SLSQP optimum of the quarter car (c_s, k_s) under a travel limit
and prints the timings that docs/PERFORMANCE.md records: the best of N runs (7 for the fit, 50 for
the optimisation), and for the optimisation also best-of-50 repeated three times in the same
process, so that a run's spread on a shared machine shows (`ride bench` reports the best of 50 of
its optimisation likewise).

Same problem as ride's bench (ride_analysis::bench::fit_and_optimise), checked below: the same
start (the preset's c_s = 2000 N·s/m, k_s = 20000 N/m, u = 0), the same box (a decade either side,
in u = ln(p/p0)), the same scaling (objective / its start, constraint 1 - travel/limit >= 0, ride's
travel/limit - 1 <= 0), the same limit; the tolerances differ in kind (SLSQP's ftol = 1e-14 on the
objective, ride's KKT residual 1e-8, which it overshoots to ~1e-12), so the script prints how far
SLSQP's optimum is from its own constraint and how close both optima are (ride's test
crates/ride-analysis/tests/scipy_reference.rs holds them to 1e-6 in the parameters, 1e-8 in the
objective).

Model (independent of ride's code): the body h, ut, lt, tp of the paper's chain driven by the seat
displacement x_st: Z(w) H = F with Z = K - w^2 M + j w C (dense numpy solve), F the seat couplings
k_tp + j w c_tp at tp; apparent mass M(f) = sum m_i H_i. Residuals ln|M| - ln|target|, in
u = ln(p/p0), least_squares(method='trf', jac='2-point' and also the analytic '3-point' default).
Quarter car: full-band variance for white road velocity by the Lyapunov equation
(scipy.linalg.solve_continuous_lyapunov), S0 = (2 pi)^2 Gd0 n0^2 v, class C (256e-6 m^3), 72 km/h.
"""
import json
import math
import os
import time

import numpy as np
from scipy.linalg import solve_continuous_lyapunov
from scipy.optimize import least_squares, minimize

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "data", "fit")

M = {"m_h": 5.31, "m_ut": 28.49, "m_lt": 8.62, "m_tp": 12.78}
K = {"k_h": 310000.0, "k_ut": 183000.0, "k_lt": 162800.0, "k_tp": 90000.0}
C = {"c_h": 400.0, "c_ut": 4750.0, "c_lt": 4585.0, "c_tp": 2064.0}


def apparent_mass(p, f):
    m = np.array([p["m_h"], p["m_ut"], p["m_lt"], p["m_tp"]])
    k = [p["k_h"], p["k_ut"], p["k_lt"], p["k_tp"]]
    c = [p["c_h"], p["c_ut"], p["c_lt"], p["c_tp"]]
    out = np.empty(len(f), dtype=complex)
    for i, fi in enumerate(f):
        w = 2 * math.pi * fi
        y = [k[j] + 1j * w * c[j] for j in range(4)]
        z = np.diag(-w * w * m).astype(complex)
        for j in range(3):  # links h-ut, ut-lt, lt-tp
            z[j, j] += y[j]
            z[j + 1, j + 1] += y[j]
            z[j, j + 1] -= y[j]
            z[j + 1, j] -= y[j]
        z[3, 3] += y[3]  # tp to the seat
        rhs = np.zeros(4, dtype=complex)
        rhs[3] = y[3]
        h = np.linalg.solve(z, rhs)
        out[i] = np.dot(m, h)
    return out


def best_of(fn, n=7):
    """Best wall time of n runs of fn, and its last result."""
    t = []
    for _ in range(n):
        s = time.perf_counter()
        r = fn()
        t.append(time.perf_counter() - s)
    return min(t), r


def main():
    rng = np.random.default_rng(19)
    f = 0.5 * 40.0 ** (np.arange(200) / 199.0)
    truth = {**M, **K, **C}
    target = np.abs(apparent_mass(truth, f)) * np.exp(0.05 * rng.standard_normal(200))
    with open(os.path.join(HERE, "apparent_mass_noisy.csv"), "w") as fh:
        fh.write("# bench/python/bench_fit.py: paper-8dof apparent mass x exp(0.05 N(0,1)), seed 19\n")
        fh.write("frequency_hz,magnitude\n")
        for fi, ti in zip(f, target):
            fh.write(f"{float(fi)!r},{float(ti)!r}\n")
    names = ["k_tp", "c_tp", "m_ut", "c_ut"]
    p0 = {n: truth[n] * s for n, s in zip(names, [1.3, 0.7, 0.8, 1.25])}

    def resid(u):
        p = dict(truth)
        for n, ui in zip(names, u):
            p[n] = p0[n] * math.exp(ui)
        return np.log(np.abs(apparent_mass(p, f))) - np.log(target)

    t_fit, ls = best_of(lambda: least_squares(resid, np.zeros(4), method="trf", xtol=1e-15, ftol=1e-15, gtol=1e-15))
    fitted = {n: p0[n] * math.exp(u) for n, u in zip(names, ls.x)}
    print(f"least_squares (trf, 2-point Jacobian), 4 params, 200 freqs: {t_fit*1e3:.2f} ms, nfev {ls.nfev}")

    # Quarter car.
    ms, mu, kt = 270.0, 27.0, 160000.0
    v = 72.0 / 3.6
    s0 = (2 * math.pi) ** 2 * 256e-6 * 0.1 ** 2 * v

    def variances(cs, ks):
        a = np.array([[0, 0, 1, -1], [0, 0, 0, 1], [-ks / ms, 0, -cs / ms, cs / ms], [ks / mu, -kt / mu, cs / mu, -cs / mu]])
        b = np.array([[0.0], [-1.0], [0.0], [0.0]])
        p = solve_continuous_lyapunov(a, -b @ b.T)
        cacc = np.array([-ks / ms, 0, -cs / ms, cs / ms])
        ctr = np.array([1.0, 0, 0, 0])
        return s0 / 2 * cacc @ p @ cacc, s0 / 2 * ctr @ p @ ctr

    cs_star = 20000.0 * math.sqrt((ms + mu) / kt)
    limit = math.sqrt(s0 * (ms + mu) / (4 * 1.5 * cs_star))
    q0 = np.array([2000.0, 20000.0])
    f0 = math.sqrt(variances(*q0)[0])

    def obj(u):
        return math.sqrt(variances(*(q0 * np.exp(u)))[0]) / f0

    def con(u):
        return 1.0 - math.sqrt(variances(*(q0 * np.exp(u)))[1]) / limit

    bounds = [(-math.log(10), math.log(10))] * 2
    def slsqp():
        return minimize(obj, np.zeros(2), method="SLSQP", bounds=bounds,
                        constraints=[{"type": "ineq", "fun": con}], options={"ftol": 1e-14, "maxiter": 500})

    rounds = [best_of(slsqp, n=50) for _ in range(3)]
    t_opt, sq = min(rounds, key=lambda r: r[0])
    opt = q0 * np.exp(sq.x)
    print(f"SLSQP, 2 params, 1 constraint, Lyapunov full band: {t_opt*1e3:.2f} ms best of 3 x 50 "
          f"(rounds {', '.join(f'{r[0]*1e3:.2f}' for r in rounds)} ms), nfev {sq.nfev}, nit {sq.nit}")
    print(f"  SLSQP optimum c_s = {float(opt[0])!r}, k_s = {float(opt[1])!r} (lower bound {float(q0[1]) / 10!r}), "
          f"constraint 1 - travel/limit = {con(sq.x):.3e}")
    ref = {
        "fit": {"names": names, "start": p0, "least_squares": fitted, "cost": float(0.5 * np.sum(ls.fun ** 2))},
        "optimise": {"travel_limit_m": limit, "c_s": float(opt[0]), "k_s": float(opt[1]),
                     "rms_s_m_s2": float(math.sqrt(variances(*opt)[0]))},
        "timings_ms": {"least_squares": t_fit * 1e3, "slsqp": t_opt * 1e3},
    }
    with open(os.path.join(HERE, "scipy_reference.json"), "w") as fh:
        json.dump(ref, fh, indent=2)
        fh.write("\n")
    print(json.dumps(ref, indent=2))


if __name__ == "__main__":
    main()
