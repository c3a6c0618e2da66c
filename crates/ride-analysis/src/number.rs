//! How numbers are written: CSV cells ([`Num`], [`NumBuf`], [`CsvWriter`]) and message values
//! ([`show`]).
//!
//! A CSV number is the shortest decimal that reads back to the same f64 (Schubfach, by the `zmij`
//! crate: ≈ 10 ns a number, against ≈ 60 ns for `core::fmt`'s Grisu/Dragon), laid out as Rust's
//! `Display` lays it out in [1e-5, 1e16) (`0.00001`, `100`, `0.1`, `-0`) and as its `{:e}` outside
//! (`1e16`, `1.5e-7`, `5e-324`); `NaN`, `inf` and `-inf` as Rust writes them. The tests hold the
//! layout to the `core::fmt` oracle ([`num_by_fmt`]) bit for bit.
use std::io;

mod blocks;
pub use blocks::RowBlocks;

/// A number as CSV writes it: the shortest decimal that reads back to the same f64, in exponent
/// form outside [1e-5, 1e16) (a decayed `1.2e-200` is 8 characters, not 200).
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(NumBuf::new().format(self.0))
    }
}

/// The layout of [`Num`] by `core::fmt` (the slow oracle of [`NumBuf`], kept for the tests).
pub fn num_by_fmt(v: f64) -> String {
    NumByFmt(v).to_string()
}

/// A reusable buffer that formats [`Num`]s without allocating.
pub struct NumBuf {
    digits: zmij::Buffer,
    out: [u8; 32],
}

impl Default for NumBuf {
    fn default() -> Self {
        Self::new()
    }
}

impl NumBuf {
    /// An empty buffer.
    pub fn new() -> Self {
        NumBuf {
            digits: zmij::Buffer::new(),
            out: [0; 32],
        }
    }

    /// `v` as [`Num`] writes it.
    #[inline]
    pub fn format(&mut self, v: f64) -> &str {
        // The bytes are ASCII digits, signs, '.', 'e', `NaN` and `inf`.
        std::str::from_utf8(self.format_bytes(v)).unwrap_or_default()
    }

    /// [`NumBuf::format`] as bytes (no UTF-8 check: what the CSV rows copy).
    #[inline]
    pub fn format_bytes(&mut self, v: f64) -> &[u8] {
        // zmij's fixed range is exactly [1e-5, 1e16) (decimal exponents -5..=15), like ours; it
        // writes integers as `100.0` and exponents as `1e+16`, where Rust writes `100` and `1e16`.
        // Which of these applies is read from the bits, not from the digits just written (reading
        // them back stalled on the stores: 10 % of a long CSV).
        let layout = layout(v);
        if layout == Layout::Tie {
            return self.format_by_fmt(v).as_bytes();
        }
        let b = self.digits.format(v).as_bytes();
        match layout {
            Layout::Integer => &b[..b.len() - 2],
            Layout::Large => {
                let plus = b.iter().position(|&c| c == b'+').unwrap_or(b.len());
                let n = b.len() - 1;
                self.out[..plus].copy_from_slice(&b[..plus]);
                self.out[plus..n].copy_from_slice(&b[plus + 1..]);
                &self.out[..n]
            }
            Layout::AsIs | Layout::Tie => b,
        }
    }

    #[cold]
    fn format_by_fmt(&mut self, v: f64) -> &str {
        use std::io::Write as _;
        let mut cursor = io::Cursor::new(&mut self.out[..]);
        // At most 17 digits, a sign, a point and a 5-character exponent (or 17 digits and 1 zero
        // in the fixed range, which holds only values below 1e16): 32 bytes suffice.
        let _ = write!(cursor, "{}", NumByFmt(v));
        let n = cursor.position() as usize;
        std::str::from_utf8(&self.out[..n]).unwrap_or_default()
    }
}

struct NumByFmt(f64);

impl std::fmt::Display for NumByFmt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v != 0.0 && v.is_finite() && !(1e-5..1e16).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

