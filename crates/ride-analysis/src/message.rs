//! Text that names config fields: [`Phrase`] (literal text and field keys, each key shown by the
//! front end in its own vocabulary) and [`Warning`] (something a user should know about a result
//! that was still computed).
//!
//! A rule such as "must be less than `duration_s` 5 s" mentions a second field inside its text;
//! the CLI shows it as "must be less than --duration 5 s", the Python package as
//! "must be less than duration_s 5 s". A [`Phrase`] keeps the keys apart from the text so that
//! both can be rendered from one value.
use std::fmt;

use serde::{Serialize, Serializer};

use crate::error::Namer;

#[derive(Debug, Clone, PartialEq)]
enum Piece {
    Text(String),
    Field(&'static str),
}

/// Literal text interleaved with config keys (`"gives 2e14 samples at "`, `fs_hz`, `" 200"`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Phrase(Vec<Piece>);

impl Phrase {
    /// A phrase that starts with `text`.
    pub fn text(text: impl Into<String>) -> Self {
        Phrase(vec![Piece::Text(text.into())])
    }

    /// A phrase that starts with the field `key`.
    pub fn field(key: &'static str) -> Self {
        Phrase(vec![Piece::Field(key)])
    }

    /// Appends literal text.
    pub fn then(mut self, text: impl Into<String>) -> Self {
        self.0.push(Piece::Text(text.into()));
        self
    }

    /// Appends the field `key`.
    pub fn and(mut self, key: &'static str) -> Self {
        self.0.push(Piece::Field(key));
        self
    }

    /// Appends every piece of `other`.
    pub fn extend(&mut self, other: Phrase) {
        self.0.extend(other.0);
    }

    /// `self` followed by every piece of `other`.
    pub fn append(mut self, other: Phrase) -> Self {
        self.extend(other);
        self
    }

    /// The text with every field shown by `name`.
    pub fn render(&self, name: Namer<'_>) -> String {
        self.0
            .iter()
            .map(|p| match p {
                Piece::Text(t) => t.clone(),
                Piece::Field(k) => name(k),
            })
            .collect()
    }

    /// The config keys the phrase mentions, in order.
    pub fn fields(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.0.iter().filter_map(|p| match p {
            Piece::Field(k) => Some(*k),
            Piece::Text(_) => None,
        })
    }
}

impl fmt::Display for Phrase {
    /// The phrase with the fields named by their config keys.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(&|k| k.to_string()))
    }
}

/// Something a user should know about a result that was still computed (a record that dilutes
/// its metrics, a sampling rate that does not resolve the model). Serialised as its text with the
/// fields named by their config keys; a front end renders it with [`Warning::message`].
#[derive(Debug, Clone, PartialEq)]
pub struct Warning(pub Phrase);

impl Warning {
    /// The warning with every field shown by `name`.
    pub fn message(&self, name: Namer<'_>) -> String {
        self.0.render(name)
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl Serialize for Warning {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

/// A number as a JSON document writes it (`30.0`, `0.5`, `1e-7`): how reports quote their own
/// values in messages.
pub fn json_number(v: f64) -> String {
    serde_json::Value::from(v).to_string()
}
