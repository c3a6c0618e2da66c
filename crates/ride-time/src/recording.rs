//! Measured acceleration recordings from CSV, read row by row in constant memory.
//!
//! ## Format
//! - A **header** row naming every column, then one row per sample, comma-separated. Lines starting
//!   with `#` are comments (before the header too); blank lines are skipped; a UTF-8 byte-order
//!   mark, CRLF line ends, double quotes around fields (the `csv` crate's quoting) and spaces around
//!   fields are accepted. Line numbers in errors count every line, comments and blank ones included.
//! - A **time column** `time_s` (seconds), unless the sampling rate is given
//!   ([`Sampling::Rate`]).
//! - One column per **channel**, named `NAME_m_s2` (m/s²) or `NAME_g` (standard gravity, converted to
//!   m/s² with `g = 9.80665 m/s²`, [`STANDARD_GRAVITY_M_S2`]); the suffix is matched without regard
//!   to ASCII case, the name `NAME` is kept as written and must be unique (`seat_z_g` and
//!   `seat_z_m_s2` are both `seat_z`: a duplicate). At least one channel.
//! - Columns of **other quantities**, named with one of the units [`OtherUnit`] knows (`_m`, `_mm`
//!   lengths, `_m_s` velocities, `_n` forces: `road_m`, the road column of `ride simulate --out`),
//!   are read past: their cells are not parsed, and [`RecordingReader::other_columns`] lists them.
//!   A suffix that is neither an acceleration nor one of these is refused
//!   ([`RecordingErrorKind::UnknownUnit`]), as is a header without a unit
//!   ([`RecordingErrorKind::MissingUnit`]): a column is never guessed.
//! - Every cell a finite number (no empty cells, no `NaN`, no `inf`).
//!
//! ## Sampling
//! With [`Sampling::TimeColumn`] the times must increase strictly and be **uniform**: every step
//! `Δt_i = t_i − t_{i−1}` must lie within a relative tolerance `ε` of the mean step `Δt̂` fitted by
//! least squares to `t_i = t_0 + i·Δt̂` over the whole record, `|Δt_i − Δt̂| ≤ ε·Δt̂`, with
//! `ε =` [`DEFAULT_STEP_TOLERANCE`] `= 10⁻⁶` by default ([`ReadOptions::step_tolerance`]). Since
//! the fit needs the whole record, the reader streams with two checks: while reading, every step
//! must lie within `2ε/(1 − ε)` of the first step (a necessary condition, so an irregular file fails
//! at the offending line without reading on); at the end ([`RecordingReader::finish`]) the smallest
//! and the largest step are compared with the fitted `Δt̂`. The rate handed to the evaluation before
//! the end is `fs = 1/Δt_1` (the first step), within `ε` of `1/Δt̂` whenever the record passes.
//! `ε = 10⁻⁶` asks for times written to about nine significant digits (`ride simulate` writes
//! round-trip digits); a time column printed more coarsely (six decimals at 1024 Hz: steps wrong by
//! up to 10⁻³) is refused: give the rate instead.
//!
//! With [`Sampling::Rate`] the sample times are `t_k = k/fs`; a `time_s` column, if present, is
//! still read and must increase strictly, but its steps are not checked.
//!
//! A record needs at least one MTVV window, `round(1 s · fs)` samples
//! ([`crate::MTVV_INTEGRATION_TIME_S`]), checked by [`RecordingReader::finish`].
//!
//! ## Errors
//! Every error ([`RecordingError`]) names the source, the 1-based line and the 1-based column (and
//! the column's header), and what is wrong ([`RecordingErrorKind`]).
//!
//! ```
//! use ride_time::recording::{ReadOptions, RecordingReader};
//! let text = "# a test\ntime_s,seat_z_g\n0,0.1\n0.5,0.2\n1.0,-0.1\n";
//! let mut reader = RecordingReader::new(text.as_bytes(), "test.csv", &ReadOptions::default()).unwrap();
//! assert_eq!(reader.fs_hz(), 2.0);
//! assert_eq!(reader.channels()[0].name, "seat_z");
//! let mut first = None;
//! while let Some(row) = reader.next_row().unwrap() {
//!     first.get_or_insert(row[0]);
//! }
//! assert!((first.unwrap() - 0.980665).abs() < 1e-15); // 0.1 g in m/s²
//! let info = reader.finish().unwrap();
//! assert_eq!(info.samples, 3);
//! ```
use std::collections::VecDeque;
use std::fmt;
use std::io::Read;

use crate::weighting::MTVV_INTEGRATION_TIME_S;

/// Standard gravity `g_n`, m/s² (the conversion of `NAME_g` columns).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// The default relative tolerance `ε` on the sample steps, `|Δt_i − Δt̂| ≤ ε·Δt̂`.
pub const DEFAULT_STEP_TOLERANCE: f64 = 1e-6;

/// The name of the time column, s.
pub const TIME_COLUMN: &str = "time_s";

/// The unit of a channel column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// m/s², suffix `_m_s2`.
    MetrePerSecondSquared,
    /// Standard gravity (9.80665 m/s²), suffix `_g`.
    StandardGravity,
}

