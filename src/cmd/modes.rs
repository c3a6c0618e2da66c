//! `ride modes`.
use clap::Args;
use ride_freq::response::phase_deg;
use ride_freq::ModalForm;
use serde_json::{json, Map, Value};

use crate::common::{print_json, CliError, CliResult, Format, ModelArgs};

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
    let modal = ModalForm::new(&model).map_err(|e| CliError::failure(e.to_string()))?;
    let modes = modal
        .modes(&model)
        .map_err(|e| CliError::failure(e.to_string()))?;
    let names = model.dof_names();
    match args.format {
        Format::Json => {
            let list: Vec<Value> = modes
                .oscillatory
                .iter()
                .map(|m| {
                    let mut shape = Map::new();
                    for (d, c) in m.shape.iter().enumerate() {
                        shape.insert(
                            names[d].to_string(),
                            json!({"magnitude": c.norm(), "phase_deg": phase_deg(*c)}),
                        );
                    }
                    json!({
                        "frequency_hz": m.frequency_hz,
                        "damped_frequency_hz": m.damped_frequency_hz,
                        "damping_ratio": m.damping_ratio,
                        "eigenvalue_re_per_s": m.eigenvalue.re,
                        "eigenvalue_im_per_s": m.eigenvalue.im,
                        "dominant_dof": names[m.shape.iter().position(|c| (c.norm() - 1.0).abs() < 1e-12).unwrap_or(0)],
                        "shape": shape,
                    })
                })
                .collect();
            print_json(&json!({
                "model": model.name(),
                "modes": list,
                "real_poles_per_s": modes.real_poles_per_s,
                "undamped_natural_frequencies_hz": modes.undamped_hz,
                "stable": modal.is_stable(),
            }))?;
        }
        Format::Table => {
            crate::outln!("model {} ({} DOFs)", model.name(), model.len());
            crate::out!(
                "{:>4} {:>12} {:>12} {:>9}  ",
                "mode",
                "f_n [Hz]",
                "f_d [Hz]",
                "zeta"
            );
            for n in &names {
                crate::out!("{n:>7}");
            }
            crate::outln!("   (|shape|, largest = 1)");
            for (i, m) in modes.oscillatory.iter().enumerate() {
                crate::out!(
                    "{:>4} {:>12.5} {:>12.5} {:>9.5}  ",
                    i + 1,
                    m.frequency_hz,
                    m.damped_frequency_hz,
                    m.damping_ratio
                );
                for c in &m.shape {
                    crate::out!("{:>7.3}", c.norm());
                }
                crate::outln!();
            }
            let real: Vec<String> = modes
                .real_poles_per_s
                .iter()
                .map(|p| format!("{p:.4}"))
                .collect();
            crate::outln!("real (overdamped) poles [1/s]: {}", real.join(", "));
            let und: Vec<String> = modes
                .undamped_hz
                .iter()
                .map(|f| format!("{f:.5}"))
                .collect();
            crate::outln!("undamped natural frequencies [Hz]: {}", und.join(", "));
        }
    }
    Ok(())
}
