//! Outputs that are never half-written: every file goes to a temporary path beside its destination
//! and is renamed when complete; an interrupt removes what is pending; an existing file is replaced
//! only with `--force`.
//!
//! - [`OutputPath::new`] validates a `--out`-like flag when the command starts, before any work:
//!   the parent directory exists, the path is not a directory, an existing file needs `--force`.
//! - [`OutputPath::create`] opens the temporary file `.<name>.tmp-<pid>` in the same directory (so
//!   the rename is atomic) and registers it; [`TempFile::commit`] flushes, syncs and renames it;
//!   dropping an uncommitted [`TempFile`] (an error on the way) removes it.
//! - [`install_interrupt_handler`]: SIGINT, SIGTERM or SIGHUP removes every registered temporary
//!   file or directory and exits with status 130. The rename and the unregistration happen under
//!   the registry's lock, so an interrupt sees either the temporary file (and removes it) or the
//!   finished output (and leaves it).
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::common::{CliError, CliResult};

/// Exit status of an interrupted run.
pub const INTERRUPTED_STATUS: i32 = 130;

/// Temporary files and directories that an interrupt must remove.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|p| p.into_inner())
}

fn remove_path(p: &Path) {
    if p.is_dir() {
        let _ = std::fs::remove_dir_all(p);
    } else {
        let _ = std::fs::remove_file(p);
    }
}

/// Installs the handler of SIGINT (Ctrl-C), SIGTERM and SIGHUP: remove every pending temporary
/// output, say so on stderr, exit with [`INTERRUPTED_STATUS`].
pub fn install_interrupt_handler() {
    // Failing to install (a handler already set) only loses the clean-up, never an output.
    let _ = ctrlc::set_handler(|| {
        let list = pending();
        for p in list.iter() {
            remove_path(p);
        }
        eprintln!(
            "ride: interrupted; {} temporary output(s) removed, no output was written",
            list.len()
        );
        std::process::exit(INTERRUPTED_STATUS);
    });
}

/// Registers a temporary path for removal on interrupt.
pub fn register(path: &Path) {
    pending().push(path.to_path_buf());
}

/// Unregisters a temporary path (it was renamed or removed).
pub fn unregister(path: &Path) {
    pending().retain(|p| p != path);
}

/// Runs `f` (a rename that publishes `tmp`) and unregisters `tmp`, both under the registry's lock.
pub fn publish<T>(tmp: &Path, f: impl FnOnce() -> T) -> T {
    let mut list = pending();
    let r = f();
    list.retain(|p| p != tmp);
    r
}

/// The temporary name `.<name>.tmp-<pid>` beside `path`.
pub fn temporary_path(path: &Path) -> PathBuf {
    let dir = parent_dir(path);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    dir.join(format!(".{name}.tmp-{}", std::process::id()))
}

fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A validated output destination (see the module documentation).
#[derive(Debug, Clone)]
pub struct OutputPath {
    flag: &'static str,
    path: PathBuf,
}

impl OutputPath {
    /// Checks `path` given to `flag`: it names a file (not a directory) in an existing directory,
    /// and an existing file is refused unless `force`.
    pub fn new(flag: &'static str, path: &Path, force: bool) -> CliResult<Self> {
        let shown = path.display();
        if path.file_name().is_none() || path.as_os_str().to_string_lossy().ends_with('/') {
            return Err(CliError::input(format!(
                "{flag} {shown}: not a file name; give a path like out/result.csv"
            )));
        }
        if path.is_dir() {
            return Err(CliError::input(format!(
                "{flag} {shown}: is a directory; give a file name inside it"
            )));
        }
        let dir = parent_dir(path);
        if !dir.is_dir() {
            return Err(CliError::input(format!(
                "{flag} {shown}: the directory {} does not exist; create it first",
                dir.display()
            )));
        }
        if path.exists() && !force {
            return Err(CliError::input(format!(
                "{flag} {shown}: the file exists; add --force to replace it"
            )));
        }
        Ok(OutputPath {
            flag,
            path: path.to_path_buf(),
        })
    }

    /// [`OutputPath::new`] for an optional flag.
    pub fn optional(
        flag: &'static str,
        path: Option<&PathBuf>,
        force: bool,
    ) -> CliResult<Option<Self>> {
        path.map(|p| OutputPath::new(flag, p, force)).transpose()
    }

    /// Opens the registered temporary file.
    pub fn create(&self) -> CliResult<TempFile> {
        let tmp = temporary_path(&self.path);
        register(&tmp);
        match File::create(&tmp) {
            Ok(f) => Ok(TempFile {
                flag: self.flag,
                dest: self.path.clone(),
                tmp,
                writer: Some(BufWriter::with_capacity(1 << 16, f)),
            }),
            Err(e) => {
                unregister(&tmp);
                Err(CliError::failure(format!(
                    "{} {}: cannot create {}: {e}",
                    self.flag,
                    self.path.display(),
                    tmp.display()
                )))
            }
        }
    }

    /// Writes `contents` through a temporary file and a rename.
    pub fn write(&self, contents: &[u8]) -> CliResult {
        let mut f = self.create()?;
        f.write_all(contents).map_err(|e| f.error(e))?;
        f.commit()
    }
}

/// Refuses two outputs of one command that name the same file.
pub fn distinct(outputs: &[Option<&OutputPath>]) -> CliResult {
    let given: Vec<&OutputPath> = outputs.iter().flatten().copied().collect();
    for (i, a) in given.iter().enumerate() {
        for b in &given[..i] {
            if a.path == b.path {
                return Err(CliError::input(format!(
                    "{} {}: the same file as {} {}; give two different files",
                    a.flag,
                    a.path.display(),
                    b.flag,
                    b.path.display()
                )));
            }
        }
    }
    Ok(())
}

