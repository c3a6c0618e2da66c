//! Long numeric tables on every core: each thread computes a block of rows and formats it into
//! bytes of its own; the blocks are written in grid order ([`CsvWriter::write_blocks`]).
//!
//! A block passes two turns, in block order: the carry ([`RowBlocks::pass_on`], e.g. the phase
//! unwrapping, which needs the block before it) and the write. Everything else (the rows, their
//! formatting) runs on whichever thread claimed the block, so both cores compute and format while
//! one of them writes; memory stays that of a few blocks a thread, whatever the table's length.
use std::io::{self, Write};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError};

use super::{number_block_into, CsvWriter, PipeError};

/// A table of numbers computed a block of rows at a time, each block on its own but for what
/// [`RowBlocks::pass_on`] hands on in block order.
pub trait RowBlocks: Sync {
    /// A thread's own state (its plan, its buffers).
    type Worker: Send;
    /// What the blocks hand on in order (the last phases of an unwrapping).
    type Carry: Send;
    /// Why a block could not be computed.
    type Error: Send;

    /// Numbers a row.
    fn width(&self) -> usize;
    /// Number of blocks.
    fn blocks(&self) -> usize;
    /// A worker for one thread.
    fn worker(&self) -> Self::Worker;
    /// The carry before the first block.
    fn carry(&self) -> Self::Carry;
    /// Whether [`RowBlocks::pass_on`] does anything (when it does not, its turn is skipped).
    fn ordered(&self) -> bool;
    /// Appends the rows of block `k` to `rows`; on an error, only the rows before the failing one.
    fn rows(
        &self,
        worker: &mut Self::Worker,
        k: usize,
        rows: &mut Vec<f64>,
    ) -> Result<(), Self::Error>;
    /// Called on every block's rows in block order, after [`RowBlocks::rows`].
    fn pass_on(&self, carry: &mut Self::Carry, rows: &mut [f64]);
}

/// A state that the blocks take in turn: block `k` waits until blocks `0..k` have had it.
struct Turn<S> {
    state: Mutex<(usize, S)>,
    next: Condvar,
}

/// Block `k`'s hold of a [`Turn`]: dropping it (after the work, or on a panic's way out) passes
/// the turn to block `k + 1`.
struct Held<'a, S> {
    guard: MutexGuard<'a, (usize, S)>,
    next: &'a Condvar,
}

impl<S> Drop for Held<'_, S> {
    fn drop(&mut self) {
        self.guard.0 += 1;
        self.next.notify_all();
    }
}

impl<S> Turn<S> {
    fn new(state: S) -> Self {
        Turn {
            state: Mutex::new((0, state)),
            next: Condvar::new(),
        }
    }

    /// Runs `f` on the state in block `k`'s turn, then passes the turn on.
    fn take<R>(&self, k: usize, f: impl FnOnce(&mut S) -> R) -> R {
        let mut guard = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        while guard.0 != k {
            guard = self
                .next
                .wait(guard)
                .unwrap_or_else(PoisonError::into_inner);
        }
        let mut held = Held {
            guard,
            next: &self.next,
        };
        f(&mut held.guard.1)
    }

    fn into_inner(self) -> S {
        self.state
            .into_inner()
            .unwrap_or_else(PoisonError::into_inner)
            .1
    }
}

/// The writing end: the output, the observer of the rows and the first failure.
struct Out<'w, W, O, E> {
    out: &'w mut W,
    observe: O,
    failed: Option<PipeError<E>>,
}

/// What the threads share.
struct Shared<'w, T: RowBlocks, W, O> {
    table: &'w T,
    claimed: AtomicUsize,
    stop: AtomicBool,
    carry: Turn<T::Carry>,
    out: Turn<Out<'w, W, O, T::Error>>,
}

/// A block claimed by a thread. Dropped before both its turns were taken (a panic on the way),
/// it takes them empty-handed and marks the table failed, so that no thread waits for it forever.
struct Claim<'s, 'w, T: RowBlocks, W, O> {
    k: usize,
    shared: &'s Shared<'w, T, W, O>,
    carried: bool,
    written: bool,
}

impl<T: RowBlocks, W, O> Drop for Claim<'_, '_, T, W, O> {
    fn drop(&mut self) {
        if self.written {
            return;
        }
        self.shared.stop.store(true, Ordering::Relaxed);
        if !self.carried && self.shared.table.ordered() {
            self.shared.carry.take(self.k, |_| ());
        }
        self.shared.out.take(self.k, |o| {
            o.failed.get_or_insert_with(|| {
                PipeError::Write(io::Error::other("a thread of the CSV writer failed"))
            });
        });
    }
}

