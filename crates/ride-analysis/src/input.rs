//! Where a model comes from ([`ModelSpec`]: a preset, a file or TOML text, and parameter
//! overrides), bounded reading of input files, and the one stability check every spectral
//! analysis makes ([`require_stable`]).
use std::io::Read;
use std::path::{Path, PathBuf};

use ride_freq::ModalForm;
use ride_model::{file, presets, Model, Node};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::error::{AnalysisError, Result};
use crate::number::show;

/// Where the model comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelSource {
    /// A built-in model ([`presets::NAMES`]).
    Preset(String),
    /// A model file (TOML, `docs/model-file.md`).
    File(PathBuf),
    /// Model-file text; `origin` names it in messages.
    Toml {
        /// The TOML text.
        text: String,
        /// What to call it in messages (a path, `<string>`).
        origin: String,
    },
}

impl Default for ModelSource {
    fn default() -> Self {
        ModelSource::Preset("paper-8dof".into())
    }
}

/// A model and the parameter values that override its own, applied in order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Where the model comes from.
    #[serde(default)]
    pub source: ModelSource,
    /// `(name, value)` overrides of named parameters.
    #[serde(default)]
    pub set: Vec<(String, f64)>,
}

impl ModelSpec {
    /// A preset by name.
    pub fn preset(name: &str) -> Self {
        ModelSpec {
            source: ModelSource::Preset(name.to_string()),
            set: Vec::new(),
        }
    }

    /// Loads the model and applies every override; nothing is changed on error.
    pub fn load(&self) -> Result<Model> {
        let mut model = match &self.source {
            ModelSource::Preset(name) => presets::by_name(name).ok_or_else(|| {
                AnalysisError::invalid(
                    "preset",
                    name.clone(),
                    format!("unknown preset; allowed: {}", presets::NAMES.join(", ")),
                )
            })?,
            ModelSource::File(path) => {
                let text = read_text("model", path, file::MAX_FILE_BYTES, "model file")?;
                parse_toml(&text, &crate::sanitize(&path.display().to_string()))?
            }
            ModelSource::Toml { text, origin } => parse_toml(text, origin)?,
        };
        apply_overrides(&mut model, &self.set)?;
        Ok(model)
    }
}

/// Sets every `(name, value)` of `set` on `model`, in order (the first refusal names the
/// assignment as `set <name>=<value>`; the ones before it stay applied, so work on a copy to keep
/// the model unchanged).
pub fn apply_overrides(model: &mut Model, set: &[(String, f64)]) -> Result<()> {
    for (name, value) in set {
        model
            .set(name.trim(), *value)
            .map_err(|source| AnalysisError::Model {
                field: "set",
                value: format!("{name}={}", show(*value)),
                source,
            })?;
    }
    Ok(())
}

fn parse_toml(text: &str, origin: &str) -> Result<Model> {
    file::from_toml_str(text).map_err(|source| AnalysisError::ModelFile {
        field: "model",
        value: origin.to_string(),
        source: Box::new(source),
    })
}

