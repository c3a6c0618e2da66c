//! The checks the fuzz targets run, in a file of their own (`checks.rs`) so that the stable test
//! `tests/parsers.rs` of the main workspace runs exactly the same code on proptest inputs.
#[path = "checks.rs"]
pub mod checks;
