//! Measured road profiles from CSV, resampled at the speed by linear interpolation.
//!
//! Format: a header `distance_m,height_m` (or `distance_m,height_mm`, converted to metres), then one
//! `distance,height` row per point, distances strictly increasing. Blank lines and lines starting
//! with `#` are skipped. Between points the road is linear; before the first point it holds the
//! first height, after the last point the last height. The tire meets the first point at the
//! passage's delay.
use std::fmt;

/// What is wrong with a profile file.
#[derive(Debug, Clone, PartialEq)]
pub enum ProfileErrorKind {
    /// The header is not `distance_m,height_m` or `distance_m,height_mm`.
    Header {
        /// The header found.
        found: String,
    },
    /// A row without exactly two fields.
    FieldCount {
        /// The number of fields found.
        found: usize,
    },
    /// A field that is not a finite number.
    NotANumber {
        /// The field's text.
        text: String,
    },
    /// A distance not greater than the previous one.
    NotIncreasing {
        /// This distance, m.
        distance_m: f64,
        /// The previous distance, m.
        previous_m: f64,
    },
    /// Fewer than two points.
    TooFewPoints {
        /// Points found.
        found: usize,
    },
}

/// A profile error with its place: source name, 1-based line and 1-based column (field) number.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileError {
    /// The file name (or another description of the source).
    pub source: String,
    /// 1-based line number (0 when the error is about the whole file).
    pub line: usize,
    /// 1-based column (field) number (0 when the error is about the whole line or file).
    pub column: usize,
    /// What is wrong.
    pub kind: ProfileErrorKind,
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source)?;
        if self.line > 0 {
            write!(f, ": line {}", self.line)?;
        }
        if self.column > 0 {
            let name = ["distance", "height"].get(self.column - 1).unwrap_or(&"");
            write!(f, ", column {} ({name})", self.column)?;
        }
        match &self.kind {
            ProfileErrorKind::Header { found } => write!(
                f,
                ": header {found:?}; expected distance_m,height_m or distance_m,height_mm"
            ),
            ProfileErrorKind::FieldCount { found } => {
                write!(f, ": {found} fields; expected 2 (distance,height)")
            }
            ProfileErrorKind::NotANumber { text } => {
                write!(f, ": {text:?} is not a finite number")
            }
            ProfileErrorKind::NotIncreasing {
                distance_m,
                previous_m,
            } => write!(
                f,
                ": distance {distance_m} m is not greater than the previous {previous_m} m; \
                 distances must increase strictly"
            ),
            ProfileErrorKind::TooFewPoints { found } => {
                write!(f, ": {found} points; a profile needs at least 2")
            }
        }
    }
}

impl std::error::Error for ProfileError {}

/// A measured profile: heights (m) at strictly increasing distances (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    distance_m: Vec<f64>,
    height_m: Vec<f64>,
}

impl Profile {
    /// A profile from points; `source` names it in errors.
    pub fn new(
        distance_m: Vec<f64>,
        height_m: Vec<f64>,
        source: &str,
    ) -> Result<Self, ProfileError> {
        let err = |line, column, kind| ProfileError {
            source: source.to_string(),
            line,
            column,
            kind,
        };
        if distance_m.len() < 2 || distance_m.len() != height_m.len() {
            return Err(err(
                0,
                0,
                ProfileErrorKind::TooFewPoints {
                    found: distance_m.len().min(height_m.len()),
                },
            ));
        }
        for (i, v) in distance_m.iter().chain(&height_m).enumerate() {
            if !v.is_finite() {
                return Err(err(
                    0,
                    if i < distance_m.len() { 1 } else { 2 },
                    ProfileErrorKind::NotANumber {
                        text: v.to_string(),
                    },
                ));
            }
        }
        for w in distance_m.windows(2) {
            if w[1] <= w[0] {
                return Err(err(
                    0,
                    1,
                    ProfileErrorKind::NotIncreasing {
                        distance_m: w[1],
                        previous_m: w[0],
                    },
                ));
            }
        }
        Ok(Profile {
            distance_m,
            height_m,
        })
    }

    /// Parses the CSV text (see the module documentation); `source` names it in errors.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self, ProfileError> {
        let err = |line, column, kind| ProfileError {
            source: source.to_string(),
            line,
            column,
            kind,
        };
        let mut scale = None;
        let mut distance = Vec::new();
        let mut height = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let trimmed = raw.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = trimmed.split(',').map(str::trim).collect();
            let Some(scale) = scale else {
                scale = match fields[..] {
                    ["distance_m", "height_m"] => Some(1.0),
                    ["distance_m", "height_mm"] => Some(1e-3),
                    _ => {
                        return Err(err(
                            line,
                            0,
                            ProfileErrorKind::Header {
                                found: trimmed.to_string(),
                            },
                        ))
                    }
                };
                continue;
            };
            if fields.len() != 2 {
                return Err(err(
                    line,
                    0,
                    ProfileErrorKind::FieldCount {
                        found: fields.len(),
                    },
                ));
            }
            let mut values = [0.0; 2];
            for (c, text) in fields.iter().enumerate() {
                values[c] = text
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            line,
                            c + 1,
                            ProfileErrorKind::NotANumber {
                                text: text.to_string(),
                            },
                        )
                    })?;
            }
            if let Some(&previous) = distance.last() {
                if values[0] <= previous {
                    return Err(err(
                        line,
                        1,
                        ProfileErrorKind::NotIncreasing {
                            distance_m: values[0],
                            previous_m: previous,
                        },
                    ));
                }
            }
            distance.push(values[0]);
            height.push(values[1] * scale);
        }
        if scale.is_none() {
            return Err(err(
                0,
                0,
                ProfileErrorKind::Header {
                    found: String::new(),
                },
            ));
        }
        if distance.len() < 2 {
            return Err(err(
                0,
                0,
                ProfileErrorKind::TooFewPoints {
                    found: distance.len(),
                },
            ));
        }
        Ok(Profile {
            distance_m: distance,
            height_m: height,
        })
    }

    /// The distances, m.
    pub fn distance_m(&self) -> &[f64] {
        &self.distance_m
    }

    /// The heights, m.
    pub fn height_m(&self) -> &[f64] {
        &self.height_m
    }

    /// Length from the first to the last point, m.
    pub fn length_m(&self) -> f64 {
        self.distance_m[self.distance_m.len() - 1] - self.distance_m[0]
    }

    /// The height at distance `s` past the first point, by linear interpolation, m.
    pub fn at(&self, s: f64) -> f64 {
        let d = self.distance_m[0] + s;
        let last = self.distance_m.len() - 1;
        if d <= self.distance_m[0] {
            return self.height_m[0];
        }
        if d >= self.distance_m[last] {
            return self.height_m[last];
        }
        let j = self.distance_m.partition_point(|&x| x <= d);
        let (d0, d1) = (self.distance_m[j - 1], self.distance_m[j]);
        let (h0, h1) = (self.height_m[j - 1], self.height_m[j]);
        h0 + (h1 - h0) * (d - d0) / (d1 - d0)
    }
}
