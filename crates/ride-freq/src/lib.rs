//! # ride-freq: the frequency domain
//!
//! Modes, frequency responses `H(jω)` and spectral ride-comfort metrics of a [`ride_model::Model`]
//! excited by the road.
//!
//! ## Conventions
//! - `H_d(jω) = X_d/Y` is the complex **displacement transmissibility** of DOF `d` from the road
//!   displacement; it is also the acceleration transmissibility (road acceleration to DOF
//!   acceleration). The absolute acceleration per metre of road displacement is `−ω² H_d`.
//!   `H_d(0) = 1` for every DOF of a grounded model.
//! - Frequencies are in Hz at every interface (`frequency_hz`); `ω = 2πf` in rad/s inside.
//! - Phase in degrees in (−180, 180]; magnitudes are plain ratios.
//! - PSDs are one-sided. The acceleration PSD of DOF `d` on a road with temporal displacement PSD
//!   `G_y(f)` is `(2πf)⁴ |H_d|² G_y(f)`, in (m/s²)²/Hz. RMS over a band `[f1, f2]` is the square root
//!   of its integral.
//! - The seed paper's SEAT = RMS(q̈_st)/RMS(q̈_cf) and STHT = RMS(q̈_h)/RMS(q̈_st), unweighted, taken at
//!   the model's [`ride_model::Roles`].
//!
//! ## Two ways to `H(jω)`, and what is exact
//! - [`DirectSolver`]: solves `Z(ω) x = b + jω b_c` per frequency: the O(n) chain recursion for a
//!   chain, a dense complex LU for a general network. Exact up to rounding.
//! - [`ModalForm`]: `H_d(s) = Σ_k R_dk/(s − λ_k)` over the eigenvalues of the state matrix, factored
//!   once. Exact up to the rounding of the eigen-decomposition. Tests hold the two to 1e-9 relative.
//! - [`spectral`](mod@spectral): band RMS by adaptive Gauss–Kronrod quadrature in log-frequency, split at the modal
//!   frequencies, with an error estimate; [`exact`]: the same integral in closed form from the
//!   pole–residue form when the road velocity is white (waviness 2).
#![deny(missing_docs)]

pub mod closed;
pub mod direct;
pub mod exact;
pub mod gradient;
pub mod linalg;
pub mod lyapunov;
pub mod modal;
pub mod response;
pub mod spectral;

pub use direct::{DirectScratch, DirectSolver};
pub use modal::{ModalForm, ModalScratch, Mode, Modes};
pub use response::{FrequencyGrid, FrequencyResponse, Method, ResponsePlan};
pub use spectral::{spectral, Band, Integration, SpectralOptions, SpectralPlan, SpectralResult};

use std::fmt;

/// Why a frequency-domain computation could not be done.
#[derive(Debug, Clone, PartialEq)]
pub enum FreqError {
    /// The eigensolver did not converge.
    EigenNoConvergence,
    /// The state matrix is defective (its eigenvectors are not a basis): no modal form.
    Defective,
    /// A pole on or right of the imaginary axis: the response to a stationary road is unbounded.
    Unstable {
        /// The offending pole, 1/s.
        pole_re: f64,
        /// Its imaginary part, 1/s.
        pole_im: f64,
    },
    /// `Z(ω)` is singular at this frequency (an undamped resonance).
    Singular {
        /// The frequency, Hz.
        frequency_hz: f64,
    },
    /// A band that is not `0 ≤ f1 < f2`, finite (or `f2 = ∞` for the full band).
    Band {
        /// Lower edge, Hz.
        f1_hz: f64,
        /// Upper edge, Hz.
        f2_hz: f64,
    },
    /// The closed form needs waviness 2 (white road velocity).
    NotWhite {
        /// The road's waviness.
        waviness: f64,
    },
    /// The fast closed form needs a chain with the road at its last DOF.
    NotChain,
    /// A parameter vector of the wrong length.
    ParameterCount {
        /// Number of model parameters.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A parameter value outside its range (the message names it).
    Parameter(String),
    /// The full-band integral diverges (e.g. a road damper makes acceleration ∝ road velocity at
    /// high frequency).
    Divergent {
        /// The DOF whose integral diverges.
        dof: String,
    },
}

impl fmt::Display for FreqError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FreqError::EigenNoConvergence => write!(f, "the eigensolver did not converge"),
            FreqError::Defective => write!(f, "the state matrix is defective: no modal form exists"),
            FreqError::Unstable { pole_re, pole_im } => write!(
                f,
                "the model is undamped or unstable: it has a pole at {pole_re:.3e} {pole_im:+.6e}i 1/s (real part >= 0), \
                 so the response is unbounded at {:.6} Hz and spectral RMS values are infinite; add damping (c > 0) to the modes",
                pole_im.abs() / (2.0 * std::f64::consts::PI)
            ),
            FreqError::Singular { frequency_hz } => write!(
                f,
                "the dynamic stiffness is singular at {frequency_hz} Hz (an undamped resonance): H is infinite there"
            ),
            FreqError::Band { f1_hz, f2_hz } => write!(
                f,
                "band {f1_hz},{f2_hz} Hz: must satisfy 0 <= f1 < f2, both finite"
            ),
            FreqError::NotWhite { waviness } => write!(
                f,
                "the closed form needs waviness 2 (white road velocity), got {waviness}"
            ),
            FreqError::NotChain => write!(
                f,
                "the polynomial closed form needs a chain (springs and dampers only between neighbouring DOFs) with the road at the last DOF"
            ),
            FreqError::ParameterCount { expected, got } => write!(
                f,
                "parameter vector has {got} values; the model has {expected} parameters"
            ),
            FreqError::Parameter(m) => write!(f, "{m}"),
            FreqError::Divergent { dof } => write!(
                f,
                "the full-band RMS of DOF {dof} diverges: give a finite band"
            ),
        }
    }
}

impl std::error::Error for FreqError {}