/// How zmij's digits of `v` become [`Num`]'s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layout {
    /// As zmij writes them: non-integers, exponent forms below 1e-5, `NaN`, `inf`.
    AsIs,
    /// An integer below 1e16 (zero included): zmij's `.0` dropped.
    Integer,
    /// At least 1e16 (exponent form): zmij's `+` of the exponent dropped.
    Large,
    /// `v` may lie exactly halfway between two shortest decimals, where `zmij` rounds the last
    /// digit to even and `core::fmt` up: only when the exact decimal value of `v` has 17 or 18
    /// significant digits (a shortest form has 16 or 17 digits when two of them round-trip, one
    /// more for the tie's `5`). Such values (short dyadic fractions like 2⁻²⁵) take `core::fmt`'s
    /// path.
    Tie,
}

/// The [`Layout`] of `v`, from its bits: `v = m·2^e` with `m` odd; an integer when `e ≥ 0`.
#[inline]
fn layout(v: f64) -> Layout {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Zero (`0.0`) or a subnormal (hundreds of exact digits: never a tie).
        return if bits << 1 == 0 {
            Layout::Integer
        } else {
            Layout::AsIs
        };
    }
    if biased == 0x7ff {
        return Layout::AsIs;
    }
    let m = (bits & ((1u64 << 52) - 1)) | (1u64 << 52);
    let tz = m.trailing_zeros();
    let e = biased - 1075 + tz as i32;
    let m = m >> tz;
    const TEN_16: u128 = 10_000_000_000_000_000;
    const TEN_18: u128 = 1_000_000_000_000_000_000;
    if e < 0 {
        // A fraction (below 2^53 < 1e16). An odd m times 2^e with e < -27 has more than 18
        // digits; otherwise the exact value is m·5^-e·10^e, and m·5^-e is odd: no trailing zeros.
        if e < -27 {
            return Layout::AsIs;
        }
        let n = u128::from(m) * u128::from(POW5[(-e) as usize]);
        return if (TEN_16..TEN_18).contains(&n) {
            Layout::Tie
        } else {
            Layout::AsIs
        };
    }
    if v.abs() < 1e16 {
        // Below 1e16 an integer has at most 16 digits: never a tie.
        return Layout::Integer;
    }
    if e > 60 {
        return Layout::Large;
    }
    // An integer m·2^e: strip its trailing decimal zeros.
    let mut n = u128::from(m) << e;
    if n >= TEN_18 * 1000 {
        return Layout::Large;
    }
    while n % 10 == 0 {
        n /= 10;
    }
    if (TEN_16..TEN_18).contains(&n) {
        Layout::Tie
    } else {
        Layout::Large
    }
}

/// Whether `v` takes `core::fmt`'s path ([`Layout::Tie`]).
#[cfg(test)]
fn may_tie(v: f64) -> bool {
    layout(v) == Layout::Tie
}

/// 5^k for k ≤ 27 (5^27 < 2^64).
const POW5: [u64; 28] = {
    let mut t = [1u64; 28];
    let mut k = 1;
    while k < 28 {
        t[k] = t[k - 1] * 5;
        k += 1;
    }
    t
};

/// A number as a message shows it: shortest round-trip digits, in exponent form when very large
/// or very small (`1e300`, not three hundred digits).
pub fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-5..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Rows of a CSV table through the `csv` crate: text fields quoted where they must be, numbers as
/// [`Num`], records ended by `\n`. Call [`CsvWriter::end_row`] after each row's fields, and
/// [`CsvWriter::into_inner`] (or [`CsvWriter::flush`]) at the end: the rows are buffered.
///
/// [`CsvWriter::numeric`] is the writer of the long numeric tables (frf, PSDs, time series): no
/// field is ever quoted (the csv crate skips its per-byte quoting scan), so a text field that
/// would need quotes (a delimiter, a quote, a line end) is refused instead; their headers are DOF
/// names, which are letters, digits and `_-.`.
pub struct CsvWriter<W: io::Write> {
    /// Always `Some` between calls ([`CsvWriter::number_rows`] takes it out and puts it back).
    inner: Option<csv::Writer<W>>,
    num: NumBuf,
    numeric: bool,
}

