//! Outputs that are never half-written and never destroy what they should not.
//!
//! - [`OutputPath::new`] validates a `--out`-like flag when the command starts, before any work:
//!   the parent directory exists, the path is not a directory, an existing entry (a regular file,
//!   a symbolic link, even a dangling one) needs `--force`. A **special file** (a character or block
//!   device, a FIFO) at the path, or reached through a symbolic link, is written through directly
//!   like a shell redirection (`--out /dev/null` works without `--force`) and never renamed over; a
//!   socket is refused.
//! - [`OutputPath::create`] opens a fresh temporary file `.<name>.tmp-<pid>` (a shorter name when
//!   that one would exceed the file-name limit) in the directory of the destination (of the link's
//!   target for a symbolic link to a file, so the link stays a link) and registers it;
//!   [`TempFile::commit`] flushes, syncs and publishes it: without `--force` by a hard link that
//!   fails if the destination appeared meanwhile (a concurrent writer loses cleanly with exit 2),
//!   with `--force` by a rename. Dropping an uncommitted [`TempFile`] (an error on the way) removes it.
//! - [`write_report_dir`]: `ride paper`'s report directory, with a manifest of what ride wrote
//!   ([`MANIFEST_NAME`]); an existing directory is replaced only when everything in it is listed in
//!   its manifest, never when it holds anything else (see [`check_report_dir`]).
//! - [`install_interrupt_handler`]: SIGINT, SIGTERM or SIGHUP removes every registered temporary
//!   file or directory and exits with status 130. Every write into a registered temporary and
//!   every publication happen under the registry's lock, so an interrupt sees either the temporary
//!   (and removes it) or the finished output (and leaves it), never a half-removed temporary that
//!   the writer fills again.
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Mutex};
use std::thread::JoinHandle;

use sha2::{Digest, Sha256};

use crate::common::{show_path, CliError, CliResult};

/// Exit status of an interrupted run.
pub const INTERRUPTED_STATUS: i32 = 130;

/// Temporary files and directories that an interrupt must remove.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|p| p.into_inner())
}

fn remove_path(p: &Path) {
    match std::fs::symlink_metadata(p) {
        Ok(m) if m.is_dir() => {
            let _ = std::fs::remove_dir_all(p);
        }
        Ok(_) => {
            let _ = std::fs::remove_file(p);
        }
        Err(_) => {}
    }
}

/// Installs the handler of SIGINT (Ctrl-C), SIGTERM and SIGHUP: remove every pending temporary
/// output, say so on stderr, exit with [`INTERRUPTED_STATUS`]. The handler keeps the registry's
/// lock until the process ends, so no writer can fill a temporary again after it was removed.
pub fn install_interrupt_handler() {
    // Failing to install (a handler already set) only loses the clean-up, never an output.
    let _ = ctrlc::set_handler(|| {
        let list = pending();
        for p in list.iter() {
            remove_path(p);
        }
        crate::common::say(&format!(
            "ride: interrupted; {} temporary output(s) removed, no output was written",
            list.len()
        ));
        std::process::exit(INTERRUPTED_STATUS);
    });
}

/// Unregisters a temporary path (it was published or removed).
fn unregister(path: &Path) {
    pending().retain(|p| p != path);
}

/// Runs `f` (a step that publishes `tmp`) and unregisters `tmp`, both under the registry's lock.
fn publish<T>(tmp: &Path, f: impl FnOnce() -> T) -> T {
    let mut list = pending();
    let r = f();
    list.retain(|p| p != tmp);
    r
}

/// The longest file name most file systems take (NAME_MAX), bytes.
const NAME_MAX: usize = 255;

/// A temporary name beside `path` in its directory: `.<name>.tmp-<pid>-<n>`, or `.ride-<pid>-<n>.tmp`
/// when the long form would exceed [`NAME_MAX`] (a long `--out` name must still work).
fn temporary_path(path: &Path) -> PathBuf {
    sibling(path, "tmp")
}

/// `.<name>.<tag>-<pid>-<n>` beside `path` (or the short form), unique within the process.
fn sibling(path: &Path, tag: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let pid = std::process::id();
    let dir = parent_dir(path);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let long = format!(".{name}.{tag}-{pid}-{n}");
    if long.len() <= NAME_MAX {
        dir.join(long)
    } else {
        dir.join(format!(".ride-{pid}-{n}.{tag}"))
    }
}

fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// What is at an output path when the command starts.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Existing {
    /// Nothing: the file is created.
    Nothing,
    /// A regular file (or a symbolic link to one, or a dangling link): replaced only with `--force`.
    File,
    /// A device or FIFO (directly or through a link): written through, never replaced.
    Special,
}

#[cfg(unix)]
fn is_socket(m: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::FileTypeExt;
    m.file_type().is_socket()
}

#[cfg(not(unix))]
fn is_socket(_: &std::fs::Metadata) -> bool {
    false
}

/// A validated output destination (see the module documentation).
#[derive(Debug, Clone)]
pub struct OutputPath {
    flag: &'static str,
    /// The path as given (for messages).
    path: PathBuf,
    /// Where the file is published: the path itself, or the target of a symbolic link to a file.
    target: PathBuf,
    existing: Existing,
    force: bool,
}

impl OutputPath {
    /// Checks `path` given to `flag` (see the module documentation).
    pub fn new(flag: &'static str, path: &Path, force: bool) -> CliResult<Self> {
        let shown = show_path(path);
        if path.file_name().is_none() || path.as_os_str().to_string_lossy().ends_with('/') {
            return Err(CliError::input(format!(
                "{flag} {shown}: not a file name; give a path like out/result.csv"
            )));
        }
        let (existing, target) = match std::fs::symlink_metadata(path) {
            Err(_) => (Existing::Nothing, path.to_path_buf()),
            Ok(link) => match std::fs::metadata(path) {
                // A dangling symbolic link: replacing it needs --force like a file.
                Err(_) => (Existing::File, path.to_path_buf()),
                Ok(m) if m.is_dir() => {
                    return Err(CliError::input(format!(
                        "{flag} {shown}: is a directory; give a file name inside it"
                    )))
                }
                Ok(m) if is_socket(&m) => {
                    return Err(CliError::input(format!(
                        "{flag} {shown}: is a socket; give a regular file, a FIFO or a device"
                    )))
                }
                Ok(m) if !m.is_file() => (Existing::Special, path.to_path_buf()),
                Ok(_) if link.file_type().is_symlink() => {
                    let target = std::fs::canonicalize(path).map_err(|e| {
                        CliError::input(format!(
                            "{flag} {shown}: cannot resolve the symbolic link: {e}"
                        ))
                    })?;
                    (Existing::File, target)
                }
                Ok(_) => (Existing::File, path.to_path_buf()),
            },
        };
        if existing == Existing::File && !force {
            return Err(CliError::input(format!(
                "{flag} {shown}: the file exists; add --force to replace it"
            )));
        }
        if existing != Existing::Special {
            let dir = parent_dir(&target);
            if !dir.is_dir() {
                return Err(CliError::input(format!(
                    "{flag} {shown}: the directory {} does not exist; create it first",
                    show_path(&dir)
                )));
            }
        }
        Ok(OutputPath {
            flag,
            path: path.to_path_buf(),
            target,
            existing,
            force,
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

    /// Opens the registered temporary file (or the special file itself).
    pub fn create(&self) -> CliResult<TempFile> {
        let fail = |e: io::Error, what: &Path| {
            CliError::failure(format!(
                "{} {}: cannot create {}: {e}",
                self.flag,
                show_path(&self.path),
                show_path(what)
            ))
        };
        if self.existing == Existing::Special {
            let f = OpenOptions::new()
                .write(true)
                .open(&self.target)
                .map_err(|e| fail(e, &self.target))?;
            return Ok(TempFile {
                out: self.clone(),
                tmp: None,
                syncer: None,
                writer: Some(BufWriter::with_capacity(1 << 16, f)),
            });
        }
        let mut list = pending();
        // A fresh name: never open something that is already there (a stale temporary, a link).
        for _ in 0..16 {
            let tmp = temporary_path(&self.target);
            match OpenOptions::new().write(true).create_new(true).open(&tmp) {
                Ok(f) => {
                    list.push(tmp.clone());
                    return Ok(TempFile {
                        out: self.clone(),
                        tmp: Some(tmp),
                        syncer: Syncer::new(&f),
                        writer: Some(BufWriter::with_capacity(1 << 16, f)),
                    });
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(fail(e, &tmp)),
            }
        }
        Err(fail(
            io::Error::new(io::ErrorKind::AlreadyExists, "no free temporary name"),
            &self.target,
        ))
    }

    /// Writes `contents` through a temporary file and its publication.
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
            if a.target == b.target && a.existing != Existing::Special {
                return Err(CliError::input(format!(
                    "{} {}: the same file as {} {}; give two different files",
                    a.flag,
                    show_path(&a.path),
                    b.flag,
                    show_path(&b.path)
                )));
            }
        }
    }
    Ok(())
}

/// Publishes `tmp` at `dest` without replacing anything: a hard link fails if `dest` exists.
/// Where the file system has no hard links, an existence check and a rename (racy, but the best
/// such a file system allows).
fn publish_noreplace(tmp: &Path, dest: &Path) -> io::Result<()> {
    match std::fs::hard_link(tmp, dest) {
        Ok(()) => {
            let _ = std::fs::remove_file(tmp);
            Ok(())
        }
        Err(e) if e.kind() == io::ErrorKind::AlreadyExists => Err(e),
        Err(_) => {
            if std::fs::symlink_metadata(dest).is_ok() {
                Err(io::Error::from(io::ErrorKind::AlreadyExists))
            } else {
                std::fs::rename(tmp, dest)
            }
        }
    }
}

/// An output file being written; [`TempFile::commit`] publishes it, dropping it removes it.
pub struct TempFile {
    out: OutputPath,
    /// The registered temporary (`None` when writing through a special file).
    tmp: Option<PathBuf>,
    /// The temporary's background syncs (`None` for a special file).
    syncer: Option<Syncer>,
    writer: Option<BufWriter<File>>,
}

/// Bytes written into a temporary file between two of its background syncs.
const SYNC_EVERY_BYTES: u64 = 8 << 20;

/// Syncs a temporary file to the disk on a thread of its own while it is written (`sync_data`
/// every [`SYNC_EVERY_BYTES`], on a clone of its handle), so that the sync before publication
/// ([`TempFile::commit`]) finds little left to write: the same durability, without waiting for
/// all of a long CSV's pages at the end (≈ 20 ms for 37 MB on the development machine). A failed
/// background sync fails the commit (a write-back error is reported to one sync only).
struct Syncer {
    file: File,
    unsynced: u64,
    running: Option<(mpsc::Sender<()>, JoinHandle<io::Result<()>>)>,
}

impl Syncer {
    /// `None` when the handle cannot be cloned (the commit's sync then does all the work).
    fn new(file: &File) -> Option<Syncer> {
        Some(Syncer {
            file: file.try_clone().ok()?,
            unsynced: 0,
            running: None,
        })
    }

    /// Counts `n` bytes written; asks for a sync every [`SYNC_EVERY_BYTES`] (starting the
    /// thread at the first).
    fn wrote(&mut self, n: usize) {
        self.unsynced += n as u64;
        if self.unsynced < SYNC_EVERY_BYTES {
            return;
        }
        self.unsynced = 0;
        if self.running.is_none() {
            let (tx, rx) = mpsc::channel::<()>();
            let Ok(file) = self.file.try_clone() else {
                return;
            };
            let thread = std::thread::Builder::new().spawn(move || {
                while rx.recv().is_ok() {
                    // Requests that piled up during a sync are served by the next one.
                    while rx.try_recv().is_ok() {}
                    file.sync_data()?;
                }
                Ok(())
            });
            match thread {
                Ok(t) => self.running = Some((tx, t)),
                Err(_) => return,
            }
        }
        if let Some((tx, _)) = &self.running {
            let _ = tx.send(());
        }
    }

    /// Waits for the syncs asked for; the first failure.
    fn finish(self) -> io::Result<()> {
        match self.running {
            None => Ok(()),
            Some((tx, thread)) => {
                drop(tx);
                thread
                    .join()
                    .unwrap_or_else(|_| Err(io::Error::other("the sync thread failed")))
            }
        }
    }
}

impl TempFile {
    /// The failure of writing this output.
    pub fn error(&self, e: io::Error) -> CliError {
        CliError::failure(format!(
            "{} {}: cannot write: {e}; nothing was written",
            self.out.flag,
            show_path(&self.out.path)
        ))
    }

    /// Flushes, syncs and publishes the temporary file onto the destination.
    pub fn commit(mut self) -> CliResult {
        let writer = self.writer.take().expect("a TempFile is committed once");
        let Some(tmp) = self.tmp.take() else {
            return writer
                .into_inner()
                .map_err(|e| e.into_error())
                .map(drop)
                .map_err(|e| self.error(e));
        };
        let synced = self.syncer.take().map_or(Ok(()), Syncer::finish);
        let result = writer
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|f| synced.and_then(|()| f.sync_all()));
        if let Err(e) = result {
            remove_path(&tmp);
            unregister(&tmp);
            return Err(self.error(e));
        }
        let dest = &self.out.target;
        let published = publish(&tmp, || {
            let r = if self.out.force {
                std::fs::rename(&tmp, dest)
            } else {
                publish_noreplace(&tmp, dest)
            };
            if r.is_err() {
                remove_path(&tmp);
            }
            r
        });
        published.map_err(|e| {
            if e.kind() == io::ErrorKind::AlreadyExists {
                CliError::input(format!(
                    "{} {}: the file appeared while ride was running (another process wrote it); \
                     nothing was replaced; add --force to replace it",
                    self.out.flag,
                    show_path(&self.out.path)
                ))
            } else {
                self.error(e)
            }
        })
    }
}

impl Write for TempFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.writer.as_mut().expect("not committed").write(buf)?;
        if let Some(s) = self.syncer.as_mut() {
            s.wrote(n);
        }
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer.as_mut().expect("not committed").flush()
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if let Some(tmp) = self.tmp.take() {
            self.writer.take();
            remove_path(&tmp);
            unregister(&tmp);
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

/// Reads a whole input file given to `flag`, at most `limit` bytes: any file type (a FIFO or
/// `/dev/zero` too) is read only up to the limit and then refused, so an endless input cannot
/// exhaust memory. Bad input (missing, unreadable, too long, not UTF-8) is exit 2.
pub fn read_input(flag: &str, path: &Path, limit: usize, what: &str) -> CliResult<String> {
    let shown = show_path(path);
    let file = File::open(path)
        .map_err(|e| CliError::input(format!("{flag} {shown}: cannot read the file: {e}")))?;
    if file.metadata().map(|m| m.is_dir()).unwrap_or(false) {
        return Err(CliError::input(format!(
            "{flag} {shown}: is a directory; give a {what}"
        )));
    }
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| CliError::input(format!("{flag} {shown}: cannot read the file: {e}")))?;
    if bytes.len() > limit {
        return Err(CliError::input(format!(
            "{flag} {shown}: more than {limit} bytes; a {what} may have at most {limit}"
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        CliError::input(format!(
            "{flag} {shown}: not UTF-8 text (byte {}); give a {what}",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// The manifest `ride paper` writes into its report directory: what ride wrote there.
pub const MANIFEST_NAME: &str = "ride-manifest.json";

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The manifest's text for `files` (relative path → contents).
fn manifest_text(command: &str, files: &[(String, String)]) -> String {
    let list: Vec<serde_json::Value> = files
        .iter()
        .map(|(name, text)| {
            serde_json::json!({"path": name, "bytes": text.len(), "sha256": sha256_hex(text.as_bytes())})
        })
        .collect();
    let v = serde_json::json!({
        "written_by": format!("ride {} {command}", env!("CARGO_PKG_VERSION")),
        "note": "ride replaces this directory only when everything in it is listed here",
        "files": list,
    });
    serde_json::to_string_pretty(&v).expect("JSON of plain values") + "\n"
}

/// The listed files of a manifest (path → sha256), or `None` when there is no readable manifest.
fn read_manifest(dir: &Path) -> Option<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(dir.join(MANIFEST_NAME)).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v.get("files")?
        .as_array()?
        .iter()
        .map(|f| {
            Some((
                f.get("path")?.as_str()?.to_string(),
                f.get("sha256")?.as_str()?.to_string(),
            ))
        })
        .collect()
}

/// Every entry under `dir` that is not a listed, unmodified file of its manifest (modified ones
/// are allowed with `force`): what replacing `dir` would destroy. Directories that only hold
/// listed files do not count.
fn foreign_entries(dir: &Path, force: bool) -> io::Result<Vec<String>> {
    let listed = read_manifest(dir);
    let mut foreign = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d)? {
            let p = e?.path();
            let rel = p
                .strip_prefix(dir)
                .unwrap_or(&p)
                .to_string_lossy()
                .replace('\\', "/");
            let meta = std::fs::symlink_metadata(&p)?;
            if meta.is_dir() {
                stack.push(p);
                continue;
            }
            if rel == MANIFEST_NAME && listed.is_some() {
                continue;
            }
            let ok = meta.is_file()
                && listed
                    .as_ref()
                    .and_then(|l| l.get(&rel))
                    .is_some_and(|sha| {
                        force || std::fs::read(&p).is_ok_and(|b| sha256_hex(&b) == *sha)
                    });
            if !ok {
                foreign.push(rel);
            }
        }
    }
    foreign.sort();
    Ok(foreign)
}

/// Checks a report directory given to `flag` (before any work, and again just before it is
/// replaced): a missing directory (its parents are created when the report is written), an empty
/// one, or one whose every file is listed unmodified in its [`MANIFEST_NAME`] may be replaced;
/// with `force` also one whose listed files were modified. Anything else is refused even with
/// `force`: replacing it would delete files ride did not write.
pub fn check_report_dir(flag: &str, dir: &Path, force: bool) -> CliResult {
    let shown = show_path(dir);
    if dir.file_name().is_none() {
        return Err(CliError::input(format!(
            "{flag} {shown}: not a directory name; give a path like out/paper"
        )));
    }
    let Ok(meta) = std::fs::symlink_metadata(dir) else {
        return Ok(());
    };
    if !meta.is_dir() {
        return Err(CliError::input(format!(
            "{flag} {shown}: exists and is not a directory; remove it or choose another name"
        )));
    }
    let foreign = foreign_entries(dir, force)
        .map_err(|e| CliError::input(format!("{flag} {shown}: cannot read the directory: {e}")))?;
    if foreign.is_empty() {
        return Ok(());
    }
    let listed = read_manifest(dir).is_some();
    let some: Vec<&str> = foreign.iter().take(3).map(String::as_str).collect();
    let more = if foreign.len() > 3 {
        format!(" and {} more", foreign.len() - 3)
    } else {
        String::new()
    };
    let n = foreign.len();
    let files = if n == 1 { "file" } else { "files" };
    if listed && !force && read_manifest_covers(dir, &foreign) {
        return Err(CliError::input(format!(
            "{flag} {shown}: {n} {files} of the previous report changed since ride wrote them ({}{more}); \
             add --force to replace the report anyway",
            some.join(", ")
        )));
    }
    Err(CliError::input(format!(
        "{flag} {shown}: holds {n} {files} that ride did not write ({}{more}); ride replaces a \
         report directory only when everything in it is listed in its {MANIFEST_NAME}, and never \
         deletes other files, even with --force: choose another directory",
        some.join(", ")
    )))
}

/// True when every one of `entries` is listed in the manifest (they were only modified).
fn read_manifest_covers(dir: &Path, entries: &[String]) -> bool {
    read_manifest(dir).is_some_and(|l| entries.iter().all(|e| l.contains_key(e)))
}

/// Writes `files` (relative path, contents) and their manifest into a registered temporary
/// directory beside `dir`, then swaps it in for `dir` (the old report, if any, is removed after
/// [`check_report_dir`] passed again). The whole sequence holds the registry's lock, so an
/// interrupt leaves either the old directory or the new one, whole, and no temporary.
pub fn write_report_dir(
    flag: &str,
    dir: &Path,
    command: &str,
    files: &[(String, String)],
    force: bool,
) -> CliResult {
    let fail = |e: io::Error, what: &Path| {
        CliError::failure(format!(
            "{flag} {}: cannot write {}: {e}; nothing was replaced",
            show_path(dir),
            show_path(what)
        ))
    };
    // The parent (e.g. out/ of out/paper) is created only now, when there is something to write.
    let parent = parent_dir(dir);
    std::fs::create_dir_all(&parent).map_err(|e| fail(e, &parent))?;
    let tmp = temporary_path(dir);
    let old = sibling(dir, "old");
    let mut list = pending();
    list.push(tmp.clone());
    list.push(old.clone());
    let manifest = manifest_text(command, files);
    let result = (|| {
        std::fs::create_dir(&tmp).map_err(|e| fail(e, &tmp))?;
        for (name, text) in files
            .iter()
            .map(|(n, t)| (n.as_str(), t.as_str()))
            .chain([(MANIFEST_NAME, manifest.as_str())])
        {
            let path = tmp.join(name);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).map_err(|e| fail(e, parent))?;
            }
            std::fs::write(&path, text).map_err(|e| fail(e, &path))?;
        }
        // Someone may have put files into the directory while the report was computed.
        check_report_dir(flag, dir, force)?;
        if std::fs::symlink_metadata(dir).is_ok() {
            std::fs::rename(dir, &old).map_err(|e| fail(e, dir))?;
        }
        std::fs::rename(&tmp, dir).map_err(|e| {
            // Put the old report back.
            if old.exists() {
                let _ = std::fs::rename(&old, dir);
            }
            fail(e, dir)
        })
    })();
    remove_path(&tmp);
    remove_path(&old);
    list.retain(|p| p != &tmp && p != &old);
    result
}
