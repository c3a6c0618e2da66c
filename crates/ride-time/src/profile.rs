//! Measured road profiles from CSV, resampled at the speed by linear interpolation.
//!
//! Format: a header naming the columns with their units, then one row per point. The distance
//! column is `distance_m` or `distance_mm`, the height column `height_m` or `height_mm`
//! (millimetres are converted to metres); other columns are allowed and ignored, and
//! [`ProfileOptions`] can pick other columns by name (a name ending in `_m` or `_mm`, e.g.
//! `left_track_mm`). Fields are separated by the delimiter that the header uses, the first of
//! `,` `;` tab `|` found in it (or [`ProfileOptions::delimiter`]); every row has as many fields as
//! the header. Distances strictly increase, at least two points. Blank lines and lines starting
//! with `#` are skipped; a UTF-8 byte-order mark, CRLF line ends, spaces around fields and double
//! quotes around the header's names are accepted. Every value used must be a finite number.
//!
//! The text is read by the `csv` crate (RFC 4180 quoting) and its numbers by the recording
//! reader's exact fast decimal parse.
//!
//! Between points the road is linear; before the first point it holds the first height, after the
//! last point the last height (a flat road). The tire meets the first point at the passage's delay.
//! Every error ([`ProfileError`]) names the source, the 1-based line and the column (field).
use std::fmt;

use crate::recording::{header_name, parse_simple_decimal, EndWithNewline};

/// Largest profile text accepted, bytes (about 10⁷ points).
pub const MAX_PROFILE_BYTES: usize = 256 << 20;

/// Largest height magnitude accepted, m: a datum offset of any real road (altitude included) fits;
/// `1e300` would overflow the simulation.
pub const MAX_PROFILE_HEIGHT_M: f64 = 1e4;

/// Largest distance magnitude accepted, m (a million kilometres).
pub const MAX_PROFILE_DISTANCE_M: f64 = 1e9;

/// The delimiters a header is searched for, in order.
pub const DELIMITERS: [u8; 4] = [b',', b';', b'\t', b'|'];

/// How a profile's CSV is read; the default finds everything from the header.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ProfileOptions {
    /// The field delimiter (one ASCII character); `None` takes the first of [`DELIMITERS`] that
    /// the header contains (`,` when it has none).
    pub delimiter: Option<char>,
    /// The distance column's name (ending in `_m` or `_mm`); `None` for `distance_m|distance_mm`.
    pub distance_column: Option<String>,
    /// The height column's name (ending in `_m` or `_mm`); `None` for `height_m|height_mm`.
    pub height_column: Option<String>,
}

impl ProfileOptions {
    /// Whether these are the defaults (a config omits them).
    pub fn is_default(&self) -> bool {
        *self == ProfileOptions::default()
    }
}

/// The name of a delimiter in messages.
fn delimiter_name(d: u8) -> String {
    match d {
        b',' => "commas".into(),
        b';' => "semicolons".into(),
        b'\t' => "tabs".into(),
        b'|' => "'|'".into(),
        b' ' => "spaces".into(),
        other => format!("{:?}", other as char),
    }
}