/// Rows per task of [`CsvWriter::number_rows`].
const ROWS_PER_TASK: usize = 512;

/// Bytes a number of a row takes at most with its separator: `-1.2345678901234567e-308` and `,`.
const MAX_CELL: usize = 25;

/// Rows of numbers as the csv crate writes them, straight into bytes: a number (digits, a sign,
/// `.`, `e`, `inf`, `NaN`) never needs quoting, so the record is its fields joined by `,` and
/// ended by `\n` in every quoting style; skipping the csv writer's per-field state machine and
/// its buffer's extra copy halves the cost of a long table. `csv_rows_of_numbers_match_the_csv_crate`
/// holds the bytes to the csv crate's.
fn number_block(block: &[f64], width: usize) -> Vec<u8> {
    let mut out = Vec::new();
    let n = number_block_into(block, width, &mut out);
    out.truncate(n);
    out
}

/// Numbers formatted before the first of them is copied out ([`number_block_into`]).
const GROUP: usize = 8;

/// [`number_block`] into the front of `out`, which is grown when too short and never shrunk (a
/// buffer reused block after block is zeroed once); returns the number of bytes written.
///
/// The numbers are formatted [`GROUP`] at a time, each into a buffer of its own, and copied out
/// after the group: a number's digits read back right after zmij stored them (in pieces) stall
/// on store forwarding (≈ 10 cycles, a tenth of a long CSV's time); a group later they are in
/// the cache.
pub(crate) fn number_block_into(block: &[f64], width: usize, out: &mut Vec<u8>) -> usize {
    let need = block.len() * MAX_CELL;
    if out.len() < need {
        out.resize(need, 0);
    }
    let mut bufs: [NumBuf; GROUP] = std::array::from_fn(|_| NumBuf::new());
    let (mut at, mut column) = (0, 0);
    for group in block.chunks(GROUP) {
        let mut digits: [&[u8]; GROUP] = [&[]; GROUP];
        for ((d, buf), &v) in digits.iter_mut().zip(bufs.iter_mut()).zip(group) {
            *d = buf.format_bytes(v);
        }
        for d in &digits[..group.len()] {
            at = put(out, at, d);
            column += 1;
            out[at] = if column == width {
                column = 0;
                b'\n'
            } else {
                b','
            };
            at += 1;
        }
    }
    at
}

/// Copies `s` (a formatted number, at most 24 bytes) into `out` at `at` by two overlapping
/// fixed-size moves instead of a `memcpy` call (a tenth of a long CSV's time); returns the end.
#[inline]
fn put(out: &mut [u8], at: usize, s: &[u8]) -> usize {
    let n = s.len();
    let dst = &mut out[at..at + n];
    if n >= 16 {
        let (head, tail) = (word::<16>(s, 0), word::<16>(s, n - 16));
        dst[..16].copy_from_slice(&head);
        dst[n - 16..].copy_from_slice(&tail);
    } else if n >= 8 {
        let (head, tail) = (word::<8>(s, 0), word::<8>(s, n - 8));
        dst[..8].copy_from_slice(&head);
        dst[n - 8..].copy_from_slice(&tail);
    } else {
        for (d, c) in dst.iter_mut().zip(s) {
            *d = *c;
        }
    }
    at + n
}

/// The `N` bytes of `s` from `at` as an array (one load).
#[inline]
fn word<const N: usize>(s: &[u8], at: usize) -> [u8; N] {
    let mut w = [0; N];
    w.copy_from_slice(&s[at..at + N]);
    w
}

fn builder(numeric: bool) -> csv::WriterBuilder {
    let mut b = csv::WriterBuilder::new();
    b.has_headers(false).flexible(true).buffer_capacity(1 << 16);
    if numeric {
        b.quote_style(csv::QuoteStyle::Never);
    }
    b
}

impl<W: io::Write> CsvWriter<W> {
    /// A writer into `w` (64 KiB of buffer).
    pub fn new(w: W) -> Self {
        CsvWriter {
            inner: Some(builder(false).from_writer(w)),
            num: NumBuf::new(),
            numeric: false,
        }
    }

