//! # ride-model: the physical system
//!
//! A general linear lumped-parameter network: degrees of freedom (DOFs) with masses, and springs and
//! dampers between any two DOFs or between a DOF and the road. Every mass, stiffness and damping value
//! is a *named parameter* (`m_h`, `k_tp`, `c_st`, `c_u`, …) that can be read and set by name.
//!
//! ## Conventions
//! - SI units throughout: masses in kg, stiffness in N/m, damping in N·s/m, displacements in m.
//! - DOF order is the order of declaration; every matrix and vector uses it. For the built-in
//!   `paper-8dof` preset that is `h, ut, lt, tp, st, cf, s, u`.
//! - Equations of motion: `M q̈ + C q̇ + K q = b y + b_c ẏ`, where `y` is the road displacement under the
//!   tire. `M` is diagonal, `C` and `K` symmetric; `b` (`b_c`) holds the stiffness (damping) of the
//!   elements that connect a DOF to the road.
//! - State space (see [`StateSpace`]): `x = [q; q̇ − M⁻¹ b_c y]`, so that the realisation is proper even
//!   with a road damper; with `b_c = 0` (the default) this is the textbook `x = [q; q̇]`.
//!
//! ## Principal types
//! - [`Model`]: DOFs, parameters and elements; validation ([`Model::validate`]); assembly
//!   ([`Model::assemble`] gives [`Matrices`], [`Model::state_space`] gives [`StateSpace`]).
//! - [`presets`]: built-in models, among them [`presets::paper_8dof`], the seed paper's chain.
//! - [`response`]: responses beyond acceleration (`rel:s:u`, `force:k_u+c_u`, …) resolved into
//!   the frequency domain's `R(s) = Σ p_d(s) H_d(s) + r(s)` and the state space's output rows;
//!   models may name them ([`Model::named_responses`]).
//! - [`file`](mod@file): the TOML model-file format (`data/paper-8dof.toml` is the preset as a file).
#![deny(missing_docs)]

mod error;
pub mod file;
pub mod geometry;
mod matrix;
mod model;
pub mod presets;
pub mod response;

pub use error::ModelError;
pub use geometry::{Body, Contact, EndTerms, Point};
pub use matrix::Matrix;
pub use model::{
    Dof, Element, ElementKind, InputsStateSpace, Matrices, Model, Node, Parameter, ParameterKind,
    Roles, StateSpace,
};
pub use model::{
    MAX_DAMPING_N_S_M, MAX_DOFS, MAX_MASS_KG, MAX_NAME_LEN, MAX_STIFFNESS_N_M, MIN_MASS_KG, ROAD,
};
pub use response::{
    Coefficients, InputsOutput, NamedResponse, Output, Quantity, Response, ResponseError, Term,
};
