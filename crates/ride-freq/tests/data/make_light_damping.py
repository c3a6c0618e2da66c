#!/usr/bin/env python3
"""High-precision references for lightly damped chains (project issue 11, "numbers that are right or
refused").

Run from the repository root (needs mpmath and numpy; NOT run by CI):

    python3 -m venv /tmp/venv-mp && /tmp/venv-mp/bin/pip install mpmath numpy
    /tmp/venv-mp/bin/python crates/ride-freq/tests/data/make_light_damping.py

Writes, next to this script (deterministic output):
    light_damping_ms.csv     mean-square accelerations (m^2/s^4) of every DOF, band or full band
    light_damping_poles.csv  the poles (Im >= 0) of every case, 1/s
    light_damping_elasticity.csv  elasticities (p/RMS) dRMS/dp of the RMS of every DOF

Models (chains: DOF 0 on top, link i joins DOF i and i+1, the last DOF sits on the road through
k_road and c_road; every value is the IEEE-754 double a Rust program parses, mpf(float)):
    model 1  sdof:        m 80 kg, k 60000 N/m and damper c to the road (zeta = c/(2 sqrt(k m)))
    model 2  quarter car: m_s 270, m_u 27 kg, k_s 20000, k_u 160000 N/m, c_s = c, c_u = 0
    model 3  light top:   1 kg on 1e4 N/m (damper c) over 1e7 kg on 1e9 N/m and 1e7 N s/m over
                          1e5 kg on a 1e10 N/m tire: the top mode's damping ratio is ~5e-10 even
                          at c = 0, while the others are 0.05-0.15 (a partly lightly damped model)
    model 4  paper-8dof:  the seed paper's chain with c_s = c (a 13 Hz mode with zeta 2e-5 at
                          c_s = 1e-12)

Road: ISO 8608, G_y(f) = gd0 (f/(v n0))^-w / v, n0 = 0.1 cycles/m. Acceleration PSD of DOF d:
(2 pi f)^4 |H_d(j 2 pi f)|^2 G_y(f) (times |Wk|^2 when weighted, ISO 2631-1 Wk as in ride-iso).

Routes (at least two per value, agreeing to the printed digits):
  * pole-residue closed form (waviness 2): poles by mpmath.polyroots of det Z(s) at
    mp.dps = 60 + |log10 c|, residues by the chain polynomials, the band integral by logarithms
    (-j ln((j w2 - l)/(j w1 - l))); the full band by the limit.
  * Hurwitz / Gradshteyn-Ryzhik 3.112 (waviness 2, full band): one mpmath.lu_solve, weighted or not.
  * mpmath.quad (tanh-sinh) of the PSD over f, split at every pole's damped frequency and at
    f_d +- 10^j half-widths (any waviness; only where the damping leaves enough digits at the
    working precision: 40 digits above the cancellation of K - w^2 M near the resonance).
Elasticities: central differences of the closed forms at mp precision (relative step 1e-25).
"""

import math
import os
import platform

import mpmath
import numpy as np
from mpmath import mp, mpf, mpc

HERE = os.path.dirname(os.path.abspath(__file__))
VERSIONS = f"python {platform.python_version()}, numpy {np.__version__}, mpmath {mpmath.__version__}"
N0 = 0.1
GD0 = 4096e-6  # class E
SPEED = 80.0 / 3.6  # the double 22.22222222222222


def fmt(x):
    return "%.17g" % float(x)


# --------------------------------------------------------------------------------------------
# models
# --------------------------------------------------------------------------------------------
def model(mid, c):
    """(masses, link k, link c, k_road, c_road, names of the parameters in ride's order)."""
    if mid == 1:
        return dict(m=[80.0], k=[], c=[], ku=60000.0, cu=c, params=["m", "k", "c"])
    if mid == 2:
        return dict(m=[270.0, 27.0], k=[20000.0], c=[c], ku=160000.0, cu=0.0,
                    params=["m_s", "m_u", "k_s", "k_u", "c_s", "c_u"])
    if mid == 3:
        return dict(m=[1.0, 1e7, 1e5], k=[1e4, 1e9], c=[c, 1e7], ku=1e10, cu=0.0,
                    params=["m_a", "m_b", "m_c", "k_a", "k_b", "k_c", "c_a", "c_b"])
    if mid == 4:
        return dict(m=[5.31, 28.49, 8.62, 12.78, 1.0, 15.0, 270.0, 27.0],
                    k=[310000.0, 183000.0, 162800.0, 90000.0, 18000.0, 31000.0, 20000.0],
                    c=[400.0, 4750.0, 4585.0, 2064.0, 200.0, 830.0, c],
                    ku=160000.0, cu=0.0, params=None)
    raise ValueError(mid)