    /// A writer of a numeric table into `w`: text fields must not need quoting.
    pub fn numeric(w: W) -> Self {
        CsvWriter {
            inner: Some(builder(true).from_writer(w)),
            num: NumBuf::new(),
            numeric: true,
        }
    }

    fn check_text(&self, field: &[u8]) -> io::Result<()> {
        if self.numeric
            && field
                .iter()
                .any(|b| matches!(b, b',' | b'"' | b'\n' | b'\r'))
        {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "CSV field {:?} needs quoting in a numeric table",
                    String::from_utf8_lossy(field)
                ),
            ));
        }
        Ok(())
    }

    /// A whole row of text fields (a header).
    pub fn text_row<I, T>(&mut self, fields: I) -> io::Result<()>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        for f in fields {
            self.text(f)?;
        }
        self.end_row()
    }

    /// One text field of the current row.
    pub fn text(&mut self, field: impl AsRef<[u8]>) -> io::Result<()> {
        self.check_text(field.as_ref())?;
        self.csv().write_field(field).map_err(io::Error::from)
    }

    /// Whole rows of numbers, `width` a row (`rows.len()` a multiple of it), formatted in
    /// parallel (rayon, blocks of rows each into bytes of its own, as the csv crate would write
    /// them: numbers need no quoting) and written in order: the bytes are those of
    /// [`CsvWriter::number_row`] row by row.
    pub fn number_rows(&mut self, rows: &[f64], width: usize) -> io::Result<()> {
        use rayon::prelude::*;
        assert!(width > 0 && rows.len() % width == 0, "whole rows");
        let blocks: Vec<Vec<u8>> = rows
            .par_chunks(ROWS_PER_TASK * width)
            .map(|block| number_block(block, width))
            .collect();
        if blocks.is_empty() {
            return Ok(());
        }
        self.with_inner(|out| blocks.iter().try_for_each(|b| out.write_all(b)))
    }

    /// Runs `f` on the inner writer, the bytes buffered so far flushed into it first (an error
    /// of that flush is returned as `f`'s would be).
    fn with_inner<R, E: From<io::Error>>(
        &mut self,
        f: impl FnOnce(&mut W) -> std::result::Result<R, E>,
    ) -> std::result::Result<R, E> {
        // The csv writer hands out its inner writer only by value: take it, run `f`, and wrap it
        // again (at a row boundary, so no state is lost).
        let inner = self.inner.take().expect("a CsvWriter holds its writer");
        let mut out = match inner.into_inner() {
            Ok(out) => out,
            Err(e) => {
                let error = io::Error::new(e.error().kind(), e.error().to_string());
                self.inner = Some(e.into_inner());
                return Err(error.into());
            }
        };
        let result = f(&mut out);
        self.inner = Some(builder(self.numeric).from_writer(out));
        result
    }

    /// One number of the current row, as [`Num`].
    pub fn number(&mut self, v: f64) -> io::Result<()> {
        let s = self.num.format(v);
        self.inner
            .as_mut()
            .expect("a CsvWriter holds its writer")
            .write_field(s)
            .map_err(io::Error::from)
    }

    /// A number, or an empty cell for `None` and non-finite values.
    pub fn finite_or_empty(&mut self, v: Option<f64>) -> io::Result<()> {
        match v {
            Some(x) if x.is_finite() => self.number(x),
            _ => self.text(""),
        }
    }

    /// Numbers of the current row.
    pub fn numbers(&mut self, values: &[f64]) -> io::Result<()> {
        for &v in values {
            self.number(v)?;
        }
        Ok(())
    }

    /// Ends the current row.
    pub fn end_row(&mut self) -> io::Result<()> {
        self.csv()
            .write_record(None::<&[u8]>)
            .map_err(io::Error::from)
    }

    /// A whole row of numbers.
    pub fn number_row(&mut self, values: &[f64]) -> io::Result<()> {
        self.numbers(values)?;
        self.end_row()
    }

    /// Writes the buffered rows through to the inner writer.
    pub fn flush(&mut self) -> io::Result<()> {
        self.csv().flush()
    }

    /// The inner writer, after flushing the buffered rows.
    pub fn into_inner(mut self) -> io::Result<W> {
        let inner = self.inner.take().expect("a CsvWriter holds its writer");
        inner.into_inner().map_err(|e| e.into_error())
    }

    /// The inner writer (bytes still buffered here are not in it yet).
    pub fn get_ref(&self) -> &W {
        self.inner
            .as_ref()
            .expect("a CsvWriter holds its writer")
            .get_ref()
    }

    fn csv(&mut self) -> &mut csv::Writer<W> {
        self.inner.as_mut().expect("a CsvWriter holds its writer")
    }
}

