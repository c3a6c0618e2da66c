//! `H(jω)` by a direct solve of the dynamic stiffness `Z(ω) = K − ω²M + jωC` per frequency.
use num_complex::Complex64 as C64;
use ride_model::Matrices;

use crate::linalg::lu_solve_in_place;

/// A direct solver planned once for a model: the O(n) chain recursion when `K` and `C` are
/// tridiagonal, a dense complex LU otherwise (and as the fallback when a chain pivot vanishes).
#[derive(Debug, Clone)]
pub struct DirectSolver {
    n: usize,
    mass: Vec<f64>,
    k: Vec<f64>,
    c: Vec<f64>,
    b: Vec<f64>,
    bc: Vec<f64>,
    chain: bool,
    /// First DOF with a road coupling: above it the chain's right-hand side is zero.
    first_road: usize,
    // Chain coefficients: the (i, i+1) off-diagonal, minus the link's stiffness and damping.
    ko: Vec<f64>,
    co: Vec<f64>,
}

/// Scratch for [`DirectSolver::solve_with`]: reuse it across calls to avoid allocation.
#[derive(Debug, Clone, Default)]
pub struct DirectScratch {
    z: Vec<C64>,
    cp: Vec<C64>,
    // Structure-of-arrays lanes of the batched chain recursion.
    lanes_cp: Vec<[f64; LANES]>,
    lanes_cpi: Vec<[f64; LANES]>,
    lanes_x: Vec<[f64; LANES]>,
    lanes_xi: Vec<[f64; LANES]>,
}

/// What one step of the chain recursion needs of DOF `i`: its mass, road coupling and the link to
/// the DOF below (zero for the last DOF).
struct Link {
    mass: f64,
    b: f64,
    bc: f64,
    k: f64,
    c: f64,
}

/// The outcome of one [`chain_step`]: `c'`, `r'`, the carries `s` and `t` to the next DOF
/// (complex numbers as (re, im)), and `|d|²` of the pivot (0 when it vanished).
struct Step {
    ns: f64,
    c: (f64, f64),
    r: (f64, f64),
    s: (f64, f64),
    t: (f64, f64),
}

/// Frequencies processed together by [`DirectSolver::solve_batch`]: independent recursions side by
/// side, so that the serial chain of divisions of one frequency does not bound the throughput.
pub const LANES: usize = 16;

impl DirectSolver {
    /// Plans the solver for the assembled matrices.
    pub fn new(m: &Matrices) -> Self {
        let n = m.len();
        let full = |mat: &ride_model::Matrix| mat.as_slice().to_vec();
        DirectSolver {
            n,
            mass: m.mass.clone(),
            k: full(&m.stiffness),
            c: full(&m.damping),
            b: m.road_stiffness.clone(),
            bc: m.road_damping.clone(),
            chain: m.is_tridiagonal(),
            first_road: (0..n)
                .find(|&i| m.road_stiffness[i] != 0.0 || m.road_damping[i] != 0.0)
                .unwrap_or(n),
            ko: (0..n.saturating_sub(1))
                .map(|i| m.stiffness[(i, i + 1)])
                .collect(),
            co: (0..n.saturating_sub(1))
                .map(|i| m.damping[(i, i + 1)])
                .collect(),
        }
    }

    /// Plans a solver that always uses the dense complex LU, even for a chain (the oracle of the
    /// chain recursion in tests, and the general-network path).
    pub fn dense(m: &Matrices) -> Self {
        DirectSolver {
            chain: false,
            ..DirectSolver::new(m)
        }
    }

    /// Number of DOFs.
    pub fn dofs(&self) -> usize {
        self.n
    }

    /// True when the chain recursion is used.
    pub fn is_chain(&self) -> bool {
        self.chain
    }

    /// Allocates a scratch buffer for this solver.
    pub fn scratch(&self) -> DirectScratch {
        DirectScratch {
            z: vec![C64::new(0.0, 0.0); self.n * self.n],
            cp: vec![C64::new(0.0, 0.0); self.n],
            lanes_cp: vec![[0.0; LANES]; self.n],
            lanes_cpi: vec![[0.0; LANES]; self.n],
            lanes_x: vec![[0.0; LANES]; self.n],
            lanes_xi: vec![[0.0; LANES]; self.n],
        }
    }

