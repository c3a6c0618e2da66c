//! `ride check-model`: validate a model file (or a preset) and show what ride understood of it.
use std::path::PathBuf;

use clap::Args;
use ride_analysis::check;

use crate::common::{print_json, print_text, CliError, CliResult, Format, ModelArgs};

#[derive(Args, Debug)]
pub struct CheckModelArgs {
    /// The model file to check (TOML, see docs/model-file.md); or use --model/--preset
    #[arg(value_name = "FILE")]
    pub file: Option<PathBuf>,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

pub fn run(args: &CheckModelArgs) -> CliResult {
    let mut margs = args.model.clone();
    if let Some(f) = &args.file {
        if let Some(m) = &margs.model {
            return Err(CliError::input(format!(
                "FILE {}: give the model once, as FILE or as --model {}, not both",
                f.display(),
                m.display()
            )));
        }
        margs.model = Some(f.clone());
    }
    let model = margs.load()?;
    let report = check::run(&model, &check::source_text(&margs.spec()?));
    match args.format {
        Format::Json => print_json(&serde_json::to_value(&report).expect("plain JSON")),
        Format::Table => print_text(&report.table()),
    }
}
