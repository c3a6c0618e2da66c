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
    // Chain coefficients: diagonal and the (i, i+1) off-diagonal.
    kd: Vec<f64>,
    cd: Vec<f64>,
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
            kd: (0..n).map(|i| m.stiffness[(i, i)]).collect(),
            cd: (0..n).map(|i| m.damping[(i, i)]).collect(),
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
    /// batch is padded with its last frequency).
    #[inline]
    fn chain_lanes(&self, ws: &[f64], out: &mut [C64], s: &mut DirectScratch) -> bool {
        let n = self.n;
        let w: [f64; LANES] = std::array::from_fn(|l| ws[l.min(ws.len() - 1)]);
        let w2: [f64; LANES] = std::array::from_fn(|l| w[l] * w[l]);
        let (mut pc, mut pci) = ([0.0; LANES], [0.0; LANES]);
        let (mut pr, mut pri) = ([0.0; LANES], [0.0; LANES]);
        let mut singular = false;
        let mut nsv = [0.0; LANES];
        for i in 0..n {
            let (kd, m, cd, b, bc) = (self.kd[i], self.mass[i], self.cd[i], self.b[i], self.bc[i]);
            let (ko_prev, co_prev) = if i > 0 {
                (self.ko[i - 1], self.co[i - 1])
            } else {
                (0.0, 0.0)
            };
            let (ko, co) = if i + 1 < n {
                (self.ko[i], self.co[i])
            } else {
                (0.0, 0.0)
            };
            let (cp, cpi, x, xi) = (
                &mut s.lanes_cp[i],
                &mut s.lanes_cpi[i],
                &mut s.lanes_x[i],
                &mut s.lanes_xi[i],
            );
            if i < self.first_road {
                // No road coupling at or above this DOF: the right-hand side is still zero.
                for l in 0..LANES {
                    let (er, ei) = (ko_prev, w[l] * co_prev);
                    let dr = kd - w2[l] * m - (er * pc[l] - ei * pci[l]);
                    let di = w[l] * cd - (er * pci[l] + ei * pc[l]);
                    let ns = dr * dr + di * di;
                    nsv[l] = ns;
                    let q = 1.0 / ns;
                    let (ir, ii) = (dr * q, -di * q);
                    let (enr, eni) = (ko, w[l] * co);
                    pc[l] = enr * ir - eni * ii;
                    pci[l] = enr * ii + eni * ir;
                    cp[l] = pc[l];
                    cpi[l] = pci[l];
                    x[l] = 0.0;
                    xi[l] = 0.0;
                }
                singular |= nsv.contains(&0.0);
                continue;
            }
            for l in 0..LANES {
                let (er, ei) = (ko_prev, w[l] * co_prev);
                let dr = kd - w2[l] * m - (er * pc[l] - ei * pci[l]);
                let di = w[l] * cd - (er * pci[l] + ei * pc[l]);
                let rr = b - (er * pr[l] - ei * pri[l]);
                let ri = w[l] * bc - (er * pri[l] + ei * pr[l]);
                let ns = dr * dr + di * di;
                nsv[l] = ns;
                let q = 1.0 / ns;
                let (ir, ii) = (dr * q, -di * q);
                let (enr, eni) = (ko, w[l] * co);
                pc[l] = enr * ir - eni * ii;
                pci[l] = enr * ii + eni * ir;
                pr[l] = rr * ir - ri * ii;
                pri[l] = rr * ii + ri * ir;
                cp[l] = pc[l];
                cpi[l] = pci[l];
                x[l] = pr[l];
                xi[l] = pri[l];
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
                x[l] -= cp[l] * nx[l] - cpi[l] * nxi[l];
                xi[l] -= cp[l] * nxi[l] + cpi[l] * nx[l];
            }
        }
        for (l, o) in out.chunks_exact_mut(n).take(ws.len()).enumerate() {
            for ((v, x), xi) in o.iter_mut().zip(&s.lanes_x).zip(&s.lanes_xi) {
                *v = C64::new(x[l], xi[l]);
            }
        }
        true
    }

    /// Allocating convenience form of [`DirectSolver::solve_with`].
    pub fn solve(&self, omega: f64) -> Option<Vec<C64>> {
        let mut out = vec![C64::new(0.0, 0.0); self.n];
        let mut s = self.scratch();
        self.solve_with(omega, &mut out, &mut s).then_some(out)
    }

    /// Thomas algorithm from the top of the chain down; `x_i = r'_i − c'_i x_{i+1}` back up.
    /// `c'_i` is minus the ratio `x_i/x_{i+1}` of the sub-chain above, so no cancellation occurs.
    #[inline]
    fn chain_solve(&self, omega: f64, x: &mut [C64], cp: &mut [C64]) -> bool {
        let n = self.n;
        let w2 = omega * omega;
        let mut prev_c = C64::new(0.0, 0.0);
        let mut prev_r = C64::new(0.0, 0.0);
        for i in 0..n {
            let mut d = C64::new(self.kd[i] - w2 * self.mass[i], omega * self.cd[i]);
            let mut r = C64::new(self.b[i], omega * self.bc[i]);
            if i > 0 {
                let e = C64::new(self.ko[i - 1], omega * self.co[i - 1]);
                d -= e * prev_c;
                r -= e * prev_r;
            }
            let ns = d.re * d.re + d.im * d.im;
            if ns == 0.0 {
                return false;
            }
            let q = 1.0 / ns;
            let inv = C64::new(d.re * q, -d.im * q);
            prev_c = if i + 1 < n {
                C64::new(self.ko[i], omega * self.co[i]) * inv
            } else {
                C64::new(0.0, 0.0)
            };
            prev_r = r * inv;
            cp[i] = prev_c;
            x[i] = prev_r;
        }
        for i in (0..n.saturating_sub(1)).rev() {
            let next = x[i + 1];
            x[i] -= cp[i] * next;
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
