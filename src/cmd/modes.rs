//! `ride modes`.
use clap::Args;

use crate::common::{print_json, print_text, CliResult, Format, ModelArgs};

#[derive(Args, Debug)]
pub struct ModesArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

pub fn run(args: &ModesArgs) -> CliResult {
    let model = args.model.load()?;
    let report = ride_analysis::modes::run(&model)?;
    match args.format {
        Format::Json => print_json(&serde_json::to_value(&report).expect("plain JSON")),
        Format::Table => print_text(&report.table(&model.dof_names())),
    }
}
