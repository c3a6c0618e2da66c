//! Measured road profiles from CSV, resampled at the speed by linear interpolation.
//!
//! Format: a header naming the two columns with their units, `distance_m` or `distance_mm`, then
//! `height_m` or `height_mm` (millimetres are converted to metres), then one `distance,height` row
//! per point, comma-separated, distances strictly increasing, at least two points. Blank lines and
//! lines starting with `#` are skipped; a UTF-8 byte-order mark, spaces around fields and
//! double quotes around the header's names are accepted. Every value must be a finite number.
//!
//! Between points the road is linear; before the first point it holds the first height, after the
//! last point the last height (a flat road). The tire meets the first point at the passage's delay.
//! Every error ([`ProfileError`]) names the source, the 1-based line and the column (field).
use std::fmt;

/// Largest profile text accepted, bytes (about 10⁷ points).
pub const MAX_PROFILE_BYTES: usize = 256 << 20;

/// Largest height magnitude accepted, m: a datum offset of any real road (altitude included) fits;
/// `1e300` would overflow the simulation.
pub const MAX_PROFILE_HEIGHT_M: f64 = 1e4;

/// Largest distance magnitude accepted, m (a million kilometres).
pub const MAX_PROFILE_DISTANCE_M: f64 = 1e9;

/// What is wrong with a profile file.
#[derive(Debug, Clone, PartialEq)]
pub enum ProfileErrorKind {
    /// The header is not `distance_m|distance_mm,height_m|height_mm`.
    Header {
        /// The header found.
        found: String,
    },
    /// The first line is data (numbers), not a header.
    MissingHeader {
        /// The line found.
        found: String,
    },
    /// No header and no data at all.
    Empty,
    /// The text is larger than [`MAX_PROFILE_BYTES`].
    TooLarge {
        /// Its size, bytes.
        bytes: usize,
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
    /// A number beyond [`MAX_PROFILE_DISTANCE_M`] or [`MAX_PROFILE_HEIGHT_M`].
    OutOfRange {
        /// The value, m.
        value_m: f64,
        /// The largest magnitude allowed, m.
        max_m: f64,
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
            ProfileErrorKind::Header { found } => {
                write!(
                    f,
                    ": header {found:?}; expected distance_m,height_m (or distance_mm / height_mm for millimetres)"
                )?;
                if found.contains(';') || found.contains('\t') {
                    write!(f, "; fields are separated by commas")?;
                }
                Ok(())
            }
            ProfileErrorKind::MissingHeader { found } => write!(
                f,
                ": missing header: the first line {found:?} is data; the first line must be distance_m,height_m (or distance_mm / height_mm)"
            ),
            ProfileErrorKind::Empty => write!(
                f,
                ": empty: no header and no points; expected distance_m,height_m then at least 2 rows"
            ),
            ProfileErrorKind::TooLarge { bytes } => write!(
                f,
                ": {bytes} bytes; a profile may have at most {MAX_PROFILE_BYTES}"
            ),
            ProfileErrorKind::FieldCount { found } => write!(
                f,
                ": {found} field(s); expected 2 comma-separated numbers (distance,height)"
            ),
            ProfileErrorKind::NotANumber { text } => {
                write!(f, ": {text:?} is not a finite number")
            }
            ProfileErrorKind::OutOfRange { value_m, max_m } => write!(
                f,
                ": {value_m:e} m is out of range; values must be within ±{max_m:e} m"
            ),
            ProfileErrorKind::NotIncreasing {
                distance_m,
                previous_m,
            } => write!(
                f,
                ": distance {distance_m} m is not greater than the previous {previous_m} m; \
                 distances must increase strictly"
            ),
            ProfileErrorKind::TooFewPoints { found } => write!(
                f,
                ": {found} point(s); a profile needs at least 2 (a single row has no length)"
            ),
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
        for (i, &v) in distance_m.iter().chain(&height_m).enumerate() {
            let max_m = if i < distance_m.len() {
                MAX_PROFILE_DISTANCE_M
            } else {
                MAX_PROFILE_HEIGHT_M
            };
            if v.abs() > max_m {
                return Err(err(
                    0,
                    if i < distance_m.len() { 1 } else { 2 },
                    ProfileErrorKind::OutOfRange { value_m: v, max_m },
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
        if text.len() > MAX_PROFILE_BYTES {
            return Err(err(0, 0, ProfileErrorKind::TooLarge { bytes: text.len() }));
        }
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // (distance, height) scales to metres, set by the header.
        let mut scale: Option<(f64, f64)> = None;
        let mut distance = Vec::new();
        let mut height = Vec::new();
        let mut last_line = 0;
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let trimmed = raw.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            last_line = line;
            let fields: Vec<&str> = trimmed.split(',').map(str::trim).collect();
            let Some((ds, hs)) = scale else {
                let unquoted: Vec<&str> = fields.iter().map(|f| f.trim_matches('"')).collect();
                let unit = |name: &str, base: &str| match name.strip_prefix(base) {
                    Some("_m") => Some(1.0),
                    Some("_mm") => Some(1e-3),
                    _ => None,
                };
                scale = match unquoted[..] {
                    [d, h] => unit(d, "distance").zip(unit(h, "height")),
                    _ => None,
                };
                if scale.is_none() {
                    let numeric = fields.iter().all(|f| f.parse::<f64>().is_ok());
                    let found = trimmed.chars().take(80).collect();
                    return Err(err(
                        line,
                        0,
                        if numeric {
                            ProfileErrorKind::MissingHeader { found }
                        } else {
                            ProfileErrorKind::Header { found }
                        },
                    ));
                }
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
                    .map(|v| v * if c == 0 { ds } else { hs })
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            line,
                            c + 1,
                            ProfileErrorKind::NotANumber {
                                text: text.chars().take(40).collect(),
                            },
                        )
                    })?;
                let max_m = [MAX_PROFILE_DISTANCE_M, MAX_PROFILE_HEIGHT_M][c];
                if values[c].abs() > max_m {
                    return Err(err(
                        line,
                        c + 1,
                        ProfileErrorKind::OutOfRange {
                            value_m: values[c],
                            max_m,
                        },
                    ));
                }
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
            height.push(values[1]);
        }
        if scale.is_none() {
            return Err(err(0, 0, ProfileErrorKind::Empty));
        }
        if distance.len() < 2 {
            return Err(err(
                last_line,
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