impl Unit {
    /// The header suffix (`_m_s2`, `_g`).
    pub fn suffix(self) -> &'static str {
        match self {
            Unit::MetrePerSecondSquared => "_m_s2",
            Unit::StandardGravity => "_g",
        }
    }

    /// The factor from this unit to m/s².
    pub fn to_m_s2(self) -> f64 {
        match self {
            Unit::MetrePerSecondSquared => 1.0,
            Unit::StandardGravity => STANDARD_GRAVITY_M_S2,
        }
    }
}

/// The unit of a column that is not an acceleration (read past, not evaluated).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OtherUnit {
    /// Metres, suffix `_m` (a displacement: the road of `ride simulate --out`).
    Metre,
    /// Millimetres, suffix `_mm`.
    Millimetre,
    /// Metres per second, suffix `_m_s` (a velocity).
    MetrePerSecond,
    /// Newtons, suffix `_n` (a force).
    Newton,
}

impl OtherUnit {
    /// Every unit, in the order the header's suffix is matched.
    pub const ALL: [OtherUnit; 4] = [
        OtherUnit::MetrePerSecond,
        OtherUnit::Millimetre,
        OtherUnit::Metre,
        OtherUnit::Newton,
    ];

    /// The header suffix (`_m`, `_mm`, `_m_s`, `_n`).
    pub fn suffix(self) -> &'static str {
        match self {
            OtherUnit::Metre => "_m",
            OtherUnit::Millimetre => "_mm",
            OtherUnit::MetrePerSecond => "_m_s",
            OtherUnit::Newton => "_n",
        }
    }

    /// The unit and its quantity, for messages (`m/s, a velocity`).
    pub fn describe(self) -> &'static str {
        match self {
            OtherUnit::Metre => "m, a length",
            OtherUnit::Millimetre => "mm, a length",
            OtherUnit::MetrePerSecond => "m/s, a velocity",
            OtherUnit::Newton => "N, a force",
        }
    }
}

/// A column of another quantity than acceleration, read past.
#[derive(Debug, Clone, PartialEq)]
pub struct OtherColumn {
    /// The header as written.
    pub header: String,
    /// Its unit.
    pub unit: OtherUnit,
    /// The 1-based column of the file.
    pub column: usize,
}

impl fmt::Display for OtherColumn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.header, self.unit.describe())
    }
}

/// A channel of a recording, as its header declares it.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// The name without the unit suffix (`seat_z` for `seat_z_g`).
    pub name: String,
    /// The unit of the file; the reader hands out m/s².
    pub unit: Unit,
    /// The 1-based column of the file.
    pub column: usize,
}

/// Where the sampling rate comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sampling {
    /// From the `time_s` column, which must then be uniform (see the module documentation).
    TimeColumn,
    /// Given, Hz; a `time_s` column is optional and only checked to increase.
    Rate {
        /// The sampling rate, Hz.
        fs_hz: f64,
    },
}

/// How to read a recording.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReadOptions {
    /// Where the rate comes from.
    pub sampling: Sampling,
    /// Relative tolerance `ε` on the steps of the time column (finite, in `[0, 0.5)`).
    pub step_tolerance: f64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            sampling: Sampling::TimeColumn,
            step_tolerance: DEFAULT_STEP_TOLERANCE,
        }
    }
}

/// Which step a non-uniform step was compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepReference {
    /// The first step `Δt_1`, while reading (tolerance `2ε/(1 − ε)`).
    FirstStep,
    /// The least-squares mean step `Δt̂` of the whole record (tolerance `ε`).
    LeastSquares,
}

/// What is wrong with a recording.
#[derive(Debug, Clone, PartialEq)]
pub enum RecordingErrorKind {
    /// The source could not be read (I/O or CSV framing).
    Io {
        /// The underlying error.
        message: String,
    },
    /// No header and no data.
    Empty,
    /// The first line is numbers, not a header.
    MissingHeader {
        /// The first cell found.
        found: String,
    },
    /// A column header without a unit suffix.
    MissingUnit {
        /// The header.
        header: String,
    },
    /// A column header whose suffix is not a known unit.
    UnknownUnit {
        /// The header.
        header: String,
        /// The text after its last `_`.
        suffix: String,
    },
    /// A unit suffix with nothing before it (`_g`).
    EmptyChannelName {
        /// The header.
        header: String,
    },
    /// A channel name (or `time_s`) that occurs twice.
    DuplicateChannel {
        /// The name.
        name: String,
        /// The 1-based column where it first occurs.
        first_column: usize,
    },
    /// [`Sampling::TimeColumn`] without a `time_s` column.
    MissingTimeColumn,
    /// A header without any channel column.
    NoChannel {
        /// The columns of other quantities it has (read past).
        other_columns: Vec<OtherColumn>,
    },
    /// A row with a different number of fields from the header.
    FieldCount {
        /// Fields of the header.
        expected: usize,
        /// Fields of this row.
        found: usize,
    },
    /// An empty cell.
    EmptyCell,
    /// A cell that is not a number.
    NotANumber {
        /// The cell's text.
        text: String,
    },
    /// A cell that is NaN or infinite (or overflows to infinity).
    NotFinite {
        /// The cell's text.
        text: String,
    },
    /// A time not greater than the previous one.
    TimeNotIncreasing {
        /// This time, s.
        time_s: f64,
        /// The previous time, s.
        previous_s: f64,
    },
    /// A step outside the tolerance.
    NonUniformTime {
        /// This step `t_i − t_{i−1}`, s.
        step_s: f64,
        /// The step it was compared with, s.
        reference_step_s: f64,
        /// Which step that is.
        reference: StepReference,
        /// `|Δt_i − reference| / reference`.
        relative_deviation: f64,
        /// The relative tolerance applied.
        tolerance: f64,
    },
    /// Fewer samples than one MTVV window.
    TooFewSamples {
        /// Samples found.
        found: usize,
        /// Samples needed.
        needed: usize,
    },
    /// A given sampling rate that is not finite and > 0, Hz.
    SamplingRate {
        /// The rate, Hz.
        fs_hz: f64,
    },
    /// A step tolerance that is not finite and in `[0, 0.5)`.
    StepTolerance {
        /// The tolerance.
        tolerance: f64,
    },
}

