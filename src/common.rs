//! What every command shares: model flags, errors with exit codes, output formats, safe file writes.
use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use ride_model::{file, presets, Model};

/// A user-facing failure: the message (first line names the flag or field, the value and what is
/// allowed) and the exit status.
#[derive(Debug)]
pub struct CliError {
    pub message: String,
    pub code: u8,
}

impl CliError {
    /// Bad input: exit status 2.
    pub fn input(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            code: 2,
        }
    }

    /// A failure while doing valid work (I/O, numerics): exit status 1.
    pub fn failure(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            code: 1,
        }
    }
}

pub type CliResult<T = ()> = Result<T, CliError>;

/// The model flags every command takes.
#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Model file (TOML, see docs/model-file.md); replaces --preset
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Built-in model: paper-8dof, quarter-car
    #[arg(long, value_name = "NAME", default_value = "paper-8dof")]
    pub preset: String,
    /// Override a named parameter, e.g. --set m_h=6.0 (repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

impl ModelArgs {
    /// Loads the model and applies every `--set`.
    pub fn load(&self) -> CliResult<Model> {
        let mut model = match &self.model {
            Some(path) => {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    CliError::input(format!(
                        "--model {}: cannot read the file: {e}",
                        path.display()
                    ))
                })?;
                file::from_toml_str(&text)
                    .map_err(|e| CliError::input(format!("--model {}: {e}", path.display())))?
            }
            None => presets::by_name(&self.preset).ok_or_else(|| {
                CliError::input(format!(
                    "--preset {}: unknown preset; allowed: {}",
                    self.preset,
                    presets::NAMES.join(", ")
                ))
            })?,
        };
        for assignment in &self.set {
            let (name, value) = assignment.split_once('=').ok_or_else(|| {
                CliError::input(format!(
                    "--set {assignment}: expected NAME=VALUE, e.g. --set m_h=6.0"
                ))
            })?;
            let value: f64 = value.trim().parse().map_err(|_| {
                CliError::input(format!(
                    "--set {assignment}: value {value:?} is not a number"
                ))
            })?;
            model
                .set(name.trim(), value)
                .map_err(|e| CliError::input(format!("--set {assignment}: {e}")))?;
        }
        Ok(model)
    }
}

/// Output format of summaries.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Format {
    /// Human-readable table.
    #[default]
    Table,
    /// JSON object.
    Json,
}

/// Parses a positive finite number given to `flag`.
pub fn positive(flag: &str, value: f64, unit: &str) -> CliResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CliError::input(format!(
            "{flag} {value}: must be a finite number > 0 {unit}"
        )))
    }
}

/// Parses a comma-separated list of finite numbers given to `flag`.
pub fn number_list(flag: &str, text: &str) -> CliResult<Vec<f64>> {
    text.split(',')
        .map(|t| {
            let v: f64 = t.trim().parse().map_err(|_| {
                CliError::input(format!(
                    "{flag} {text}: {:?} is not a number; expected comma-separated numbers",
                    t.trim()
                ))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(CliError::input(format!("{flag} {text}: {v} is not finite")))
            }
        })
        .collect()
}

/// Writes `contents` to `path` through a temporary file in the same directory and a rename, so that
/// a reader never sees a half-written file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> CliResult {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().ok_or_else(|| {
        CliError::input(format!("output path {}: not a file name", path.display()))
    })?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        CliError::failure(format!("cannot write {}: {e}", path.display()))
    })
}

/// Checks that every number about to be written is finite (no NaN or infinity ever reaches a file).
pub fn ensure_finite(what: &str, values: impl IntoIterator<Item = f64>) -> CliResult {
    if values.into_iter().all(f64::is_finite) {
        Ok(())
    } else {
        Err(CliError::failure(format!(
            "{what}: the computation produced a non-finite value; nothing was written"
        )))
    }
}

/// A JSON number, or null for a missing optional metric.
pub fn json_opt(v: Option<f64>) -> serde_json::Value {
    v.map(serde_json::Value::from)
        .unwrap_or(serde_json::Value::Null)
}

/// Prints JSON to stdout.
pub fn print_json(v: &serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(v).expect("JSON of plain values")
    );
}
