#!/usr/bin/env python3
"""SALib's bootstrap interval widths on Ishigami and Sobol G, the reference of tests/coverage.rs.

Not run by the tests (they read the JSON this writes). Run with a throwaway venv:

    python3 -m venv /tmp/venv-salib && /tmp/venv-salib/bin/pip install SALib numpy
    /tmp/venv-salib/bin/python crates/ride-study/tests/data/make_salib_reference.py

Writes salib_reference.json beside this script (overwrites). For each function and each seed in
SEEDS: SALib.sample.sobol.sample(calc_second_order=False, scramble=True, seed) at N = 1024, then
SALib.analyze.sobol.analyze(calc_second_order=False, num_resamples=100, conf_level=0.95, seed).
SALib's `S1_conf`/`ST_conf` are half-widths (Z times the bootstrap standard deviation); the file
records their mean over the seeds per index, and, for information, the mean point estimates and
how often `S ± conf` covered the analytic index.

Functions (the same as the Rust tests):
  ishigami: sin x1 + a sin^2 x2 + b x3^4 sin x1, a = 7, b = 0.1, x uniform on [-pi, pi]^3;
  sobol_g6, sobol_g8: prod (|4 x_i - 2| + a_i)/(1 + a_i), x uniform on [0, 1]^k,
            a = A_G6 (k = 6) and A_G8 (k = 8) below.
"""

import json
import math
import os
import warnings
from importlib.metadata import version

import numpy as np
from SALib.analyze import sobol as sobol_analyze
from SALib.sample import sobol as sobol_sample

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "salib_reference.json")

N = 1024
NUM_RESAMPLES = 100
CONF_LEVEL = 0.95
SEEDS = list(range(1, 51))
A_G6 = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0]
A_G8 = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0]


def ishigami(x, a=7.0, b=0.1):
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def ishigami_analytic(a=7.0, b=0.1):
    v1 = 0.5 * (1 + b * math.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * math.pi**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return [v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v]


def sobol_g(x, a):
    a = np.asarray(a)
    return np.prod((np.abs(4 * x - 2) + a) / (1 + a), axis=1)


def sobol_g_analytic(a):
    vi = [1 / (3 * (1 + ai) ** 2) for ai in a]
    v = math.prod(1 + x for x in vi) - 1
    s1 = [x / v for x in vi]
    st = [vi[i] * math.prod(1 + vi[j] for j in range(len(a)) if j != i) / v for i in range(len(a))]
    return s1, st


def study(name, problem, f, analytic):
    s1_true, st_true = analytic
    k = problem["num_vars"]
    conf1, conft, est1, estt, cov1, covt = (np.zeros(k) for _ in range(6))
    for seed in SEEDS:
        x = sobol_sample.sample(problem, N, calc_second_order=False, scramble=True, seed=seed)
        y = f(x)
        s = sobol_analyze.analyze(problem, y, calc_second_order=False, num_resamples=NUM_RESAMPLES,
                                  conf_level=CONF_LEVEL, seed=seed)
        conf1 += s["S1_conf"]
        conft += s["ST_conf"]
        est1 += s["S1"]
        estt += s["ST"]
        cov1 += np.abs(s["S1"] - s1_true) <= s["S1_conf"]
        covt += np.abs(s["ST"] - st_true) <= s["ST_conf"]
    m = len(SEEDS)
    return {
        "parameters": problem["names"],
        "bounds": problem["bounds"],
        "first_order": s1_true,
        "total": st_true,
        "first_order_conf_mean": list(conf1 / m),
        "total_conf_mean": list(conft / m),
        "first_order_estimate_mean": list(est1 / m),
        "total_estimate_mean": list(estt / m),
        "first_order_coverage": list(cov1 / m),
        "total_coverage": list(covt / m),
    }


def main():
    ish = {"num_vars": 3, "names": ["x1", "x2", "x3"], "bounds": [[-math.pi, math.pi]] * 3}
    def g(a):
        return {"num_vars": len(a), "names": [f"x{i + 1}" for i in range(len(a))], "bounds": [[0.0, 1.0]] * len(a)}

    out = {
        "generator": "crates/ride-study/tests/data/make_salib_reference.py",
        "versions": {"SALib": version("SALib"), "numpy": version("numpy"), "scipy": version("scipy")},
        "samples": N,
        "num_resamples": NUM_RESAMPLES,
        "conf_level": CONF_LEVEL,
        "seeds": SEEDS,
        "conf_is": "half-width: Z * bootstrap standard deviation (SALib S1_conf, ST_conf)",
        "functions": {
            "ishigami": dict(study("ishigami", ish, ishigami, ishigami_analytic()), a=7.0, b=0.1),
            "sobol_g6": dict(study("sobol_g6", g(A_G6), lambda x: sobol_g(x, A_G6), sobol_g_analytic(A_G6)), a=A_G6),
            "sobol_g8": dict(study("sobol_g8", g(A_G8), lambda x: sobol_g(x, A_G8), sobol_g_analytic(A_G8)), a=A_G8),
        },
    }
    with open(OUT, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    for name, r in out["functions"].items():
        print(name)
        for i, p in enumerate(r["parameters"]):
            print(f"  {p}: S1 {r['first_order'][i]:.5f} (mean est {r['first_order_estimate_mean'][i]:.5f}) "
                  f"conf {r['first_order_conf_mean'][i]:.5f} cov {r['first_order_coverage'][i]:.2f} | "
                  f"ST {r['total'][i]:.5f} (mean est {r['total_estimate_mean'][i]:.5f}) "
                  f"conf {r['total_conf_mean'][i]:.5f} cov {r['total_coverage'][i]:.2f}")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    warnings.simplefilter("ignore")  # SALib warns about its own deprecations
    main()