/// A recording error with its place.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingError {
    /// The file name (or another description of the source).
    pub source: String,
    /// 1-based line (0 when the error is about the whole file).
    pub line: usize,
    /// 1-based column (0 when the error is about a whole line or the file).
    pub column: usize,
    /// The header of that column, when known.
    pub column_name: Option<String>,
    /// What is wrong.
    pub kind: RecordingErrorKind,
}

impl fmt::Display for RecordingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source)?;
        if self.line > 0 {
            write!(f, ": line {}", self.line)?;
        }
        if self.column > 0 {
            write!(f, ", column {}", self.column)?;
            if let Some(name) = &self.column_name {
                write!(f, " ({name})")?;
            }
        }
        let expected = "expected time_s and channels NAME_m_s2 (m/s^2) or NAME_g (9.80665 m/s^2)";
        match &self.kind {
            RecordingErrorKind::Io { message } => write!(f, ": cannot be read: {message}"),
            RecordingErrorKind::Empty => write!(f, ": empty: no header and no samples; {expected}"),
            RecordingErrorKind::MissingHeader { found } => write!(
                f,
                ": missing header: the first line starts with the number {found:?}; {expected}"
            ),
            RecordingErrorKind::MissingUnit { header } => {
                write!(f, ": column {header:?} has no unit suffix; {expected}")
            }
            RecordingErrorKind::UnknownUnit { header, suffix } => write!(
                f,
                ": column {header:?} has the unknown unit {suffix:?}; {expected}"
            ),
            RecordingErrorKind::EmptyChannelName { header } => {
                write!(f, ": column {header:?} has a unit but no channel name")
            }
            RecordingErrorKind::DuplicateChannel { name, first_column } => write!(
                f,
                ": channel {name:?} already named by column {first_column}; names must be unique"
            ),
            RecordingErrorKind::MissingTimeColumn => write!(
                f,
                ": no time_s column; add one (seconds) or give the sampling rate"
            ),
            RecordingErrorKind::NoChannel { other_columns } => {
                write!(f, ": no acceleration column; {expected}")?;
                if !other_columns.is_empty() {
                    let list: Vec<String> = other_columns.iter().map(|c| c.to_string()).collect();
                    write!(f, " (not accelerations: {})", list.join(", "))?;
                }
                Ok(())
            }
            RecordingErrorKind::FieldCount { expected, found } => write!(
                f,
                ": {found} field(s); the header has {expected}"
            ),
            RecordingErrorKind::EmptyCell => write!(f, ": empty cell; every cell must be a number"),
            RecordingErrorKind::NotANumber { text } => write!(f, ": {text:?} is not a number"),
            RecordingErrorKind::NotFinite { text } => {
                write!(f, ": {text:?} is not finite; every cell must be a finite number")
            }
            RecordingErrorKind::TimeNotIncreasing { time_s, previous_s } => write!(
                f,
                ": time {time_s} s is not greater than the previous {previous_s} s; times must increase strictly"
            ),
            RecordingErrorKind::NonUniformTime {
                step_s,
                reference_step_s,
                reference,
                relative_deviation,
                tolerance,
            } => {
                let what = match reference {
                    StepReference::FirstStep => "the first step",
                    StepReference::LeastSquares => "the least-squares mean step",
                };
                write!(
                    f,
                    ": step {step_s:e} s differs from {what} {reference_step_s:e} s by {relative_deviation:.3e} \
                     (relative), beyond the tolerance {tolerance:e}; the sampling must be uniform (or give the rate)"
                )
            }
            RecordingErrorKind::TooFewSamples { found, needed } => write!(
                f,
                ": {found} sample(s); the evaluation needs at least {needed} (one 1 s MTVV window)"
            ),
            RecordingErrorKind::SamplingRate { fs_hz } => {
                write!(f, ": sampling rate {fs_hz} Hz: must be finite and > 0")
            }
            RecordingErrorKind::StepTolerance { tolerance } => {
                write!(f, ": step tolerance {tolerance}: must be finite and in [0, 0.5)")
            }
        }
    }
}

