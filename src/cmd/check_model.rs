//! `ride check-model`: validate a model file (or a preset) and show what ride understood of it.
use std::path::PathBuf;

use clap::Args;
use ride_freq::{ModalForm, LIGHT_DAMPING_RATIO};
use ride_model::{Model, Node, ParameterKind};
use serde_json::{json, Value};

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

fn kind_name(k: ParameterKind) -> &'static str {
    match k {
        ParameterKind::Mass => "mass",
        ParameterKind::Stiffness => "stiffness",
        ParameterKind::Damping => "damping",
    }
}

/// What every parameter connects: its DOF (a mass) or its two ends (an element).
fn connections(model: &Model) -> Vec<Vec<String>> {
    let names = model.dof_names();
    let mut out = vec![Vec::new(); model.parameters().len()];
    for d in model.dofs() {
        out[d.mass] = vec![d.name.clone()];
    }
    for e in model.elements() {
        let other = match e.other {
            Node::Dof(j) => names[j].to_string(),
            Node::Road => ride_model::ROAD.to_string(),
        };
        out[e.parameter] = vec![names[e.dof].to_string(), other];
    }
    out
}

/// The note on a lightly damped mode (damping ratio below [`LIGHT_DAMPING_RATIO`]; `i` indexes
/// the oscillatory modes).
fn lightly_damped_note(i: usize, x: &ride_freq::Mode) -> String {
    let head = format!(
        "mode {} ({:.6} Hz) has damping ratio {:.1e} < {LIGHT_DAMPING_RATIO:.0e} (lightly damped",
        i + 1,
        x.frequency_hz,
        x.damping_ratio
    );
    if -x.eigenvalue.re < f64::MIN_POSITIVE {
        format!(
            "{head}; Re(pole) = {:.1e} 1/s is below the normal range of f64): spectral, gradient, \
             crosscheck and studies refuse results that involve its resonance; give the links that \
             move in this mode some damping",
            x.eigenvalue.re
        )
    } else {
        format!(
            "{head}): its resonance is {:.1e} Hz wide and spectral RMS values near it scale like \
             1/damping; spectral resolves it from the pole or refuses (a band edge inside it, a \
             result beyond the f64 range); band gradients with respect to masses and stiffnesses \
             are refused below damping ratios of about 1e-9 (--band full is exact)",
            -x.eigenvalue.re / std::f64::consts::PI
        )
    }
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
    let source = match &margs.model {
        Some(p) => format!("file {}", p.display()),
        None => format!("preset {}", margs.preset),
    };
    let names = model.dof_names();
    let roles = model.roles();
    let role = |r: Option<usize>| r.map(|i| names[i].to_string());
    let seat = roles.seat_surface.is_some() && roles.seat_base.is_some();
    let stht = roles.head.is_some() && roles.seat_surface.is_some();
    let chain = model.assemble().is_tridiagonal();
    let mut warnings: Vec<String> = Vec::new();
    let modes = match ModalForm::new(&model).and_then(|m| Ok((m.modes(&model)?, m.is_stable()))) {
        Ok(m) => Some(m),
        Err(e) => {
            warnings.push(format!("modes could not be computed: {e}"));
            None
        }
    };
    if let Some((m, false)) = &modes {
        let f: Vec<String> = m
            .oscillatory
            .iter()
            .filter(|x| x.damping_ratio <= 0.0)
            .map(|x| format!("{:.6} Hz", x.frequency_hz))
            .collect();
        warnings.push(format!(
            "undamped or unstable mode(s) at {}: the response to a stationary road is unbounded, so \
             spectral, gradient, crosscheck and studies refuse this model; frf (direct) off the \
             natural frequencies and simulate work",
            if f.is_empty() {
                "a real pole >= 0".to_string()
            } else {
                f.join(", ")
            }
        ));
    }
    if let Some((m, true)) = &modes {
        for (i, x) in m.lightly_damped(LIGHT_DAMPING_RATIO) {
            warnings.push(lightly_damped_note(i, x));
        }
    }
    if !chain {
        warnings.push(
            "not a chain (an element joins DOFs that are not neighbours in declaration order): the \
             fast closed form (--band full gradients, chain evaluator) is not available; other \
             routes are"
                .to_string(),
        );
    }
    if !seat {
        warnings.push(
            "no seat_surface and seat_base roles: SEAT and SEAT% are omitted from every output"
                .to_string(),
        );
    }
    if !stht {
        warnings
            .push("no head and seat_surface roles: STHT is omitted from every output".to_string());
    }
    let conn = connections(&model);
    match args.format {
        Format::Json => {
            let dofs: Vec<Value> = model
                .dofs()
                .iter()
                .map(|d| {
                    json!({"name": d.name, "description": d.description,
                           "mass_parameter": model.parameters()[d.mass].name})
                })
                .collect();
            let params: Vec<Value> = model
                .parameters()
                .iter()
                .zip(&conn)
                .map(|(p, c)| {
                    json!({"name": p.name, "kind": kind_name(p.kind), "value": p.value,
                           "unit": p.kind.unit(), "connects": c})
                })
                .collect();
            let (mode_list, real, undamped, stable) = match &modes {
                Some((m, stable)) => (
                    m.oscillatory
                        .iter()
                        .map(|x| {
                            json!({"frequency_hz": x.frequency_hz,
                                   "damped_frequency_hz": x.damped_frequency_hz,
                                   "damping_ratio": x.damping_ratio})
                        })
                        .collect::<Vec<Value>>(),
                    json!(m.real_poles_per_s),
                    json!(m.undamped_hz),
                    json!(stable),
                ),
                None => (Vec::new(), Value::Null, Value::Null, Value::Null),
            };
            print_json(&json!({
                "model": model.name(),
                "description": model.description(),
                "source": source,
                "valid": true,
                "dofs": dofs,
                "parameters": params,
                "roles": {"head": role(roles.head), "seat_surface": role(roles.seat_surface),
                          "seat_base": role(roles.seat_base)},
                "metrics": {"seat": seat, "stht": stht},
                "chain": chain,
                "modes": mode_list,
                "real_poles_per_s": real,
                "undamped_natural_frequencies_hz": undamped,
                "stable": stable,
                "warnings": warnings,
            }))
        }
        Format::Table => {
            use std::fmt::Write as _;
            let mut t = String::new();
            let _ = writeln!(
                t,
                "model {} ({source}): valid; {} DOFs, {} parameters",
                model.name(),
                model.len(),
                model.parameters().len()
            );
            if !model.description().is_empty() {
                let _ = writeln!(t, "  {}", model.description());
            }
            let _ = writeln!(t, "\nDOFs (the order of every output):");
            let _ = writeln!(t, "{:>4}  {:<10} {:<10} description", "#", "name", "mass");
            for (i, d) in model.dofs().iter().enumerate() {
                let _ = writeln!(
                    t,
                    "{:>4}  {:<10} {:<10} {}",
                    i + 1,
                    d.name,
                    model.parameters()[d.mass].name,
                    d.description
                );
            }
            let _ = writeln!(t, "\nparameters:");
            let _ = writeln!(
                t,
                "{:<10} {:<10} {:>14} {:<6} connects",
                "name", "kind", "value", "unit"
            );
            for (p, c) in model.parameters().iter().zip(&conn) {
                let _ = writeln!(
                    t,
                    "{:<10} {:<10} {:>14} {:<6} {}",
                    p.name,
                    kind_name(p.kind),
                    p.value,
                    p.kind.unit(),
                    c.join(" - ")
                );
            }
            let show = |r: Option<String>| r.unwrap_or_else(|| "none".into());
            let _ = writeln!(
                t,
                "\nroles: head {}, seat surface {}, seat base {} (SEAT {}, STHT {})",
                show(role(roles.head)),
                show(role(roles.seat_surface)),
                show(role(roles.seat_base)),
                if seat { "defined" } else { "omitted" },
                if stht { "defined" } else { "omitted" }
            );
            if let Some((m, _)) = &modes {
                let _ = writeln!(t, "\nmodes:");
                let _ = writeln!(
                    t,
                    "{:>4} {:>12} {:>12} {:>10}",
                    "mode", "f_n [Hz]", "f_d [Hz]", "zeta"
                );
                for (i, x) in m.oscillatory.iter().enumerate() {
                    // A damping ratio that five decimals would show as 0 is shown in exponent form.
                    let zeta = if x.damping_ratio < 1e-4 {
                        format!("{:>10.2e}", x.damping_ratio)
                    } else {
                        format!("{:>10.5}", x.damping_ratio)
                    };
                    let _ = writeln!(
                        t,
                        "{:>4} {:>12.5} {:>12.5} {zeta}",
                        i + 1,
                        x.frequency_hz,
                        x.damped_frequency_hz,
                    );
                }
                if !m.real_poles_per_s.is_empty() {
                    let real: Vec<String> = m
                        .real_poles_per_s
                        .iter()
                        .map(|p| format!("{p:.4}"))
                        .collect();
                    let _ = writeln!(t, "real (overdamped) poles [1/s]: {}", real.join(", "));
                }
            }
            for w in &warnings {
                let _ = writeln!(t, "note: {w}");
            }
            print_text(&t)
        }
    }
}