/// A temporary output file being written; [`TempFile::commit`] publishes it, dropping it removes it.
pub struct TempFile {
    flag: &'static str,
    dest: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl TempFile {
    /// The failure of writing this output.
    pub fn error(&self, e: io::Error) -> CliError {
        CliError::failure(format!(
            "{} {}: cannot write: {e}; nothing was written",
            self.flag,
            self.dest.display()
        ))
    }

    /// Flushes, syncs and renames the temporary file onto the destination.
    pub fn commit(mut self) -> CliResult {
        let writer = self.writer.take().expect("a TempFile is committed once");
        let result = writer
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|f| f.sync_all())
            .and_then(|()| publish(&self.tmp, || std::fs::rename(&self.tmp, &self.dest)));
        result.map_err(|e| {
            remove_path(&self.tmp);
            unregister(&self.tmp);
            self.error(e)
        })
    }
}

impl Write for TempFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer.as_mut().expect("not committed").write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer.as_mut().expect("not committed").flush()
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            remove_path(&self.tmp);
            unregister(&self.tmp);
        }
    }
}

/// Where a streamed table goes: standard output or a temporary file committed at the end.
pub enum Sink {
    /// Standard output, buffered.
    Stdout(BufWriter<io::Stdout>),
    /// A temporary file.
    File(TempFile),
}

impl Sink {
    /// The file of `out`, or standard output.
    pub fn open(out: Option<&OutputPath>) -> CliResult<Sink> {
        Ok(match out {
            Some(o) => Sink::File(o.create()?),
            None => Sink::Stdout(BufWriter::with_capacity(1 << 16, io::stdout())),
        })
    }

    /// The failure of a write to this sink.
    pub fn error(&self, e: io::Error) -> CliError {
        match self {
            Sink::File(f) => f.error(e),
            Sink::Stdout(_) => stdout_error(e),
        }
    }

    /// Flushes standard output, or commits the file.
    pub fn finish(self) -> CliResult {
        match self {
            Sink::Stdout(mut w) => w.flush().map_err(stdout_error),
            Sink::File(f) => f.commit(),
        }
    }
}

/// The failure of a write to standard output (a closed pipe is [`CliError::broken_pipe`]).
pub fn stdout_error(e: io::Error) -> CliError {
    if e.kind() == io::ErrorKind::BrokenPipe {
        CliError::broken_pipe()
    } else {
        CliError::failure(format!("cannot write to standard output: {e}"))
    }
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self {
            Sink::Stdout(w) => w.write(buf),
            Sink::File(f) => f.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self {
            Sink::Stdout(w) => w.flush(),
            Sink::File(f) => f.flush(),
        }
    }
}

/// Checks a report directory given to `flag` before any work (nothing is created): a missing
/// directory (its parents are created when the report is written), an empty one or one holding
/// `marker` (a previous report of the same command, e.g. `report.md`) may be replaced;
/// anything else (a file, or a directory of other things) needs `force`.
pub fn check_report_dir(flag: &str, dir: &Path, marker: &str, force: bool) -> CliResult {
    let shown = dir.display();
    if dir.file_name().is_none() {
        return Err(CliError::input(format!(
            "{flag} {shown}: not a directory name; give a path like out/paper"
        )));
    }
    if force || !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(CliError::input(format!(
            "{flag} {shown}: exists and is not a directory; add --force to replace it"
        )));
    }
    let empty = std::fs::read_dir(dir)
        .map(|mut d| d.next().is_none())
        .unwrap_or(false);
    if empty || dir.join(marker).is_file() {
        return Ok(());
    }
    Err(CliError::input(format!(
        "{flag} {shown}: exists and does not look like a report of this command (no {marker}); \
         it is replaced as a whole, so add --force if that is what you want"
    )))
}

/// Writes `files` (relative path, contents) into a registered temporary directory beside `dir`,
/// then swaps it in for `dir` (the old one, if any, is removed); both renames happen under the
/// registry's lock, so an interrupt leaves either the old directory or the new one, whole.
pub fn write_dir(flag: &str, dir: &Path, files: &[(String, String)]) -> CliResult {
    let tmp = temporary_path(dir);
    let old = parent_dir(dir).join(format!(
        ".{}.old-{}",
        dir.file_name()
            .map(|f| f.to_string_lossy().to_string())
            .unwrap_or_default(),
        std::process::id()
    ));
    let fail = |e: io::Error, what: &Path| {
        CliError::failure(format!(
            "{flag} {}: cannot write {}: {e}; nothing was replaced",
            dir.display(),
            what.display()
        ))
    };
    // The parent (e.g. out/ of out/paper) is created only now, when there is something to write.
    let parent = parent_dir(dir);
    std::fs::create_dir_all(&parent).map_err(|e| fail(e, &parent))?;
    remove_path(&tmp);
    register(&tmp);
    register(&old);
    let result = (|| {
        for (name, text) in files {
            let path = tmp.join(name);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).map_err(|e| fail(e, parent))?;
            }
            std::fs::write(&path, text).map_err(|e| fail(e, &path))?;
        }
        publish(&tmp, || {
            if dir.exists() {
                std::fs::rename(dir, &old).map_err(|e| fail(e, dir))?;
            }
            std::fs::rename(&tmp, dir).map_err(|e| {
                // Put the old report back.
                if old.exists() {
                    let _ = std::fs::rename(&old, dir);
                }
                fail(e, dir)
            })
        })
    })();
    if result.is_err() {
        remove_path(&tmp);
        unregister(&tmp);
    }
    remove_path(&old);
    unregister(&old);
    result
}