    /// `H(jω)` for every DOF into `out` (length n). Returns `false` if `Z(ω)` is singular (ω is a pole
    /// of an undamped model).
    pub fn solve_with(&self, omega: f64, out: &mut [C64], scratch: &mut DirectScratch) -> bool {
        if self.chain && self.chain_solve(omega, out, &mut scratch.cp) {
            return true;
        }
        self.dense_solve(omega, out, &mut scratch.z)
    }

    /// `H(jω)` of every DOF at every `omegas[i]` into `out[i * n + d]` (frequency-major). Returns
    /// `false` if `Z(ω)` is singular at one of them. The same arithmetic as
    /// [`DirectSolver::solve_with`], [`LANES`] frequencies at a time.
    pub fn solve_batch(
        &self,
        omegas: &[f64],
        out: &mut [C64],
        scratch: &mut DirectScratch,
    ) -> bool {
        let n = self.n;
        assert_eq!(
            out.len(),
            omegas.len() * n,
            "out must hold n values per frequency"
        );
        if !self.chain {
            return omegas
                .iter()
                .zip(out.chunks_exact_mut(n))
                .all(|(&w, o)| self.dense_solve(w, o, &mut scratch.z));
        }
        let mut ok = true;
        for (ws, os) in omegas.chunks(LANES).zip(out.chunks_mut(LANES * n)) {
            if self.chain_lanes(ws, os, scratch) {
                continue;
            }
            for (&w, o) in ws.iter().zip(os.chunks_exact_mut(n)) {
                ok &= self.solve_with(w, o, scratch);
            }
        }
        ok
    }

    /// The chain recursion for up to [`LANES`] frequencies in structure-of-arrays form (a short
    /// batch is padded with its last frequency): [`chain_step`] per lane, then the back
    /// substitution, the same arithmetic as [`DirectSolver::solve_with`].
    #[inline]
    fn chain_lanes(&self, ws: &[f64], out: &mut [C64], s: &mut DirectScratch) -> bool {
        let n = self.n;
        let w: [f64; LANES] = std::array::from_fn(|l| ws[l.min(ws.len() - 1)]);
        let (mut sr, mut si) = ([0.0; LANES], [0.0; LANES]);
        let (mut tr, mut ti) = ([0.0; LANES], [0.0; LANES]);
        let mut singular = false;
        for i in 0..n {
            let (cp, cpi, x, xi) = (
                &mut s.lanes_cp[i],
                &mut s.lanes_cpi[i],
                &mut s.lanes_x[i],
                &mut s.lanes_xi[i],
            );
            let rhs = i >= self.first_road;
            let k = self.coefficients(i);
            let mut nsv = [1.0; LANES];
            for l in 0..LANES {
                let st = chain_step(&k, w[l], rhs, (sr[l], si[l]), (tr[l], ti[l]));
                nsv[l] = st.ns;
                (cp[l], cpi[l]) = st.c;
                (x[l], xi[l]) = st.r;
                (sr[l], si[l]) = st.s;
                (tr[l], ti[l]) = st.t;
            }
            singular |= nsv.contains(&0.0);
        }
        if singular {
            return false;
        }
        for i in (0..n.saturating_sub(1)).rev() {
            let (nx, nxi) = (s.lanes_x[i + 1], s.lanes_xi[i + 1]);
            let (cp, cpi) = (s.lanes_cp[i], s.lanes_cpi[i]);
            let (x, xi) = (&mut s.lanes_x[i], &mut s.lanes_xi[i]);
            for l in 0..LANES {
                x[l] += cp[l] * nx[l] - cpi[l] * nxi[l];
                xi[l] += cp[l] * nxi[l] + cpi[l] * nx[l];
            }
        }
        for (l, o) in out.chunks_exact_mut(n).take(ws.len()).enumerate() {
            for ((v, x), xi) in o.iter_mut().zip(&s.lanes_x).zip(&s.lanes_xi) {
                *v = C64::new(x[l], xi[l]);
            }
        }
        true
    }

    /// The coefficients of DOF `i` that [`chain_step`] needs.
    #[inline(always)]
    fn coefficients(&self, i: usize) -> Link {
        let (ko, co) = if i + 1 < self.n {
            (self.ko[i], self.co[i])
        } else {
            (0.0, 0.0)
        };
        Link {
            mass: self.mass[i],
            b: self.b[i],
            bc: self.bc[i],
            k: -ko,
            c: -co,
        }
    }