impl std::error::Error for RecordingError {}

/// What the reader found, when the whole record was read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordingInfo {
    /// Samples (data rows).
    pub samples: usize,
    /// The rate the samples were handed out at, Hz (the given rate, or `1/Δt_1`).
    pub fs_hz: f64,
    /// Duration `samples / fs`, s.
    pub duration_s: f64,
    /// The first time of the `time_s` column, s.
    pub start_time_s: Option<f64>,
    /// The least-squares mean step `Δt̂` of the time column ([`Sampling::TimeColumn`]), s.
    pub fitted_step_s: Option<f64>,
    /// The largest `|Δt_i − Δt̂| / Δt̂` of the time column ([`Sampling::TimeColumn`]).
    pub max_step_deviation: Option<f64>,
}

/// Streaming statistics of the time column.
#[derive(Debug, Clone, Default)]
struct TimeStats {
    t0: f64,
    previous: f64,
    first_step: f64,
    min_step: (f64, usize),
    max_step: (f64, usize),
    /// The early check's bound on `|Δt_i − Δt_1|`, s.
    early_limit: f64,
    /// Samples seen.
    n: usize,
    /// `Σ r_i` and `Σ i·r_i` of the residuals `r_i = (t_i − t_0) − i·Δt_1` (small: the fit is then
    /// well conditioned, and no division is needed per row).
    sum_r: f64,
    sum_ir: f64,
}

impl TimeStats {
    /// The least-squares slope of `t_i = t_0 + i·Δt̂`: `Δt_1 + Σ (i − ī) r_i / Σ (i − ī)²`, with
    /// `ī = (n − 1)/2` and `Σ (i − ī)² = n(n² − 1)/12`.
    fn fitted_step(&self) -> f64 {
        let n = self.n as f64;
        let mean_i = 0.5 * (n - 1.0);
        let m2 = n * (n * n - 1.0) / 12.0;
        self.first_step + (self.sum_ir - mean_i * self.sum_r) / m2
    }
}

/// A reader of a recording that hands out one row at a time (values in m/s², channel order).
///
/// [`RecordingReader::new`] reads the header (and, with a time column, the first two rows, for the
/// rate); [`RecordingReader::next_row`] then yields every row; [`RecordingReader::finish`] makes
/// the checks that need the whole record. Memory is constant: one CSV record and one row.
pub struct RecordingReader<R> {
    source: String,
    csv: csv::Reader<EndWithNewline<R>>,
    record: csv::ByteRecord,
    headers: Vec<String>,
    channels: Vec<Channel>,
    other_columns: Vec<OtherColumn>,
    /// 0-based field of each channel.
    fields: Vec<usize>,
    scale: Vec<f64>,
    /// 0-based field of `time_s`.
    time_field: Option<usize>,
    uniform: bool,
    tolerance: f64,
    fs_hz: f64,
    row: Vec<f64>,
    pending: VecDeque<Vec<f64>>,
    samples: usize,
    time: TimeStats,
    last_line: usize,
}

impl<R> fmt::Debug for RecordingReader<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("RecordingReader")
            .field("source", &self.source)
            .field("channels", &self.channels)
            .field("fs_hz", &self.fs_hz)
            .field("samples", &self.samples)
            .finish()
    }
}

/// The longest line a recording may have, bytes (1 MiB: a header of some 10⁵ channels). A
/// record is buffered whole, so an input without line ends (`/dev/zero`, a binary file) must be
/// refused before it fills the memory.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// A header field's name: trimmed, and double quotes after spaces stripped (those are not CSV
/// quoting, which the `csv` reader has already undone); shared by recordings and profiles.
pub(crate) fn header_name(field: &[u8]) -> String {
    let t = field.trim_ascii();
    let t = t
        .strip_prefix(b"\"")
        .and_then(|u| u.strip_suffix(b"\""))
        .unwrap_or(t);
    String::from_utf8_lossy(t.trim_ascii()).into_owned()
}

/// A reader that adds a final `\n` when its input does not end with one, so that every record,
/// the last included, ends with a newline and its line is the line count after it minus one (the
/// CSV parser's own record positions are taken before the comments and blank lines it skips); and
/// that fails on a line longer than [`MAX_LINE_BYTES`].
pub(crate) struct EndWithNewline<R> {
    inner: R,
    last: u8,
    done: bool,
    /// Bytes since the last `\n`.
    line_bytes: usize,
}

impl<R> EndWithNewline<R> {
    pub(crate) fn new(inner: R) -> Self {
        EndWithNewline {
            inner,
            last: b'\n',
            done: false,
            line_bytes: 0,
        }
    }
}

