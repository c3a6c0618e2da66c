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
}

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
            if d.re == 0.0 && d.im == 0.0 {
                return false;
            }
            let inv = d.inv();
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