/// Why [`CsvWriter::write_blocks`] stopped.
#[derive(Debug)]
pub enum PipeError<E> {
    /// The producer's own error.
    Produce(E),
    /// Writing failed (the rows after the failure were not written).
    Write(io::Error),
}

impl<E> From<io::Error> for PipeError<E> {
    fn from(e: io::Error) -> Self {
        PipeError::Write(e)
    }
}

impl CsvWriter<Vec<u8>> {
    /// A writer into a string.
    pub fn string() -> Self {
        CsvWriter::new(Vec::new())
    }

    /// The text written.
    pub fn finish_string(self) -> String {
        let bytes = self.into_inner().unwrap_or_default();
        String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into())
    }
}

/// `v` to `digits` significant digits for a human table: plain from 1e-4 to below 1e6 with the
/// trailing zeros dropped (`89891.4`, `0.0485389`), exponent form outside (`1.20551e-7`); never
/// `-0`. Machine outputs (JSON, CSV) keep every digit ([`show`], [`Num`]).
pub fn significant(v: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { format!("{v}") };
    }
    // The decimal exponent after rounding to `digits` digits (9.999995 becomes 1.00000e1).
    let e: i32 = format!("{v:.*e}", digits - 1)
        .rsplit('e')
        .next()
        .and_then(|x| x.parse().ok())
        .unwrap_or(0);
    let trim = |t: String| {
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    };
    if (-4..6).contains(&e) {
        let decimals = (digits as i32 - 1 - e).max(0) as usize;
        trim(format!("{v:.decimals$}"))
    } else {
        let t = format!("{v:.*e}", digits - 1);
        let (m, x) = t.split_once('e').unwrap_or((&t, "0"));
        format!("{}e{x}", trim(m.to_string()))
    }
}