impl<R: Read> Read for EndWithNewline<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.done || buf.is_empty() {
            return Ok(0);
        }
        let n = self.inner.read(buf)?;
        if n > 0 {
            self.last = buf[n - 1];
            // From the end: lines are short, so the search stops after a few bytes.
            self.line_bytes = match buf[..n].iter().rposition(|&b| b == b'\n') {
                Some(p) => n - p - 1,
                None => self.line_bytes + n,
            };
            if self.line_bytes > MAX_LINE_BYTES {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!("a line longer than {MAX_LINE_BYTES} bytes: not a CSV recording"),
                ));
            }
            return Ok(n);
        }
        self.done = true;
        if self.last != b'\n' {
            buf[0] = b'\n';
            Ok(1)
        } else {
            Ok(0)
        }
    }
}

/// Parses one cell: ASCII whitespace trimmed, a finite number.
#[inline]
fn parse_cell(bytes: &[u8]) -> Result<f64, RecordingErrorKind> {
    let trimmed = bytes.trim_ascii();
    if trimmed.is_empty() {
        return Err(RecordingErrorKind::EmptyCell);
    }
    if let Some(v) = parse_simple_decimal(trimmed) {
        return Ok(v);
    }
    let text = std::str::from_utf8(trimmed).map_err(|_| RecordingErrorKind::NotANumber {
        text: String::from_utf8_lossy(trimmed).into_owned(),
    })?;
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(RecordingErrorKind::NotFinite {
            text: text.to_string(),
        }),
        Err(_) => Err(RecordingErrorKind::NotANumber {
            text: text.to_string(),
        }),
    }
}

/// Exact powers of ten up to 10²² (every one is a double).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The fast path of decimal parsing (Clinger 1990): `[+-]digits[.digits][(e|E)[+-]digits]` whose
/// significant digits form an integer `m < 2⁵³` and whose decimal exponent `e` has `|e| ≤ 22` is
/// `m·10^e` or `m/10^−e`, one correctly rounded IEEE operation on two exact doubles, so the result
/// is the correctly rounded value, bit for bit what `str::parse::<f64>` gives (tested). `None`
/// for anything else (more digits, larger exponents, `inf`, `nan`, malformed text), which the
/// caller hands to the standard parser. It skips UTF-8 validation and the generic machinery:
/// recordings are mostly short decimals, and parsing them is most of the reader's time.
#[inline]
pub(crate) fn parse_simple_decimal(s: &[u8]) -> Option<f64> {
    let (negative, mut i) = match s.first()? {
        b'-' => (true, 1),
        b'+' => (false, 1),
        _ => (false, 0),
    };
    let mut mantissa: u64 = 0;
    let mut digits = 0u32;
    let mut exponent: i32 = 0;
    let mut any = false;
    while let Some(&b) = s.get(i) {
        let d = b.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        any = true;
        if mantissa != 0 || d != 0 {
            digits += 1;
            if digits > 19 {
                return None;
            }
        }
        mantissa = mantissa * 10 + d as u64;
        i += 1;
    }
    if s.get(i) == Some(&b'.') {
        i += 1;
        while let Some(&b) = s.get(i) {
            let d = b.wrapping_sub(b'0');
            if d > 9 {
                break;
            }
            any = true;
            if mantissa != 0 || d != 0 {
                digits += 1;
                if digits > 19 {
                    return None;
                }
            }
            mantissa = mantissa * 10 + d as u64;
            exponent -= 1;
            i += 1;
        }
    }
    if !any {
        return None;
    }
    if let Some(&(b'e' | b'E')) = s.get(i) {
        i += 1;
        let negative_exponent = match s.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let mut e: i32 = 0;
        let start = i;
        while let Some(&b) = s.get(i) {
            let d = b.wrapping_sub(b'0');
            if d > 9 || e > 1000 {
                break;
            }
            e = e * 10 + d as i32;
            i += 1;
        }
        if i == start {
            return None;
        }
        exponent += if negative_exponent { -e } else { e };
    }
    if i != s.len() || mantissa >= 1 << 53 || !(-22..=22).contains(&exponent) {
        return None;
    }
    let m = mantissa as f64;
    let v = if exponent >= 0 {
        m * POW10[exponent as usize]
    } else {
        m / POW10[(-exponent) as usize]
    };
    Some(if negative { -v } else { v })
}

/// What a header names.
enum Column {
    /// A channel: its name and unit.
    Channel(String, Unit),
    /// A column of another quantity.
    Other(OtherUnit),
}

/// The column a header names, or what is wrong with it.
fn parse_header(header: &str) -> Result<Column, RecordingErrorKind> {
    let lower = header.to_ascii_lowercase();
    let empty = || RecordingErrorKind::EmptyChannelName {
        header: header.to_string(),
    };
    for unit in [Unit::MetrePerSecondSquared, Unit::StandardGravity] {
        if lower.ends_with(unit.suffix()) {
            let name = &header[..header.len() - unit.suffix().len()];
            if name.is_empty() {
                return Err(empty());
            }
            return Ok(Column::Channel(name.to_string(), unit));
        }
    }
    for unit in OtherUnit::ALL {
        if lower.ends_with(unit.suffix()) {
            if lower.len() == unit.suffix().len() {
                return Err(empty());
            }
            return Ok(Column::Other(unit));
        }
    }
    match header.rfind('_') {
        // `seat_z`: an axis letter, not a unit.
        Some(i) if ["x", "y", "z"].contains(&lower[i + 1..].as_ref()) => {
            Err(RecordingErrorKind::MissingUnit {
                header: header.to_string(),
            })
        }
        Some(i) if i + 1 < header.len() && i > 0 => Err(RecordingErrorKind::UnknownUnit {
            header: header.to_string(),
            suffix: header[i + 1..].to_string(),
        }),
        _ => Err(RecordingErrorKind::MissingUnit {
            header: header.to_string(),
        }),
    }
}

