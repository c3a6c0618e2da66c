//! One module per subcommand.
pub mod bench;
pub mod frf;
pub mod modes;
pub mod spectral;
