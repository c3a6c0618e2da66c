//! The TOML model-file format.
//!
//! ```toml
//! name = "quarter-car"
//! description = "2-DOF quarter car"
//!
//! [[dof]]
//! name = "s"                 # unique short name
//! description = "sprung mass"
//! mass_kg = 270.0            # the mass parameter is called m_<name> unless mass_name is given
//!
//! [[dof]]
//! name = "u"
//! mass_kg = 27.0
//!
//! [[spring]]
//! name = "k_s"               # parameter name, unique
//! between = ["s", "u"]       # two DOFs, or a DOF and "road"
//! stiffness_n_m = 20000.0
//!
//! [[spring]]
//! name = "k_u"
//! between = ["u", "road"]
//! stiffness_n_m = 160000.0
//!
//! [[damper]]
//! name = "c_s"
//! between = ["s", "u"]
//! damping_n_s_m = 2000.0
//!
//! [roles]                    # optional: DOFs used by SEAT and STHT (default h, st, cf if present)
//! # head = "h"
//! ```
//!
//! Parameters are ordered: masses in DOF order, then springs, then dampers, each in file order.
//! Unknown keys are refused.
use serde::Deserialize;
use std::fmt;

use crate::{Model, ModelError};

/// Why a model file could not be used.
#[derive(Debug, Clone, PartialEq)]
pub enum FileError {
    /// The text is not valid TOML or does not follow the schema (the message gives line and column).
    Syntax(String),
    /// The file parses but the model it describes is invalid.
    Model(ModelError),
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileError::Syntax(m) => write!(f, "{}", m.trim_end()),
            FileError::Model(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for FileError {}

impl From<ModelError> for FileError {
    fn from(e: ModelError) -> Self {
        FileError::Model(e)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileModel {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    dof: Vec<FileDof>,
    #[serde(default)]
    spring: Vec<FileSpring>,
    #[serde(default)]
    damper: Vec<FileDamper>,
    #[serde(default)]
    roles: FileRoles,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDof {
    name: String,
    #[serde(default)]
    description: String,
    mass_kg: f64,
    mass_name: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSpring {
    name: String,
    between: [String; 2],
    stiffness_n_m: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDamper {
    name: String,
    between: [String; 2],
    damping_n_s_m: f64,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FileRoles {
    head: Option<String>,
    seat_surface: Option<String>,
    seat_base: Option<String>,
}

/// Parses and validates a model file's text.
pub fn from_toml_str(text: &str) -> Result<Model, FileError> {
    let f: FileModel = toml::from_str(text).map_err(|e| FileError::Syntax(e.to_string()))?;
    let mut b = Model::builder(&f.name).description(&f.description);
    for d in &f.dof {
        let mass_name = d.mass_name.clone().unwrap_or(format!("m_{}", d.name));
        b = b.dof(&d.name, &d.description, &mass_name, d.mass_kg);
    }
    for s in &f.spring {
        b = b.spring(&s.name, &s.between[0], &s.between[1], s.stiffness_n_m);
    }
    for d in &f.damper {
        b = b.damper(&d.name, &d.between[0], &d.between[1], d.damping_n_s_m);
    }
    b = b.roles(
        f.roles.head.as_deref(),
        f.roles.seat_surface.as_deref(),
        f.roles.seat_base.as_deref(),
    );
    Ok(b.build()?)
}