/// `v` with `decimals` decimals (and a `+` on positive values when `signed`), never `-0.000`:
/// a value that rounds to zero is written `0.000` whatever its sign.
pub fn fixed(v: f64, decimals: usize, signed: bool) -> String {
    let s = if signed {
        format!("{v:+.decimals$}")
    } else {
        format!("{v:.decimals$}")
    };
    if s.trim_start_matches(['-', '+'])
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        format!("{:.decimals$}", 0.0)
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(v: f64) {
        assert_eq!(
            NumBuf::new().format(v),
            num_by_fmt(v),
            "{v:e} ({:#x})",
            v.to_bits()
        );
    }

    #[test]
    fn layout_matches_core_fmt_on_edges() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            100.0,
            0.1,
            1e-5,
            -1e-5,
            9.999999999999999e-6,
            1e16,
            9999999999999998.0,
            1e15,
            1.5e-7,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            123456.789,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e100,
            1e-100,
            2.0f64.powi(53),
            2.0f64.powi(60),
        ] {
            check(v);
            check(-v);
            check(f64::from_bits(v.to_bits().wrapping_add(1)));
            check(f64::from_bits(v.to_bits().wrapping_sub(1)));
        }
    }

    #[test]
    fn layout_matches_core_fmt_on_random_bits_and_decimals() {
        // A fixed xorshift: every exponent, and short decimals of every magnitude.
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..200_000 {
            check(f64::from_bits(next()));
            // Mantissas with many trailing zero bits: short dyadic values, where ties live.
            let r = next();
            let cleared = (r & ((1u64 << 52) - 1)) & !((1u64 << (r >> 58)) - 1);
            let biased = (next() % 2046 + 1) << 52;
            check(f64::from_bits(biased | cleared));
            let digits = (next() % 1_000_000) as f64;
            let exp = (next() % 60) as i32 - 30;
            check(digits * 10f64.powi(exp));
        }
    }

    #[test]
    fn significant_digits_for_tables() {
        assert_eq!(significant(89891.40014132966, 6), "89891.4");
        assert_eq!(significant(1205.5073185979961, 6), "1205.51");
        assert_eq!(significant(0.04853890675455816, 6), "0.0485389");
        assert_eq!(significant(3099.999999999999, 6), "3100");
        assert_eq!(significant(9.999995, 6), "10");
        assert_eq!(significant(999999.7, 6), "1e6");
        assert_eq!(significant(1.2055073e-7, 6), "1.20551e-7");
        assert_eq!(significant(-0.00012345678, 3), "-0.000123");
        assert_eq!(significant(0.0, 6), "0");
        assert_eq!(significant(-2.5e9, 6), "-2.5e9");
        // Every value read back is within half a unit of its last digit.
        for v in [123.456789, 0.000987654321, 5.5e-12, 7.77e13, 1.0 / 3.0] {
            let back: f64 = significant(v, 6).parse().unwrap();
            assert!(((back - v) / v).abs() <= 5e-6, "{v} -> {back}");
        }
    }

    #[test]
    fn ties_round_as_core_fmt() {
        // 2^-25 = 2.98023223876953125e-8: zmij rounds the tie to even (…312), core::fmt up (…313).
        check(2f64.powi(-25));
        // A tie at 2^50 scale: exactly representable (f64 spacing there is 0.25), so the
        // literal's "excessive" digits are the point.
        #[allow(clippy::excessive_precision)]
        check(1658206780088562.25);
        assert!(may_tie(2f64.powi(-25)));
        assert!(!may_tie(0.5) && !may_tie(100.0) && !may_tie(0.1));
    }

    #[test]
    fn csv_rows_of_numbers_match_the_csv_crate() {
        // Values of every layout (fixed, exponent, integers, ties, signs, zero, subnormal,
        // non-finite), in rows of several widths, both quoting styles.
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            -2.5,
            1e-5,
            9.99e-6,
            1e16,
            1.5e300,
            5e-324,
            2f64.powi(-25),
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            std::f64::consts::PI,
        ];
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..2000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            values.push(f64::from_bits(x));
        }
        for width in [1, 3, 7] {
            let n = values.len() / width * width;
            for numeric in [false, true] {
                let make = |w: Vec<u8>| match numeric {
                    true => CsvWriter::numeric(w),
                    false => CsvWriter::new(w),
                };
                let mut by_row = make(Vec::new());
                for row in values[..n].chunks(width) {
                    by_row.number_row(row).unwrap();
                }
                let mut by_block = make(Vec::new());
                by_block.number_rows(&values[..n], width).unwrap();
                assert_eq!(
                    by_block.into_inner().unwrap(),
                    by_row.into_inner().unwrap(),
                    "width {width}, numeric {numeric}"
                );
            }
        }
    }

    #[test]
    fn csv_rows() {
        let mut w = CsvWriter::string();
        w.text_row(["a", "b,c"]).unwrap();
        w.text("x").unwrap();
        w.number(1e-7).unwrap();
        w.finite_or_empty(None).unwrap();
        w.end_row().unwrap();
        w.number_row(&[1.0, 0.5]).unwrap();
        assert_eq!(w.finish_string(), "a,\"b,c\"\nx,1e-7,\n1,0.5\n");
    }
}

#[cfg(test)]
mod fixed_tests {
    use super::fixed;

    #[test]
    fn no_minus_zero() {
        assert_eq!(fixed(-0.00004, 4, true), "0.0000");
        assert_eq!(fixed(-0.0004, 3, false), "0.000");
        assert_eq!(fixed(0.00004, 4, true), "0.0000");
        assert_eq!(fixed(-0.0006, 3, false), "-0.001");
        assert_eq!(fixed(0.25, 2, true), "+0.25");
        assert_eq!(fixed(-0.0, 1, false), "0.0");
    }
}
