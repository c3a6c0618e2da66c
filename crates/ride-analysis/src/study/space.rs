//! The parameters of a global study and their distributions: a relative spread around the base
//! model's values, or one distribution per parameter (from a TOML file in the CLI).
use std::collections::BTreeMap;

use ride_model::Model;
use ride_study::Distribution;
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result};
use crate::number::show;

/// How the parameters vary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Spread {
    /// Uniform on `[(1 − F)·p, (1 + F)·p]` around each parameter's model value.
    Relative(f64),
    /// A distribution per parameter (every parameter needs one).
    Distributions(BTreeMap<String, Distribution>),
}

/// The parameters of a Sobol or Morris study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpace {
    /// Named parameters of the model, in the study's order.
    pub params: Vec<String>,
    /// Their distributions.
    pub spread: Spread,
}

impl ParameterSpace {
    /// The names and distributions, checked against `base` (every name a parameter, none
    /// repeated, every distribution valid).
    pub fn resolve(&self, base: &Model) -> Result<(Vec<String>, Vec<Distribution>)> {
        let list = self.params.join(",");
        if self.params.is_empty() {
            return Err(AnalysisError::invalid(
                "params",
                format!("{list:?}"),
                "give at least one parameter name",
            ));
        }
        for (i, n) in self.params.iter().enumerate() {
            base.parameter_index(n)
                .map_err(|source| AnalysisError::Model {
                    field: "params",
                    value: list.clone(),
                    source,
                })?;
            if self.params[..i].contains(n) {
                return Err(AnalysisError::invalid(
                    "params",
                    list,
                    format!("{n} is repeated"),
                ));
            }
        }
        let dists = match &self.spread {
            Spread::Relative(f) => self
                .params
                .iter()
                .map(|n| {
                    let v = base.get(n).expect("checked");
                    Distribution::spread(v, *f).map_err(|e| {
                        AnalysisError::invalid("spread", show(*f), format!("{e} (for {n} = {v})"))
                    })
                })
                .collect::<Result<Vec<_>>>()?,
            Spread::Distributions(map) => self
                .params
                .iter()
                .map(|n| {
                    let d = map.get(n).ok_or_else(|| {
                        AnalysisError::missing(
                            "distributions",
                            format!("no table [{n}] for parameter {n}"),
                        )
                    })?;
                    d.validated()
                        .map_err(|e| AnalysisError::missing("distributions", format!("[{n}] {e}")))
                })
                .collect::<Result<Vec<_>>>()?,
        };
        Ok((self.params.clone(), dists))
    }
}