/// What is wrong with a profile file.
#[derive(Debug, Clone, PartialEq)]
pub enum ProfileErrorKind {
    /// The header names no distance or no height column.
    Header {
        /// The header found.
        found: String,
        /// The delimiter it was split at.
        delimiter: u8,
    },
    /// A column named by [`ProfileOptions`] is not in the header.
    MissingColumn {
        /// The name asked for.
        name: String,
        /// The header's names.
        found: Vec<String>,
    },
    /// A column's name has no unit suffix `_m` or `_mm`.
    ColumnUnit {
        /// The name.
        name: String,
    },
    /// Two header columns can be the distance (or the height).
    AmbiguousColumn {
        /// The two names.
        names: [String; 2],
    },
    /// The delimiter of [`ProfileOptions`] is not one ASCII character other than `"`, `#`, CR
    /// or LF.
    Delimiter {
        /// The character given.
        delimiter: char,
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
    /// A row with another number of fields than the header.
    FieldCount {
        /// The number of fields found.
        found: usize,
        /// The header's number of fields.
        expected: usize,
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
    /// 1-based column (field) number in the file (0 when the error is about the whole line or
    /// file).
    pub column: usize,
    /// What the column holds, `distance` or `height` (empty when not known).
    pub role: &'static str,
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
            write!(f, ", column {}", self.column)?;
            if !self.role.is_empty() {
                write!(f, " ({})", self.role)?;
            }
        }
        match &self.kind {
            ProfileErrorKind::Header { found, delimiter } => {
                write!(
                    f,
                    ": header {found:?}; expected distance_m,height_m (or distance_mm / height_mm for millimetres)"
                )?;
                let others: Vec<String> = DELIMITERS
                    .iter()
                    .chain(b" ")
                    .filter(|&&d| d != *delimiter && found.contains(d as char))
                    .map(|&d| delimiter_name(d))
                    .collect();
                if !others.is_empty() {
                    write!(
                        f,
                        "; its fields were split at {} (it also has {}; see the delimiter option)",
                        delimiter_name(*delimiter),
                        others.join(", ")
                    )?;
                }
                Ok(())
            }
            ProfileErrorKind::MissingColumn { name, found } => write!(
                f,
                ": no column {name:?} in the header; its columns are {}",
                found.join(", ")
            ),
            ProfileErrorKind::ColumnUnit { name } => write!(
                f,
                ": column {name:?} has no unit; name it with _m or _mm (e.g. {name}_mm)"
            ),
            ProfileErrorKind::AmbiguousColumn { names } => write!(
                f,
                ": both {:?} and {:?} could be used; name the one to use in the options",
                names[0], names[1]
            ),
            ProfileErrorKind::Delimiter { delimiter } => write!(
                f,
                ": delimiter {delimiter:?} is not one ASCII character (other than a quote, '#' or a line end)"
            ),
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
            ProfileErrorKind::FieldCount { found, expected } => write!(
                f,
                ": {found} field(s); expected {expected}, as many as the header has"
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
        let err = |line, column: usize, kind| ProfileError {
            source: source.to_string(),
            line,
            column,
            role: ["", "distance", "height"][column.min(2)],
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

    /// Parses the CSV text (see the module documentation) with the default options; `source`
    /// names it in errors.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self, ProfileError> {
        Self::from_csv_with(text, source, &ProfileOptions::default())
    }

    /// Parses the CSV text with `options`; `source` names it in errors.
    pub fn from_csv_with(
        text: &str,
        source: &str,
        options: &ProfileOptions,
    ) -> Result<Self, ProfileError> {
        let at = Place { source };
        if text.len() > MAX_PROFILE_BYTES {
            let kind = ProfileErrorKind::TooLarge { bytes: text.len() };
            return Err(at.error(0, 0, "", kind));
        }
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let delimiter = delimiter(text, options).map_err(|kind| at.error(0, 0, "", kind))?;
        let mut rows = Rows::new(text, delimiter, at);
        if !rows.advance()? {
            return Err(at.error(0, 0, "", ProfileErrorKind::Empty));
        }
        let header = Header::read(&rows.record, rows.line, at);
        let distance = header.column("distance", &options.distance_column)?;
        let height = header.column("height", &options.height_column)?;
        let (Some(distance), Some(height)) = (distance, height) else {
            return Err(header.unrecognised(text, delimiter));
        };
        let mut distance_m = Vec::new();
        let mut height_m = Vec::new();
        let mut last_line = header.line;
        while rows.advance()? {
            last_line = rows.line;
            rows.check_width(header.names.len())?;
            let d = rows.value(&distance)?;
            let h = rows.value(&height)?;
            if let Some(&previous_m) = distance_m.last() {
                if d <= previous_m {
                    let kind = ProfileErrorKind::NotIncreasing {
                        distance_m: d,
                        previous_m,
                    };
                    return Err(at.error(rows.line, distance.field + 1, distance.role, kind));
                }
            }
            distance_m.push(d);
            height_m.push(h);
        }
        if distance_m.len() < 2 {
            let kind = ProfileErrorKind::TooFewPoints {
                found: distance_m.len(),
            };
            return Err(at.error(last_line, 0, "", kind));
        }
        Ok(Profile {
            distance_m,
            height_m,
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

/// Where a profile comes from, to place its errors.
#[derive(Clone, Copy)]
struct Place<'a> {
    source: &'a str,
}

impl Place<'_> {
    fn error(
        self,
        line: usize,
        column: usize,
        role: &'static str,
        kind: ProfileErrorKind,
    ) -> ProfileError {
        ProfileError {
            source: self.source.to_string(),
            line,
            column,
            role,
            kind,
        }
    }
}

/// The delimiter `options` give, or the first of [`DELIMITERS`] in the header (`,` if none).
fn delimiter(text: &str, options: &ProfileOptions) -> Result<u8, ProfileErrorKind> {
    match options.delimiter {
        Some(c) if c.is_ascii() && !matches!(c, '"' | '#' | '\r' | '\n') => Ok(c as u8),
        Some(delimiter) => Err(ProfileErrorKind::Delimiter { delimiter }),
        None => {
            let header = text
                .lines()
                .map(str::trim)
                .find(|l| !l.is_empty() && !l.starts_with('#'))
                .unwrap_or("");
            Ok(DELIMITERS
                .into_iter()
                .find(|&d| header.as_bytes().contains(&d))
                .unwrap_or(b','))
        }
    }
}

/// The text's records that are neither blank nor comments, with their 1-based lines.
struct Rows<'a> {
    csv: csv::Reader<EndWithNewline<&'a [u8]>>,
    record: csv::ByteRecord,
    /// The line of the record last read.
    line: usize,
    at: Place<'a>,
}

impl<'a> Rows<'a> {
    fn new(text: &'a str, delimiter: u8, at: Place<'a>) -> Self {
        // Records end at `\n` only: a `\r` of CRLF stays in the last field and is trimmed, and
        // every record ends by consuming its `\n` (so its line is the line count after it − 1).
        let csv = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .delimiter(delimiter)
            .comment(Some(b'#'))
            .terminator(csv::Terminator::Any(b'\n'))
            .from_reader(EndWithNewline::new(text.as_bytes()));
        Rows {
            csv,
            record: csv::ByteRecord::new(),
            line: 0,
            at,
        }
    }

    /// Reads the next record that is not blank or an indented comment; `false` at the end.
    fn advance(&mut self) -> Result<bool, ProfileError> {
        loop {
            let found = self.csv.read_byte_record(&mut self.record).map_err(|e| {
                let kind = ProfileErrorKind::NotANumber {
                    text: e.to_string(),
                };
                self.at.error(self.line + 1, 0, "", kind)
            })?;
            if !found {
                return Ok(false);
            }
            self.line = (self.csv.position().line() as usize).saturating_sub(1);
            let first = self.record.get(0).map(<[u8]>::trim_ascii).unwrap_or(b"");
            let blank = self.record.len() == 1 && first.is_empty();
            if !(blank || first.starts_with(b"#")) {
                return Ok(true);
            }
        }
    }

    /// Refuses a record with another number of fields than the header's `width`.
    fn check_width(&self, width: usize) -> Result<(), ProfileError> {
        if self.record.len() == width {
            return Ok(());
        }
        let kind = ProfileErrorKind::FieldCount {
            found: self.record.len(),
            expected: width,
        };
        Err(self.at.error(self.line, 0, "", kind))
    }

    /// The record's value in `column`, m: a finite number within the column's range.
    fn value(&self, column: &Column) -> Result<f64, ProfileError> {
        let cell = self.record[column.field].trim_ascii();
        let parsed = parse_simple_decimal(cell).or_else(|| {
            std::str::from_utf8(cell)
                .ok()
                .and_then(|t| t.parse::<f64>().ok())
        });
        let place = |kind| {
            self.at
                .error(self.line, column.field + 1, column.role, kind)
        };
        let value_m = parsed
            .map(|v| v * column.scale)
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                place(ProfileErrorKind::NotANumber {
                    text: String::from_utf8_lossy(cell).chars().take(40).collect(),
                })
            })?;
        if value_m.abs() > column.max_m {
            let max_m = column.max_m;
            return Err(place(ProfileErrorKind::OutOfRange { value_m, max_m }));
        }
        Ok(value_m)
    }
}

/// A column the profile reads: its 0-based field, the scale to metres, its role and range.
struct Column {
    field: usize,
    scale: f64,
    role: &'static str,
    max_m: f64,
}

/// The header's names (trimmed, quotes after spaces stripped: not CSV quoting) and its line.
struct Header<'a> {
    names: Vec<String>,
    line: usize,
    at: Place<'a>,
}

impl<'a> Header<'a> {
    fn read(record: &csv::ByteRecord, line: usize, at: Place<'a>) -> Self {
        let names = record.iter().map(header_name).collect();
        Header { names, line, at }
    }

