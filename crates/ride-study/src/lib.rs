//! # ride-study: sensitivity studies
//!
//! Generic over the model: every study takes a closure `f(x) -> Result<Vec<f64>, E>` from a parameter
//! vector (in the study's parameter order, physical units) to a vector of named output metrics, so
//! the same machinery serves the frequency domain (`ride spectral`) and the time domain
//! (`ride simulate`).
//!
//! - [`oat`]: the seed paper's one-at-a-time sweeps, linear and quadratic trend fits with R², and the
//!   paper's summaries (min, max, range, range/median).
//! - [`sobol`]: variance-based global indices. Saltelli's design on an Owen-scrambled Sobol sequence
//!   (`sobol_burley`), Saltelli-2010 first-order (on centred outputs) and Jansen total-effect
//!   estimators, bootstrap confidence intervals; the design can be split into shards and merged,
//!   and partials read from files are validated before use. Errors are typed ([`StudyError`]).
//! - [`morris`]: elementary effects on a p-level grid, μ* and σ.
//! - [`dist`]: parameter distributions (uniform, normal, lognormal) by their quantile functions.
//!
//! ## Determinism
//! Designs are functions of (seed, sample index); evaluations run in parallel (rayon) but are
//! collected in design order, and every sum of the estimators runs in an order fixed by the data
//! (not by the threads), so a result is bit-identical for a seed whatever the thread count, and a
//! sharded study merged equals the single run.
#![deny(missing_docs)]

pub mod dist;
pub mod morris;
pub mod oat;
pub mod sobol;

pub use dist::{Distribution, DistributionError};
pub use sobol::StudyError;
