//! How numbers are written: CSV cells ([`Num`], [`NumBuf`], [`CsvWriter`]) and message values
//! ([`show`]).
//!
//! A CSV number is the shortest decimal that reads back to the same f64 (Schubfach, by the `zmij`
//! crate: ≈ 10 ns a number, against ≈ 60 ns for `core::fmt`'s Grisu/Dragon), laid out as Rust's
//! `Display` lays it out in [1e-5, 1e16) (`0.00001`, `100`, `0.1`, `-0`) and as its `{:e}` outside
//! (`1e16`, `1.5e-7`, `5e-324`); `NaN`, `inf` and `-inf` as Rust writes them. The tests hold the
//! layout to the `core::fmt` oracle ([`num_by_fmt`]) bit for bit.
use std::io;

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
        if may_tie(v) {
            return self.format_by_fmt(v);
        }
        // zmij's fixed range is exactly [1e-5, 1e16) (decimal exponents -5..=15), like ours; it
        // writes integers as `100.0` and exponents as `1e+16`, where Rust writes `100` and `1e16`.
        let large = v.abs() >= 1e16 && v.is_finite();
        let s = self.digits.format(v);
        if large {
            let b = s.as_bytes();
            let plus = b.iter().position(|&c| c == b'+').unwrap_or(b.len());
            let n = b.len() - 1;
            self.out[..plus].copy_from_slice(&b[..plus]);
            self.out[plus..n].copy_from_slice(&b[plus + 1..]);
            // The bytes are ASCII digits, signs, '.' and 'e'.
            return std::str::from_utf8(&self.out[..n]).unwrap_or_default();
        }
        match s.strip_suffix(".0") {
            Some(integer) => integer,
            None => s,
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

/// Whether `v` may lie exactly halfway between two shortest decimals, where `zmij` rounds the
/// last digit to even and `core::fmt` up: only when the exact decimal value of `v` has 17 or 18
/// significant digits (a shortest form has 16 or 17 digits when two of them round-trip, one
/// more for the tie's `5`). Such values (short dyadic fractions like 2⁻²⁵) take `core::fmt`'s path.
#[inline]
fn may_tie(v: f64) -> bool {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 || biased == 0x7ff {
        // Zero, subnormals (hundreds of exact digits), NaN and infinities.
        return false;
    }
    let m = (bits & ((1u64 << 52) - 1)) | (1u64 << 52);
    let tz = m.trailing_zeros();
    let e = biased - 1075 + tz as i32;
    // Most values: an odd 53-bit significand times 2^e with e < -27 has more than 18 digits.
    if !(-27..=60).contains(&e) {
        return false;
    }
    let m = m >> tz;
    const TEN_16: u128 = 10_000_000_000_000_000;
    const TEN_18: u128 = 1_000_000_000_000_000_000;
    if e < 0 {
        // The exact value is m·5^-e·10^e, and m·5^-e is odd: no trailing zeros to strip.
        let n = u128::from(m) * u128::from(POW5[(-e) as usize]);
        (TEN_16..TEN_18).contains(&n)
    } else {
        // An integer m·2^e: strip its trailing decimal zeros.
        let mut n = u128::from(m) << e;
        if n >= TEN_18 * 1000 {
            return false;
        }
        while n % 10 == 0 {
            n /= 10;
        }
        (TEN_16..TEN_18).contains(&n)
    }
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

/// Rows of numbers as the csv crate writes them, straight into bytes: a number (digits, a sign,
/// `.`, `e`, `inf`, `NaN`) never needs quoting, so the record is its fields joined by `,` and
/// ended by `\n` in every quoting style; skipping the csv writer's per-field state machine and
/// its buffer's extra copy halves the cost of a long table. `csv_rows_of_numbers_match_the_csv_crate`
/// holds the bytes to the csv crate's.
fn number_block(block: &[f64], width: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(block.len() * 24);
    let mut num = NumBuf::new();
    for row in block.chunks(width) {
        for (i, &v) in row.iter().enumerate() {
            if i > 0 {
                out.push(b',');
            }
            out.extend_from_slice(num.format(v).as_bytes());
        }
        out.push(b'\n');
    }
    out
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
        let numeric = self.numeric;
        let blocks: Vec<Vec<u8>> = rows
            .par_chunks(ROWS_PER_TASK * width)
            .map(|block| number_block(block, width))
            .collect();
        if blocks.is_empty() {
            return Ok(());
        }
        // The csv writer hands out its inner writer only by value: take it, append the blocks,
        // and wrap it again (at a row boundary, so no state is lost).
        let inner = self.inner.take().expect("a CsvWriter holds its writer");
        let mut out = match inner.into_inner() {
            Ok(out) => out,
            Err(e) => {
                let error = io::Error::new(e.error().kind(), e.error().to_string());
                self.inner = Some(e.into_inner());
                return Err(error);
            }
        };
        let written = blocks.iter().try_for_each(|b| out.write_all(b));
        self.inner = Some(builder(numeric).from_writer(out));
        written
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

/// Why [`CsvWriter::pipe_rows`] stopped.
#[derive(Debug)]
pub enum PipeError<E> {
    /// The producer's own error.
    Produce(E),
    /// Writing failed (the rows after the failure were not written).
    Write(io::Error),
}

/// What [`RowPipe::push`] returns once the writer has failed: stop producing (the writer's error
/// is [`CsvWriter::pipe_rows`]'s).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WriterStopped;

/// The producer's end of [`CsvWriter::pipe_rows`]: rows go into a block, full blocks to the
/// writer thread, which hands the emptied ones back.
pub struct RowPipe {
    block: Vec<f64>,
    capacity: usize,
    full: std::sync::mpsc::SyncSender<Vec<f64>>,
    empty: std::sync::mpsc::Receiver<Vec<f64>>,
}

impl RowPipe {
    /// One row (of the pipe's width).
    pub fn push(&mut self, row: &[f64]) -> std::result::Result<(), WriterStopped> {
        self.block.extend_from_slice(row);
        if self.block.len() < self.capacity {
            return Ok(());
        }
        let next = self
            .empty
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(self.capacity));
        let full = std::mem::replace(&mut self.block, next);
        self.full.send(full).map_err(|_| WriterStopped)
    }
}

impl<W: io::Write + Send> CsvWriter<W> {
    /// Rows of numbers, `width` a row, from `produce` (which pushes them into the [`RowPipe`]),
    /// formatted and written by a second thread ([`CsvWriter::number_rows`], blocks of
    /// `rows_per_block` rows) while `produce` computes the next ones: the bytes of
    /// [`CsvWriter::number_rows`] on all the rows, in constant memory (three blocks). A system
    /// that cannot start the thread is a [`PipeError::Write`].
    pub fn pipe_rows<R, E>(
        &mut self,
        width: usize,
        rows_per_block: usize,
        produce: impl FnOnce(&mut RowPipe) -> std::result::Result<R, E>,
    ) -> std::result::Result<R, PipeError<E>> {
        use std::sync::mpsc;
        let capacity = width.max(1) * rows_per_block.max(1);
        let (full_tx, full_rx) = mpsc::sync_channel::<Vec<f64>>(1);
        let (empty_tx, empty_rx) = mpsc::channel::<Vec<f64>>();
        let mut pipe = RowPipe {
            block: Vec::with_capacity(capacity),
            capacity,
            full: full_tx,
            empty: empty_rx,
        };
        std::thread::scope(|scope| {
            let writer = move || -> io::Result<()> {
                for mut block in full_rx {
                    self.number_rows(&block, width)?;
                    block.clear();
                    let _ = empty_tx.send(block);
                }
                Ok(())
            };
            let handle = std::thread::Builder::new().spawn_scoped(scope, writer);
            let Ok(handle) = handle else {
                return Err(PipeError::Write(io::Error::other(
                    "cannot start the CSV writer's thread",
                )));
            };
            let produced = produce(&mut pipe);
            let RowPipe { block, full, .. } = pipe;
            let last = full.send(block);
            drop(full);
            let written = handle
                .join()
                .unwrap_or_else(|_| Err(io::Error::other("the CSV writer's thread failed")));
            match (written, last, produced) {
                (Err(e), _, _) => Err(PipeError::Write(e)),
                (Ok(()), Err(_), _) => Err(PipeError::Write(io::Error::other(
                    "the CSV writer's thread stopped",
                ))),
                (Ok(()), Ok(()), r) => r.map_err(PipeError::Produce),
            }
        })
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