impl<T: RowBlocks, W: Write, O: FnMut(&[f64])> Shared<'_, T, W, O> {
    /// One thread: claims blocks until none is left or the table failed.
    fn work(&self) {
        let (width, blocks) = (self.table.width(), self.table.blocks());
        let mut worker = self.table.worker();
        let (mut rows, mut bytes) = (Vec::new(), Vec::new());
        while !self.stop.load(Ordering::Relaxed) {
            let k = self.claimed.fetch_add(1, Ordering::Relaxed);
            if k >= blocks {
                break;
            }
            let mut claim = Claim {
                k,
                shared: self,
                carried: false,
                written: false,
            };
            rows.clear();
            let produced = self.table.rows(&mut worker, k, &mut rows);
            if self.table.ordered() {
                self.carry.take(k, |c| {
                    claim.carried = true;
                    self.table.pass_on(c, &mut rows)
                });
            }
            let n = number_block_into(&rows, width, &mut bytes);
            self.out.take(k, |o| {
                claim.written = true;
                self.write(o, &bytes[..n], &rows, produced)
            });
        }
    }

    /// Block `k`'s turn to write: its bytes, its rows to the observer, its error if it had one.
    fn write(
        &self,
        o: &mut Out<'_, W, O, T::Error>,
        bytes: &[u8],
        rows: &[f64],
        produced: Result<(), T::Error>,
    ) {
        if o.failed.is_some() {
            return;
        }
        let failed = match o.out.write_all(bytes) {
            Err(e) => Some(PipeError::Write(e)),
            Ok(()) => {
                rows.chunks_exact(self.table.width())
                    .for_each(|row| (o.observe)(row));
                produced.err().map(PipeError::Produce)
            }
        };
        if failed.is_some() {
            o.failed = failed;
            self.stop.store(true, Ordering::Relaxed);
        }
    }
}

impl<W: Write + Send> CsvWriter<W> {
    /// Every row of `table`, computed, formatted and written on every thread of rayon's pool
    /// (blocks claimed in turn, each computed and formatted by its thread, written in block
    /// order): the bytes of [`CsvWriter::number_rows`] on all the rows in order, in the memory of
    /// a few blocks a thread. `observe` sees every written row, in order. The first failure in
    /// block order stops the table: a block's error after its good rows were written
    /// ([`PipeError::Produce`]) or a failed write ([`PipeError::Write`], nothing after it written).
    pub fn write_blocks<T: RowBlocks>(
        &mut self,
        table: &T,
        observe: impl FnMut(&[f64]) + Send,
    ) -> Result<(), PipeError<T::Error>> {
        self.write_blocks_on(table, rayon::current_num_threads(), observe)
    }