    /// Allocating convenience form of [`DirectSolver::solve_with`].
    pub fn solve(&self, omega: f64) -> Option<Vec<C64>> {
        let mut out = vec![C64::new(0.0, 0.0); self.n];
        let mut s = self.scratch();
        self.solve_with(omega, &mut out, &mut s).then_some(out)
    }

    /// The chain recursion from the top of the chain down ([`DirectSolver::chain_step`]), then
    /// `x_i = r'_i + c'_i x_{i+1}` back up.
    #[inline]
    fn chain_solve(&self, omega: f64, x: &mut [C64], cp: &mut [C64]) -> bool {
        let n = self.n;
        let (mut s, mut t) = ((0.0, 0.0), (0.0, 0.0));
        for i in 0..n {
            let st = chain_step(&self.coefficients(i), omega, i >= self.first_road, s, t);
            if st.ns == 0.0 {
                return false;
            }
            cp[i] = C64::new(st.c.0, st.c.1);
            x[i] = C64::new(st.r.0, st.r.1);
            (s, t) = (st.s, st.t);
        }
        for i in (0..n.saturating_sub(1)).rev() {
            let (next, c) = (x[i + 1], cp[i]);
            x[i].re += c.re * next.re - c.im * next.im;
            x[i].im += c.re * next.im + c.im * next.re;
        }
        true
    }

    fn dense_solve(&self, omega: f64, x: &mut [C64], z: &mut [C64]) -> bool {
        let n = self.n;
        let w2 = omega * omega;
        for i in 0..n {
            for j in 0..n {
                let m = if i == j { self.mass[i] } else { 0.0 };
                z[i * n + j] = C64::new(self.k[i * n + j] - w2 * m, omega * self.c[i * n + j]);
            }
            x[i] = C64::new(self.b[i], omega * self.bc[i]);
        }
        lu_solve_in_place(n, z, x)
    }
}

/// One step of the chain recursion at a DOF (real arithmetic, shared by the scalar and the lane
/// kernels so that they agree bit for bit).
///
/// With `z_i = k_{i,i+1} + jω c_{i,i+1}` the link to the DOF below and `R_i = b_i + jω b_c,i`
/// the road coupling, the dynamic stiffness of everything at and above DOF `i` except the link
/// below is `u_i = R_i − ω² m_i + s_i`, where `s_i = z_{i−1} u_{i−1}/(z_{i−1} + u_{i−1})` is the
/// sub-chain above seen through its link, in series: no `z − z²/(z + u)` cancellation (the plain
/// Thomas pivot lost 8 digits on a 1e9 N/m mount over a 10 N/m spring). The pivot is
/// `d_i = u_i + z_i`, `c'_i = z_i/d_i` (so that `x_i = r'_i + c'_i x_{i+1}`), and
/// `r'_i = (R_i + t_i)/d_i` with `t_i = z_{i−1} r'_{i−1}`.
#[inline(always)]
fn chain_step(k: &Link, w: f64, rhs: bool, s: (f64, f64), t: (f64, f64)) -> Step {
    let (rr, ri) = (k.b, w * k.bc);
    let (zr, zi) = (k.k, w * k.c);
    let ur = rr - w * w * k.mass + s.0;
    let ui = ri + s.1;
    let (dr, di) = (ur + zr, ui + zi);
    let ns = dr * dr + di * di;
    let q = 1.0 / ns;
    let (ir, ii) = (dr * q, -di * q);
    let c = (zr * ir - zi * ii, zr * ii + zi * ir);
    let s_next = (ur * c.0 - ui * c.1, ur * c.1 + ui * c.0);
    let (r, t_next) = if rhs {
        let (br, bi) = (rr + t.0, ri + t.1);
        let r = (br * ir - bi * ii, br * ii + bi * ir);
        (r, (zr * r.0 - zi * r.1, zr * r.1 + zi * r.0))
    } else {
        ((0.0, 0.0), (0.0, 0.0))
    };
    Step {
        ns,
        c,
        r,
        s: s_next,
        t: t_next,
    }
}
