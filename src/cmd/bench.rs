//! `ride bench`: throughput of the numerical kernels (see `ride_analysis::bench`).
use clap::Args;

use crate::common::{print_text, CliResult, ModelArgs};

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Fewer repeats and sizes (a quick smoke run)
    #[arg(long)]
    pub quick: bool,
}

pub fn run(args: &BenchArgs) -> CliResult {
    let model = args.model.load()?;
    ride_analysis::bench::run(&model, args.quick, |line| print_text(&format!("{line}\n")))
}