impl<R: Read> RecordingReader<R> {
    /// Reads the header of `reader` (and with a time column the first two rows, which give the
    /// rate); `source` names it in errors.
    ///
    /// # Errors
    /// The header's errors, a bad option, and those of the first two rows.
    pub fn new(reader: R, source: &str, options: &ReadOptions) -> Result<Self, RecordingError> {
        let whole = |kind| RecordingError {
            source: source.to_string(),
            line: 0,
            column: 0,
            column_name: None,
            kind,
        };
        let tolerance = options.step_tolerance;
        if !(tolerance.is_finite() && (0.0..0.5).contains(&tolerance)) {
            return Err(whole(RecordingErrorKind::StepTolerance { tolerance }));
        }
        let (uniform, fs_hz) = match options.sampling {
            Sampling::TimeColumn => (true, f64::NAN),
            Sampling::Rate { fs_hz } => {
                if !(fs_hz.is_finite() && fs_hz > 0.0) {
                    return Err(whole(RecordingErrorKind::SamplingRate { fs_hz }));
                }
                (false, fs_hz)
            }
        };
        // Records end at `\n` only: a `\r` of CRLF stays in the last field, whose whitespace is
        // trimmed, and every record then ends by consuming its `\n` (see `EndWithNewline`).
        let csv = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .terminator(csv::Terminator::Any(b'\n'))
            .buffer_capacity(1 << 16)
            .from_reader(EndWithNewline::new(reader));
        let mut r = RecordingReader {
            source: source.to_string(),
            csv,
            record: csv::ByteRecord::new(),
            headers: Vec::new(),
            channels: Vec::new(),
            other_columns: Vec::new(),
            fields: Vec::new(),
            scale: Vec::new(),
            time_field: None,
            uniform,
            tolerance,
            fs_hz,
            row: Vec::new(),
            pending: VecDeque::new(),
            samples: 0,
            time: TimeStats::default(),
            last_line: 0,
        };
        r.read_header()?;
        if r.uniform {
            // The rate is the first step: read two rows ahead.
            for _ in 0..2 {
                if r.read_record()? {
                    r.pending.push_back(r.row.clone());
                }
            }
            if r.samples < 2 {
                return Err(r.error(
                    r.last_line,
                    0,
                    RecordingErrorKind::TooFewSamples {
                        found: r.samples,
                        needed: 2,
                    },
                ));
            }
            r.fs_hz = 1.0 / r.time.first_step;
        }
        Ok(r)
    }

    fn error(&self, line: usize, column: usize, kind: RecordingErrorKind) -> RecordingError {
        RecordingError {
            source: self.source.clone(),
            line,
            column,
            column_name: column
                .checked_sub(1)
                .and_then(|c| self.headers.get(c))
                .cloned(),
            kind,
        }
    }

    /// An I/O error, placed at the last record read.
    fn io_error(&self, e: csv::Error) -> RecordingError {
        self.error(
            self.last_line,
            0,
            RecordingErrorKind::Io {
                message: e.to_string(),
            },
        )
    }

    /// Reads the next record that is not blank (a lone `\r` or spaces); `false` at the end. Sets
    /// `last_line` to the record's line.
    #[inline]
    fn next_record(&mut self) -> Result<bool, RecordingError> {
        loop {
            let found = self
                .csv
                .read_byte_record(&mut self.record)
                .map_err(|e| self.io_error(e))?;
            if !found {
                return Ok(false);
            }
            // The record consumed its final `\n`: its (last) line is the count minus one.
            self.last_line = (self.csv.position().line() as usize).saturating_sub(1);
            if !(self.record.len() == 1 && self.record[0].trim_ascii().is_empty()) {
                return Ok(true);
            }
        }
    }