def with_param(md, name, value):
    """A copy of md with the named parameter (ride's naming) set to value."""
    md = {k: (list(v) if isinstance(v, list) else v) for k, v in md.items()}
    n = len(md["m"])
    names = md["params"]
    i = names.index(name)
    if n == 1:
        key = ["m", "ku", "cu"][i]
        md[key] = [value] if key == "m" else value
        return md
    # masses, then springs (links then road), then dampers (links then road)
    if i < n:
        md["m"][i] = value
    elif i < 2 * n:
        j = i - n
        if j < n - 1:
            md["k"][j] = value
        else:
            md["ku"] = value
    else:
        j = i - 2 * n
        if j < n - 1:
            md["c"][j] = value
        else:
            md["cu"] = value
    return md


def param_value(md, name):
    n = len(md["m"])
    i = md["params"].index(name)
    if n == 1:
        return [md["m"][0], md["ku"], md["cu"]][i]
    vals = md["m"] + md["k"] + [md["ku"]] + md["c"] + [md["cu"]]
    return vals[i]


# --------------------------------------------------------------------------------------------
# polynomials (ascending coefficients, mpf)
# --------------------------------------------------------------------------------------------
def pmul(a, b):
    out = [mpf(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def psub(a, b):
    n = max(len(a), len(b))
    a = a + [mpf(0)] * (n - len(a))
    b = b + [mpf(0)] * (n - len(b))
    return [x - y for x, y in zip(a, b)]


def chain_polys(md):
    """det Z(s) = P_{n-1} and the numerators N_i of x_i/y (Cramer on the tridiagonal Z)."""
    m = [mpf(x) for x in md["m"]]
    k = [mpf(x) for x in md["k"]]
    c = [mpf(x) for x in md["c"]]
    ku, cu = mpf(md["ku"]), mpf(md["cu"])
    n = len(m)
    kd, cd = [], []
    for i in range(n):
        kd.append((k[i - 1] if i > 0 else 0) + (k[i] if i < n - 1 else ku))
        cd.append((c[i - 1] if i > 0 else 0) + (c[i] if i < n - 1 else cu))
    minors = [[mpf(1)]]  # minors[k+1] = P_k
    for i in range(n):
        z = [kd[i], cd[i], m[i]]
        p = pmul(z, minors[i])
        if i > 0:
            l = [k[i - 1], c[i - 1]]
            p = psub(p, pmul(pmul(l, l), minors[i - 1]))
        minors.append(p)
    den = minors[n]
    nums = []
    for i in range(n):
        q = [mpf(1)]
        for j in range(i, n - 1):
            q = pmul(q, [k[j], c[j]])
        nums.append(pmul(pmul(q, minors[i]), [ku, cu]))
    return den, nums


def peval(p, s):
    acc = mpc(0)
    for coef in reversed(p):
        acc = acc * s + coef
    return acc


def pder(p):
    return [i * p[i] for i in range(1, len(p))]


def wk_polys():
    """ISO 2631-1 Wk as ride-iso builds it: sections with the f64 corner values, in mp."""
    w = lambda f: 2 * mp.pi * mpf(f)
    q = 1 / mpmath.sqrt(2)
    w1, w2, w4, w3, w5, w6 = w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35)
    q4, q5, q6 = mpf(0.63), mpf(0.91), mpf(0.91)
    secs = [
        ([0, 0, 1], [w1 * w1, w1 / q, 1]),
        ([w2 * w2, 0, 0], [w2 * w2, w2 / q, 1]),
        ([w4 * w4, w4 * w4 / w3, 0], [w4 * w4, w4 / q4, 1]),
        ([w5 * w5, w5 / q5, 1], [w6 * w6, w6 / q6, 1]),
    ]
    num, den = [mpf(1)], [mpf(1)]
    for a, b in secs:
        num = pmul(num, [mpf(x) for x in a])
        den = pmul(den, [mpf(x) for x in b])
    while len(num) > 1 and num[-1] == 0:
        num.pop()
    return num, den


# --------------------------------------------------------------------------------------------
# routes
# --------------------------------------------------------------------------------------------
def level(gd0, v):
    """White road-velocity level (w = 2), one-sided, (m/s)^2/Hz."""
    return (2 * mp.pi) ** 2 * mpf(gd0) * mpf(N0) ** 2 * mpf(v)


def poles(den):
    desc = list(reversed(den))
    roots = mpmath.polyroots(desc, maxsteps=400, extraprec=4 * mp.dps)
    return [mpc(r) for r in roots]


def ms_residue(md, gd0, v, w1, w2):
    """Mean squares (w = 2) over [w1, w2] rad/s (w2 = inf: full band) by the pole-residue form."""
    den, nums = chain_polys(md)
    lam = poles(den)
    dden = pder(den)
    L = level(gd0, v)
    out = []
    for num in nums:
        sn = [mpf(0)] + num  # s * N: the velocity transmissibility's numerator
        lead = sn[len(den) - 1] / den[-1] if len(sn) >= len(den) else mpf(0)
        rho = [peval(sn, l) / peval(dden, l) for l in lam]
        total = mpf(0)
        for kk, lk in enumerate(lam):
            s = mpc(0)
            for ll, lm in enumerate(lam):
                s += mpmath.conj(rho[ll]) / (lk + mpmath.conj(lm))
            coef = mpmath.conj(lead) * rho[kk] - rho[kk] * s
            if w2 == mpmath.inf:
                integral = mpc(0, -1) * (mpc(0, mp.pi / 2) - mpmath.log(mpc(0, w1) - lk))
            else:
                integral = mpc(0, -1) * mpmath.log((mpc(0, w2) - lk) / (mpc(0, w1) - lk))
            total += 2 * mpmath.re(coef * integral)
        if w2 == mpmath.inf:
            if lead != 0:
                out.append(mpmath.inf)
                continue
        else:
            total += abs(lead) ** 2 * (w2 - w1)
        out.append(L / (2 * mp.pi) * total)
    return out, lam


def ms_hurwitz(md, gd0, v, weighted=False):
    """Full-band mean squares (w = 2) by Gradshteyn-Ryzhik 3.112 with one Hurwitz solve."""
    den, nums = chain_polys(md)
    if weighted:
        wn, wd = wk_polys()
        den = pmul(den, wd)
        nums = [pmul(x, wn) for x in nums]
    n = len(den) - 1
    d = list(reversed(den))  # d_k: coefficient of s^(n-k)
    H = mpmath.matrix(n, n)
    for r in range(n):
        for cc in range(n):
            kk = 2 * cc + 1 - r
            if 0 <= kk <= n:
                H[r, cc] = d[kk]
    e0 = mpmath.matrix(n, 1)
    e0[0] = 1
    u = mpmath.lu_solve(H, e0)
    L = level(gd0, v)
    out = []
    for num in nums:
        sn = [mpf(0)] + num
        if len(sn) > n:
            if any(x != 0 for x in sn[n:]):
                out.append(mpmath.inf)
                continue
            sn = sn[:n]
        acc = mpf(0)
        for j in range(n):
            mm = n - 1 - j
            e = mpf(0)
            for a in range(len(sn)):
                b = 2 * mm - a
                if 0 <= b < len(sn):
                    e += (1 if b % 2 == 0 else -1) * sn[a] * sn[b]
            acc += e * u[j]
        out.append(-(mp.pi / d[0]) * acc * L / (4 * mp.pi))
    return out


def tri_h(md, w):
    """H(jw) of every DOF by Thomas elimination in mp (w in rad/s)."""
    m, k, c = md["m"], md["k"], md["c"]
    n = len(m)
    diag, off = [], []
    w2 = w * w
    for i in range(n):
        kd = (k[i - 1] if i > 0 else 0) + (k[i] if i < n - 1 else md["ku"])
        cd = (c[i - 1] if i > 0 else 0) + (c[i] if i < n - 1 else md["cu"])
        diag.append(mpc(mpf(kd) - w2 * mpf(m[i]), w * mpf(cd)))
    for i in range(n - 1):
        off.append(mpc(-mpf(k[i]), -w * mpf(c[i])))
    rhs = [mpc(0)] * (n - 1) + [mpc(mpf(md["ku"]), w * mpf(md["cu"]))]
    cp, dp = [mpc(0)] * n, [mpc(0)] * n
    for i in range(n):
        den = diag[i] - (off[i - 1] * cp[i - 1] if i > 0 else 0)
        if i < n - 1:
            cp[i] = off[i] / den
        dp[i] = (rhs[i] - (off[i - 1] * dp[i - 1] if i > 0 else 0)) / den
    x = [mpc(0)] * n
    x[n - 1] = dp[n - 1]
    for i in range(n - 2, -1, -1):
        x[i] = dp[i] - cp[i] * x[i + 1]
    return x


def ms_quad(md, gd0, wav, v, f1, f2, lam, weighted=False):
    """Mean squares over [f1, f2] Hz by mpmath.quad, split around every pole (20 guard digits)."""
    mp.dps += 20
    try:
        return _ms_quad(md, gd0, wav, v, f1, f2, lam, weighted)
    finally:
        mp.dps -= 20


def _ms_quad(md, gd0, wav, v, f1, f2, lam, weighted):
    gd0, wav, v = mpf(gd0), mpf(wav), mpf(v)
    f1, f2 = mpf(f1), mpf(f2)
    pts = {f1, f2}
    for l in lam:
        if l.imag <= 0:
            continue
        fd, g = l.imag / (2 * mp.pi), -l.real / (2 * mp.pi)
        for sgn in (-1, 1):
            step = g
            while step < mpf("0.3") * fd:
                p = fd + sgn * step
                if f1 < p < f2:
                    pts.add(p)
                step *= 10
        if f1 < fd < f2:
            pts.add(fd)
    lo, hi = mpmath.log10(f1), mpmath.log10(f2)
    nseg = int(math.ceil(float(hi - lo) * 10))
    for i in range(1, nseg):
        pts.add(mpf(10) ** (lo + (hi - lo) * i / nseg))
    pts = sorted(pts)
    if weighted:
        wn, wd = wk_polys()
    cache = {}

    def vals(f):
        if f in cache:
            return cache[f]
        w = 2 * mp.pi * f
        h = tri_h(md, w)
        g = w ** 4 * gd0 * (f / (v * N0)) ** (-wav) / v
        if weighted:
            s = mpc(0, w)
            g *= abs(peval(wn, s) / peval(wd, s)) ** 2
        out = [g * (x.real ** 2 + x.imag ** 2) for x in h]
        cache[f] = out
        return out

    return [mpmath.quad(lambda f: vals(f)[d], pts) for d in range(len(md["m"]))]


# --------------------------------------------------------------------------------------------
# cases
# --------------------------------------------------------------------------------------------
SDOF_ZETAS = [1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12]
QC_CS = [2000.0, 200.0, 20.0, 2.0, 0.2, 2e-3, 2e-5, 2e-7, 2e-9, 1e-12, 1e-100, 1e-300]
TOP_C = [0.0, 1e-3, 1.0]
PAPER_CS = [1e-12]
BANDS = [(0.5, 80.0), (1.0, 4.0), (4.0, 5.0), (0.5, 1.2)]


def sdof_c(z):
    return float(2 * z * math.sqrt(60000.0 * 80.0))


def dps_for(c):
    """Working precision: 40 digits plus what K - w^2 M and the Hurwitz solve cancel."""
    if c == 0:
        return 80
    return 40 + max(0, int(-math.log10(c))) + 10


def cases():
    """(model, c, f1, f2 (inf = full band), waviness, weighted)."""
    out = []
    for z in SDOF_ZETAS:
        c = sdof_c(z)
        for f1, f2 in BANDS[:3]:
            out.append((1, c, f1, f2, 2.0, False))
        if z >= 1e-8:
            # a band edge at the damped natural frequency: half the resonance is inside
            out.append((1, c, 1.0, "fd", 2.0, False))
        out.append((1, c, 0.5, 80.0, 2.5, False))
    for c in QC_CS:
        out.append((2, c, 0.5, 80.0, 2.0, False))
        out.append((2, c, 0.0, math.inf, 2.0, False))
        out.append((2, c, 0.5, 1.2, 2.0, False))
        if c >= 1e-9:
            out.append((2, c, 0.5, 80.0, 2.5, False))
            out.append((2, c, 0.5, 80.0, 2.0, True))
        out.append((2, c, 0.0, math.inf, 2.0, True))
    for c in TOP_C:
        out.append((3, c, 0.0, math.inf, 2.0, False))
        out.append((3, c, 0.5, 80.0, 2.0, False))
    for c in PAPER_CS:
        out.append((4, c, 0.0, math.inf, 2.0, False))
        out.append((4, c, 0.5, 80.0, 2.0, False))
    return out


def main():
    print(f"Versions: {VERSIONS}")
    ms_rows, pole_rows, el_rows = [], [], []
    worst = {"res-hur": mpf(0), "res-quad": mpf(0), "hur-quad(wk)": mpf(0)}
    seen_poles = set()
    for mid, c, f1, f2, wav, weighted in cases():
        mp.dps = dps_for(c)
        md = model(mid, c)
        den, _ = chain_polys(md)
        lam = poles(den)
        if f2 == "fd":
            f2 = float(max(l.imag for l in lam) / (2 * mp.pi))
        if (mid, c) not in seen_poles:
            seen_poles.add((mid, c))
            for l in sorted([l for l in lam if l.imag > 0], key=lambda l: l.imag):
                pole_rows.append([mid, c, l.real, l.imag])
        full = f2 == math.inf
        w1 = 2 * mp.pi * mpf(f1)
        w2 = mpmath.inf if full else 2 * mp.pi * mpf(f2)
        checks = []
        if weighted:
            if full:
                ms = ms_hurwitz(md, GD0, SPEED, weighted=True)
                route = "hurwitz(wk)"
                if c >= 1e-9:
                    # the weighting's band limits make [1e-4, 1e4] Hz the whole integral to 1e-20
                    q = ms_quad(md, GD0, 2.0, SPEED, 1e-4, 1e4, lam, weighted=True)
                    checks.append(("hur-quad(wk)", q))
            else:
                ms = ms_quad(md, GD0, wav, SPEED, f1, f2, lam, weighted=True)
                route = "quad(wk)"
        elif wav == 2.0:
            ms, _ = ms_residue(md, GD0, SPEED, w1, w2)
            route = "residue"
            if full:
                checks.append(("res-hur", ms_hurwitz(md, GD0, SPEED)))
            elif c >= 1e-9 and (mid != 1 or c > 1e-7):
                checks.append(("res-quad", ms_quad(md, GD0, wav, SPEED, f1, f2, lam)))
        else:
            ms = ms_quad(md, GD0, wav, SPEED, f1, f2, lam)
            route = "quad"
        for name, other in checks:
            for a, b in zip(ms, other):
                if a != mpmath.inf:
                    worst[name] = max(worst[name], abs(a - b) / abs(a))
        zmin = min(-l.real / abs(l) for l in lam if l.imag > 0)
        print(f"[ms] model {mid} c={c:g} band {f1}-{f2} w={wav} {'Wk' if weighted else ''} "
              f"zeta_min {mpmath.nstr(zmin, 3)} ({route}): "
              + ", ".join(mpmath.nstr(x, 12) for x in ms)
              + "".join(f"  {n} rel diff {mpmath.nstr(max(abs(a - b) / abs(a) for a, b in zip(ms, o) if a != mpmath.inf), 3)}"
                        for n, o in checks))
        for d, x in enumerate(ms):
            ms_rows.append([mid, c, f1, f2, wav, 1 if weighted else 0, d, x])
    # elasticities of every DOF's RMS (w = 2, unweighted): central differences of the closed
    # forms at high precision
    el_cases = [(2, c, 0.0, math.inf) for c in [2000.0, 2.0, 2e-5, 1e-12, 1e-100]]
    el_cases += [(2, c, 0.5, 80.0) for c in [2000.0, 2.0, 2e-3, 2e-5, 2e-7, 1e-12]]
    el_cases += [(1, sdof_c(z), 0.5, 80.0) for z in [1e-1, 1e-4, 1e-8, 1e-12]]
    for mid, c, f1, f2 in el_cases:
        mp.dps = dps_for(c) + 40
        md = model(mid, c)
        full = f2 == math.inf
        w1 = 2 * mp.pi * mpf(f1)
        w2 = mpmath.inf if full else 2 * mp.pi * mpf(f2)

        def rms(mdx):
            if full:
                return [mpmath.sqrt(x) for x in ms_hurwitz(mdx, GD0, SPEED)]
            return [mpmath.sqrt(x) for x in ms_residue(mdx, GD0, SPEED, w1, w2)[0]]

        base = rms(md)
        for pi, pname in enumerate(md["params"]):
            p = mpf(param_value(md, pname))
            if p == 0:
                continue
            h = p * mpf("1e-25")
            up = rms(with_param(md, pname, p + h))
            dn = rms(with_param(md, pname, p - h))
            for d in range(len(base)):
                e = p / base[d] * (up[d] - dn[d]) / (2 * h)
                el_rows.append([mid, c, f1, f2, pi, d, e])
        mine = [r[6] for r in el_rows if r[:4] == [mid, c, f1, f2] and r[5] == 0]
        print(f"[elasticity] model {mid} c={c:g} band {f1}-{f2} dof 0: "
              + ", ".join(mpmath.nstr(x, 10) for x in mine))
    head = [
        "# Generated by crates/ride-freq/tests/data/make_light_damping.py -- do not edit by hand",
        f"# Versions: {VERSIONS}",
        "# Models: 1 sdof (m 80, k 60000, c to the road); 2 quarter car (m_s 270, m_u 27, k_s 20000,",
        "#   k_u 160000, c_s = value, c_u 0); 3 light top (1 kg / 1e4 N/m, damper value; 1e7 kg /",
        "#   1e9 N/m, 1e7 N s/m; 1e5 kg / 1e10 N/m tire); 4 paper-8dof with c_s = value.",
        f"# Road: gd0 {GD0!r} m^3, n0 0.1, speed {SPEED!r} m/s; G_y(f) = gd0 (f/(v n0))^-w / v.",
    ]
    with open(os.path.join(HERE, "light_damping_ms.csv"), "w") as fh:
        fh.write("\n".join(head) + "\n")
        fh.write("# Mean-square acceleration (m^2/s^4) of DOF `dof` over [f1, f2] Hz (f2 = inf: full band),\n")
        fh.write("# unweighted (weighted = 0) or ISO 2631-1 Wk-weighted (1). w = 2: pole-residue closed form\n")
        fh.write("# (full band also Hurwitz); w != 2 or Wk bands: mpmath.quad split around every pole.\n")
        fh.write("# Worst cross-route relative differences: "
                 + ", ".join(f"{k} {mpmath.nstr(v, 3)}" for k, v in worst.items()) + "\n")
        fh.write("model,value,f1_hz,f2_hz,waviness,weighted,dof,mean_square\n")
        for r in ms_rows:
            fh.write(",".join([str(r[0]), fmt(r[1]), fmt(r[2]), "inf" if r[3] == math.inf else fmt(r[3]),
                               fmt(r[4]), str(r[5]), str(r[6]), fmt(r[7])]) + "\n")
    with open(os.path.join(HERE, "light_damping_poles.csv"), "w") as fh:
        fh.write("\n".join(head) + "\n")
        fh.write("# Poles with Im > 0 (1/s) by mpmath.polyroots of det Z(s), sorted by Im.\n")
        fh.write("model,value,re_per_s,im_per_s\n")
        for r in pole_rows:
            fh.write(",".join([str(r[0]), fmt(r[1]), fmt(r[2]), fmt(r[3])]) + "\n")
    with open(os.path.join(HERE, "light_damping_elasticity.csv"), "w") as fh:
        fh.write("\n".join(head) + "\n")
        fh.write("# Elasticity (p/RMS_d) dRMS_d/dp, w = 2, unweighted, central differences (relative step\n")
        fh.write("# 1e-25) of the closed forms (full band: Hurwitz; band: pole-residue) at mp.dps >= 80.\n")
        fh.write("# parameter = index in ride's parameter order (masses, springs, dampers).\n")
        fh.write("model,value,f1_hz,f2_hz,parameter,dof,elasticity\n")
        for r in el_rows:
            fh.write(",".join([str(r[0]), fmt(r[1]), fmt(r[2]), "inf" if r[3] == math.inf else fmt(r[3]),
                               str(r[4]), str(r[5]), fmt(r[6])]) + "\n")
    print("worst cross-route differences:", {k: mpmath.nstr(v, 3) for k, v in worst.items()})


if __name__ == "__main__":
    main()