/// Reads a whole input file given to `field`, at most `limit` bytes: any file type (a FIFO or
/// `/dev/zero` too) is read only up to the limit and then refused, so an endless input cannot
/// exhaust memory. Every failure is bad input: missing, unreadable, a directory, too long, not
/// UTF-8.
pub fn read_text(field: &'static str, path: &Path, limit: usize, what: &str) -> Result<String> {
    let shown = crate::sanitize(&path.display().to_string());
    let bad = |rule: String| AnalysisError::invalid(field, shown.clone(), rule);
    let file = std::fs::File::open(path).map_err(|e| bad(format!("cannot read the file: {e}")))?;
    if file.metadata().map(|m| m.is_dir()).unwrap_or(false) {
        return Err(bad(format!("is a directory; give a {what}")));
    }
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| bad(format!("cannot read the file: {e}")))?;
    if bytes.len() > limit {
        return Err(bad(format!(
            "more than {limit} bytes; a {what} may have at most {limit}"
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        bad(format!(
            "not UTF-8 text (byte {}); give a {what}",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Refuses a model whose response to a stationary road is unbounded (a pole on or right of the
/// imaginary axis: an undamped mode), before a spectral computation would produce infinities;
/// returns the modal form it computed, for reuse.
pub fn require_stable(model: &Model) -> Result<ModalForm> {
    let modal = ModalForm::new(model).map_err(|e| modal_failed(model, e))?;
    refuse_unstable(model, modal.poles())?;
    Ok(modal)
}

/// [`require_stable`]'s verdict and refusal, from the same poles without the rest of the modal
/// form (the residues' deflation plans), for an analysis that needs only the verdict.
pub fn check_stable(model: &Model) -> Result<()> {
    let poles = ModalForm::poles_of(model).map_err(|e| modal_failed(model, e))?;
    refuse_unstable(model, &poles)
}

fn modal_failed(model: &Model, e: ride_freq::FreqError) -> AnalysisError {
    AnalysisError::failed(format!("model {}: {e}", crate::sanitize(model.name())))
}

fn refuse_unstable(model: &Model, poles: &[num_complex::Complex64]) -> Result<()> {
    if ride_freq::modal::all_stable(poles) {
        return Ok(());
    }
    let p = ride_freq::modal::least_damped(poles);
    Err(AnalysisError::Unstable {
        model: model.name().to_string(),
        pole_re: p.re,
        pole_im: p.im,
    })
}

/// A digest of everything that defines a model's behaviour (DOFs, parameters with their values,
/// elements, roles): equal for equal models whatever file or preset they came from.
pub fn model_digest(model: &Model) -> String {
    let mut h = Sha256::new();
    let mut put = |s: &str| {
        h.update((s.len() as u64).to_le_bytes());
        h.update(s.as_bytes());
    };
    for d in model.dofs() {
        put(&d.name);
    }
    for p in model.parameters() {
        put(&p.name);
        put(&format!("{:?}", p.kind));
        put(&format!("{:e}", p.value));
    }
    for e in model.elements() {
        // The form of a plain network's element is the one digests had before rigid bodies (so
        // that shards written then still merge); other elements add their ends, points and contacts.
        match e.dof_and_other() {
            Some((dof, other @ (Node::Dof(_) | Node::Road(0)))) => {
                let other = match other {
                    Node::Dof(j) => format!("Dof({j})"),
                    _ => "Road".to_string(),
                };
                put(&format!(
                    "Element {{ kind: {:?}, parameter: {}, dof: {dof}, other: {other} }}",
                    e.kind, e.parameter
                ));
            }
            _ => put(&format!("{e:?}")),
        }
    }
    for b in model.bodies() {
        put(&format!("{b:?}"));
    }
    if !model.bodies().is_empty() || model.contacts().len() > 1 {
        for p in model.points() {
            put(&format!("{p:?}"));
        }
        for c in model.contacts() {
            put(&format!("{c:?}"));
        }
    }
    put(&format!("{:?}", model.roles()));
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// Refuses a model with several road contacts for an analysis (`what`) that has one road input:
/// its cross-spectra, delays and per-contact profiles are not that analysis's.
pub fn single_input(model: &Model, what: &str) -> Result<()> {
    let contacts = model.contacts().len();
    if contacts > 1 {
        return Err(AnalysisError::invalid(
            "model_spec",
            crate::sanitize(model.name()),
            format!(
                "the model has {contacts} road contacts; {what} takes a model with one road input"
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The poles-only check gives the modal form's verdict and refusal: every preset, and
    /// models with their dampers at zero (undamped modes on the imaginary axis, within rounding).
    #[test]
    fn check_stable_is_require_stable_without_the_modal_form() {
        let mut models: Vec<Model> = presets::NAMES
            .iter()
            .map(|n| presets::by_name(n).unwrap())
            .collect();
        for name in ["quarter-car", "paper-8dof"] {
            let mut m = presets::by_name(name).unwrap();
            let dampers: Vec<String> = m
                .parameters()
                .iter()
                .filter(|p| p.kind == ride_model::ParameterKind::Damping)
                .map(|p| p.name.clone())
                .collect();
            for d in &dampers {
                m.set(d, 0.0).unwrap();
            }
            models.push(m);
        }
        let mut qc = presets::by_name("quarter-car").unwrap();
        qc.set("c_s", 0.0).unwrap();
        models.push(qc);
        let mut refused = 0;
        for m in &models {
            let full = require_stable(m).map(|_| ());
            refused += usize::from(full.is_err());
            assert_eq!(check_stable(m), full, "{}", m.name());
        }
        assert_eq!(refused, 3, "the three undamped models");
    }
}