    fn read_header(&mut self) -> Result<(), RecordingError> {
        if !self.next_record()? {
            return Err(self.error(0, 0, RecordingErrorKind::Empty));
        }
        let line = self.last_line;
        self.headers = self.record.iter().map(header_name).collect();
        if let Some(first) = self.headers.first() {
            let numeric_start = first
                .bytes()
                .next()
                .is_some_and(|b| b.is_ascii_digit() || b"+-.".contains(&b));
            if numeric_start && first.parse::<f64>().is_ok() {
                return Err(self.error(
                    line,
                    1,
                    RecordingErrorKind::MissingHeader {
                        found: first.clone(),
                    },
                ));
            }
        }
        let mut seen: Vec<(String, usize)> = Vec::new();
        for (i, header) in self.headers.iter().enumerate() {
            let column = i + 1;
            let name = if header == TIME_COLUMN {
                TIME_COLUMN.to_string()
            } else {
                match parse_header(header).map_err(|kind| self.error(line, column, kind))? {
                    Column::Channel(name, unit) => {
                        self.channels.push(Channel {
                            name: name.clone(),
                            unit,
                            column,
                        });
                        self.fields.push(i);
                        self.scale.push(unit.to_m_s2());
                        name
                    }
                    Column::Other(unit) => {
                        self.other_columns.push(OtherColumn {
                            header: header.clone(),
                            unit,
                            column,
                        });
                        continue;
                    }
                }
            };
            if let Some((_, first_column)) = seen.iter().find(|(n, _)| *n == name) {
                return Err(self.error(
                    line,
                    column,
                    RecordingErrorKind::DuplicateChannel {
                        name,
                        first_column: *first_column,
                    },
                ));
            }
            if name == TIME_COLUMN {
                self.time_field = Some(i);
            }
            seen.push((name, column));
        }
        if self.channels.is_empty() {
            let other_columns = self.other_columns.clone();
            return Err(self.error(line, 0, RecordingErrorKind::NoChannel { other_columns }));
        }
        if self.uniform && self.time_field.is_none() {
            return Err(self.error(line, 0, RecordingErrorKind::MissingTimeColumn));
        }
        self.row = vec![0.0; self.channels.len()];
        Ok(())
    }

    /// Reads and checks the next record into `self.row`; `false` at the end.
    #[inline]
    fn read_record(&mut self) -> Result<bool, RecordingError> {
        if !self.next_record()? {
            return Ok(false);
        }
        let line = self.last_line;
        if self.record.len() != self.headers.len() {
            return Err(self.error(
                line,
                0,
                RecordingErrorKind::FieldCount {
                    expected: self.headers.len(),
                    found: self.record.len(),
                },
            ));
        }
        for c in 0..self.fields.len() {
            let field = self.fields[c];
            match parse_cell(&self.record[field]) {
                Ok(v) => self.row[c] = v * self.scale[c],
                Err(kind) => return Err(self.error(line, field + 1, kind)),
            }
        }
        if let Some(field) = self.time_field {
            let t = parse_cell(&self.record[field]).map_err(|k| self.error(line, field + 1, k))?;
            self.observe_time(t, line, field + 1)?;
        }
        self.samples += 1;
        Ok(true)
    }

    #[inline]
    fn observe_time(&mut self, t: f64, line: usize, column: usize) -> Result<(), RecordingError> {
        let i = self.samples;
        let s = &mut self.time;
        if i == 0 {
            s.t0 = t;
        } else {
            let step = t - s.previous;
            if step <= 0.0 {
                let previous_s = s.previous;
                return Err(self.error(
                    line,
                    column,
                    RecordingErrorKind::TimeNotIncreasing {
                        time_s: t,
                        previous_s,
                    },
                ));
            }
            if i == 1 {
                s.first_step = step;
                s.min_step = (step, line);
                s.max_step = (step, line);
                let tolerance = 2.0 * self.tolerance / (1.0 - self.tolerance);
                // A hair of slack for the rounding of the relative bound itself.
                s.early_limit = tolerance * (1.0 + 1e-9) * step;
            } else {
                if step < s.min_step.0 {
                    s.min_step = (step, line);
                }
                if step > s.max_step.0 {
                    s.max_step = (step, line);
                }
            }
            // While reading, against the first step: no division per row. The slack covers the
            // rounding of the subtraction `t_i − t_{i−1}` (an ulp of `t` on either side).
            if self.uniform
                && (step - s.first_step).abs() > s.early_limit + 8.0 * f64::EPSILON * t.abs()
            {
                let reference_step_s = s.first_step;
                return Err(self.error(
                    line,
                    column,
                    RecordingErrorKind::NonUniformTime {
                        step_s: step,
                        reference_step_s,
                        reference: StepReference::FirstStep,
                        relative_deviation: (step - reference_step_s).abs() / reference_step_s,
                        tolerance: 2.0 * self.tolerance / (1.0 - self.tolerance),
                    },
                ));
            }
        }
        s.previous = t;
        let x = i as f64;
        let r = (t - s.t0) - x * s.first_step;
        s.sum_r += r;
        s.sum_ir += x * r;
        s.n = i + 1;
        Ok(())
    }

    /// The channels, in column order (the order of every row).
    pub fn channels(&self) -> &[Channel] {
        &self.channels
    }

    /// The columns of other quantities than acceleration, read past (see the module
    /// documentation).
    pub fn other_columns(&self) -> &[OtherColumn] {
        &self.other_columns
    }

    /// The column headers as written.
    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// The source's name.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The sampling rate, Hz: the given rate, or `1/Δt_1` from the time column.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The line of the last record read (for errors of the caller about that row).
    pub fn line(&self) -> usize {
        self.last_line
    }