    /// The column of `role` (`distance` or `height`): the one `asked` for by name, else the one
    /// named `{role}_m` or `{role}_mm`; `None` when the header has neither.
    fn column(
        &self,
        role: &'static str,
        asked: &Option<String>,
    ) -> Result<Option<Column>, ProfileError> {
        let max_m = match role {
            "distance" => MAX_PROFILE_DISTANCE_M,
            _ => MAX_PROFILE_HEIGHT_M,
        };
        let column = |field, scale| {
            Some(Column {
                field,
                scale,
                role,
                max_m,
            })
        };
        let names = &self.names;
        let Some(name) = asked else {
            let (m, mm) = (format!("{role}_m"), format!("{role}_mm"));
            let found: Vec<usize> = (0..names.len())
                .filter(|&i| names[i] == m || names[i] == mm)
                .collect();
            return match found[..] {
                [] => Ok(None),
                [i] => Ok(column(i, if names[i] == mm { 1e-3 } else { 1.0 })),
                [i, j, ..] => {
                    let kind = ProfileErrorKind::AmbiguousColumn {
                        names: [names[i].clone(), names[j].clone()],
                    };
                    Err(self.at.error(self.line, j + 1, role, kind))
                }
            };
        };
        let Some(i) = names.iter().position(|n| n == name) else {
            let kind = ProfileErrorKind::MissingColumn {
                name: name.clone(),
                found: names.clone(),
            };
            return Err(self.at.error(self.line, 0, "", kind));
        };
        let scale = if name.ends_with("_mm") {
            1e-3
        } else if name.ends_with("_m") {
            1.0
        } else {
            let kind = ProfileErrorKind::ColumnUnit { name: name.clone() };
            return Err(self.at.error(self.line, i + 1, role, kind));
        };
        Ok(column(i, scale))
    }

    /// The error for a header without a distance or a height column: a header of numbers is data.
    fn unrecognised(&self, text: &str, delimiter: u8) -> ProfileError {
        let numeric = !self.names.is_empty() && self.names.iter().all(|f| f.parse::<f64>().is_ok());
        let raw = text.lines().nth(self.line - 1).unwrap_or("").trim();
        let found = raw.chars().take(80).collect::<String>();
        let kind = if numeric {
            ProfileErrorKind::MissingHeader { found }
        } else {
            ProfileErrorKind::Header { found, delimiter }
        };
        self.at.error(self.line, 0, "", kind)
    }
}