    /// [`CsvWriter::write_blocks`] on `threads` threads.
    fn write_blocks_on<T: RowBlocks>(
        &mut self,
        table: &T,
        threads: usize,
        observe: impl FnMut(&[f64]) + Send,
    ) -> Result<(), PipeError<T::Error>> {
        let threads = threads.max(1);
        self.with_inner(|out| {
            let shared = Shared {
                table,
                claimed: AtomicUsize::new(0),
                stop: AtomicBool::new(false),
                carry: Turn::new(table.carry()),
                out: Turn::new(Out {
                    out,
                    observe,
                    failed: None,
                }),
            };
            std::thread::scope(|scope| {
                for _ in 1..threads {
                    // A thread that cannot start leaves its blocks to the others.
                    let _ = std::thread::Builder::new().spawn_scoped(scope, || shared.work());
                }
                shared.work();
            });
            match shared.out.into_inner().failed {
                Some(e) => Err(e),
                None => Ok(()),
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows `[i, √i·c, running sum of i]` with `c` varying over every layout (the sum is the carry),
    /// blocks of uneven lengths; an error at row `fail` (its index in the table).
    struct Table {
        lengths: Vec<usize>,
        fail: Option<usize>,
        ordered: bool,
    }

    impl Table {
        fn start(&self, k: usize) -> usize {
            self.lengths[..k].iter().sum()
        }

        fn value(i: usize) -> f64 {
            let scale = [1.0, -1e-7, 3e17, 0.5, f64::MIN_POSITIVE, 2f64.powi(-25)];
            (i as f64).sqrt() * scale[i % scale.len()]
        }
    }

    impl RowBlocks for Table {
        type Worker = usize;
        type Carry = f64;
        type Error = usize;

        fn width(&self) -> usize {
            3
        }
        fn blocks(&self) -> usize {
            self.lengths.len()
        }
        fn worker(&self) -> usize {
            0
        }
        fn carry(&self) -> f64 {
            0.0
        }
        fn ordered(&self) -> bool {
            self.ordered
        }
        fn rows(&self, calls: &mut usize, k: usize, rows: &mut Vec<f64>) -> Result<(), usize> {
            *calls += 1;
            let start = self.start(k);
            for i in start..start + self.lengths[k] {
                if self.fail == Some(i) {
                    return Err(i);
                }
                rows.extend([i as f64, Table::value(i), 0.0]);
            }
            Ok(())
        }
        fn pass_on(&self, sum: &mut f64, rows: &mut [f64]) {
            if self.ordered {
                for row in rows.chunks_exact_mut(3) {
                    *sum += row[0];
                    row[2] = *sum;
                }
            }
        }
    }

    /// The rows in order, one at a time, through the csv crate: the oracle.
    fn serial(table: &Table) -> (Vec<u8>, Vec<f64>, Option<usize>) {
        let mut csv = CsvWriter::numeric(Vec::new());
        let (mut rows, mut sum) = (Vec::new(), 0.0);
        let mut error = None;
        for k in 0..table.blocks() {
            let mut block = Vec::new();
            let produced = table.rows(&mut 0, k, &mut block);
            table.pass_on(&mut sum, &mut block);
            for row in block.chunks_exact(3) {
                csv.number_row(row).unwrap();
            }
            rows.extend(block);
            if let Err(i) = produced {
                error = Some(i);
                break;
            }
        }
        (csv.into_inner().unwrap(), rows, error)
    }

    fn parallel(table: &Table, threads: usize) -> (Vec<u8>, Vec<f64>, Option<usize>) {
        let mut csv = CsvWriter::numeric(Vec::new());
        let mut seen = Vec::new();
        let r = csv.write_blocks_on(table, threads, |row| seen.extend_from_slice(row));
        let error = match r {
            Ok(()) => None,
            Err(PipeError::Produce(i)) => Some(i),
            Err(PipeError::Write(e)) => panic!("{e}"),
        };
        (csv.into_inner().unwrap(), seen, error)
    }

    fn tables() -> Vec<Table> {
        let lengths = vec![7, 1, 300, 64, 0, 5, 128, 33, 1000, 2];
        let mut all = Vec::new();
        for ordered in [false, true] {
            for fail in [None, Some(0), Some(7), Some(400), Some(1539)] {
                all.push(Table {
                    lengths: lengths.clone(),
                    fail,
                    ordered,
                });
            }
        }
        all.push(Table {
            lengths: Vec::new(),
            fail: None,
            ordered: true,
        });
        all
    }

    #[test]
    fn blocks_on_any_number_of_threads_write_the_serial_bytes() {
        for table in tables() {
            let expected = serial(&table);
            for threads in [1, 2, 3, 8] {
                // Repeated: the threads interleave differently each time.
                for _ in 0..20 {
                    let got = parallel(&table, threads);
                    assert!(
                        got == expected,
                        "{threads} threads, fail {:?}, ordered {}",
                        table.fail,
                        table.ordered
                    );
                }
            }
        }
    }

    /// Accepts `limit` bytes, then fails every write.
    struct Full {
        bytes: Vec<u8>,
        limit: usize,
    }

    impl Write for Full {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.bytes.len() + buf.len() > self.limit {
                return Err(io::Error::new(io::ErrorKind::StorageFull, "full"));
            }
            self.bytes.extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_failed_write_stops_the_table_with_nothing_after_it() {
        let table = Table {
            lengths: vec![50; 40],
            fail: None,
            ordered: true,
        };
        let (all, _, _) = serial(&table);
        for threads in [1, 2, 4] {
            let mut csv = CsvWriter::numeric(Full {
                bytes: Vec::new(),
                limit: all.len() / 2,
            });
            let mut seen = 0;
            let r = csv.write_blocks_on(&table, threads, |_| seen += 1);
            assert!(matches!(r, Err(PipeError::Write(_))), "{threads} threads");
            let written = csv.with_inner(|w| io::Result::Ok(w.bytes.clone())).unwrap();
            // Whole blocks from the start, the rows observed exactly those written.
            assert!(all.starts_with(&written) && written.len() <= all.len() / 2);
            assert_eq!(written.iter().filter(|&&b| b == b'\n').count(), seen);
            assert_eq!(seen % 50, 0);
        }
    }
}