    /// The next row: one value per channel, m/s², in [`RecordingReader::channels`] order; `None` at
    /// the end.
    ///
    /// # Errors
    /// A row's errors (field count, empty, non-numeric or non-finite cells, time not increasing or
    /// not uniform), with line and column.
    #[inline]
    pub fn next_row(&mut self) -> Result<Option<&[f64]>, RecordingError> {
        if let Some(row) = self.pending.pop_front() {
            self.row.copy_from_slice(&row);
            return Ok(Some(&self.row));
        }
        if self.read_record()? {
            Ok(Some(&self.row))
        } else {
            Ok(None)
        }
    }

    /// The checks that need the whole record: at least one MTVV window of samples, and the steps
    /// against the least-squares mean step (with a time column). Call after the last row.
    ///
    /// # Errors
    /// [`RecordingErrorKind::TooFewSamples`], [`RecordingErrorKind::NonUniformTime`] (at the line of
    /// the worst step).
    pub fn finish(self) -> Result<RecordingInfo, RecordingError> {
        let needed = ((MTVV_INTEGRATION_TIME_S * self.fs_hz).round() as usize).max(1);
        if self.samples < needed {
            return Err(self.error(
                self.last_line,
                0,
                RecordingErrorKind::TooFewSamples {
                    found: self.samples,
                    needed,
                },
            ));
        }
        let s = &self.time;
        let (mut fitted, mut deviation) = (None, None);
        if self.uniform {
            let step = s.fitted_step();
            let low = (step - s.min_step.0) / step;
            let high = (s.max_step.0 - step) / step;
            let (worst, (worst_step, line)) = if high >= low {
                (high, s.max_step)
            } else {
                (low, s.min_step)
            };
            if worst > self.tolerance {
                let column = self.time_field.map_or(0, |f| f + 1);
                return Err(self.error(
                    line,
                    column,
                    RecordingErrorKind::NonUniformTime {
                        step_s: worst_step,
                        reference_step_s: step,
                        reference: StepReference::LeastSquares,
                        relative_deviation: worst,
                        tolerance: self.tolerance,
                    },
                ));
            }
            fitted = Some(step);
            deviation = Some(worst);
        }
        Ok(RecordingInfo {
            samples: self.samples,
            fs_hz: self.fs_hz,
            duration_s: self.samples as f64 / self.fs_hz,
            start_time_s: self.time_field.map(|_| s.t0),
            fitted_step_s: fitted,
            max_step_deviation: deviation,
        })
    }
}

impl RecordingReader<std::fs::File> {
    /// Opens a file (`source` in errors is its path as given); the reader buffers it.
    ///
    /// # Errors
    /// [`RecordingErrorKind::Io`] when the file cannot be opened; then as [`RecordingReader::new`].
    pub fn open(
        path: &std::path::Path,
        options: &ReadOptions,
    ) -> Result<RecordingReader<std::fs::File>, RecordingError> {
        let source = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|e| RecordingError {
            source: source.clone(),
            line: 0,
            column: 0,
            column_name: None,
            kind: RecordingErrorKind::Io {
                message: e.to_string(),
            },
        })?;
        RecordingReader::new(file, &source, options)
    }
}

#[cfg(test)]
mod tests {
    use super::parse_simple_decimal;

    /// The fast path equals the standard parser bit for bit, or declines.
    #[test]
    fn fast_path_is_the_standard_parse() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut taken = 0;
        for i in 0..400_000 {
            let r = next();
            let v = f64::from_bits(r);
            let text = match i % 5 {
                0 if v.is_finite() => format!("{v}"),
                1 if v.is_finite() => format!("{v:e}"),
                2 => format!("{:.*}", (r % 12) as usize, (r >> 20) as f64 / 1e9 - 4000.0),
                3 => format!("{}e{}", (r >> 30) as i64 - (1 << 33), (r % 61) as i64 - 30),
                _ => format!("-{}.{:0>3}", r % 100_000, r % 1000),
            };
            let want: f64 = text.parse().unwrap();
            if let Some(got) = parse_simple_decimal(text.as_bytes()) {
                assert_eq!(got.to_bits(), want.to_bits(), "{text}");
                taken += 1;
            }
        }
        assert!(taken > 200_000, "the fast path took only {taken}");
        for text in [
            "0",
            "-0",
            "+1",
            "1.",
            ".5",
            "-.5",
            "1e5",
            "1E-5",
            "2.5e+3",
            "0.000",
            "123456789012345",
            "9007199254740991",
            "0.1",
            "3599.999",
            "-0.000123",
        ] {
            let want: f64 = text.parse().unwrap();
            assert_eq!(
                parse_simple_decimal(text.as_bytes()).map(f64::to_bits),
                Some(want.to_bits()),
                "{text}"
            );
        }
        for text in [
            "",
            "-",
            "+",
            ".",
            "e5",
            "1e",
            "1e+",
            "1.2.3",
            "1-",
            "abc",
            "nan",
            "inf",
            "1x",
            "1e400",
            "9007199254740993",
            "1e23",
            "0x10",
            " 1",
        ] {
            assert_eq!(parse_simple_decimal(text.as_bytes()), None, "{text}");
        }
    }
}
