//! Golden outputs: what the CLI writes, byte for byte, for the runs listed in
//! `tests/golden/cases.txt`. Refactors must leave every manifest unchanged; a change of behaviour
//! re-blesses them (`RIDE_BLESS=1 cargo test --release --test golden`) in a commit that says why.
//!
//! Each run happens in an empty scratch directory; its stdout, its stderr and every file it writes
//! there are recorded in `tests/golden/expected/<name>/MANIFEST` (size and SHA-256 of each, with the
//! repository root and the scratch directory written as `{root}` and `{scratch}`), and the outputs
//! smaller than 64 KiB are kept beside the manifest so that a failure shows the first differing line.
mod common;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

/// Outputs up to this size are stored in full beside the manifest.
const KEEP_BYTES: usize = 64 * 1024;

struct Case {
    name: String,
    /// One or more `ride` invocations, run in order in the same scratch directory.
    steps: Vec<Vec<String>>,
}

fn cases() -> Vec<Case> {
    let root = common::root();
    let text = std::fs::read_to_string(root.join("tests/golden/cases.txt")).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let (name, args) = l.split_once(':').expect("name: arguments");
            let steps = args
                .split(" && ")
                .map(|s| {
                    s.split_whitespace()
                        .map(|a| a.replace("{root}", &root.to_string_lossy()))
                        .collect()
                })
                .collect();
            Case {
                name: name.trim().to_string(),
                steps,
            }
        })
        .collect()
}

/// Every output of a case: `stdout`, `stderr` (of all steps, concatenated) and `file <path>`.
fn run(case: &Case, dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let root = common::root();
    let normalise = |bytes: &[u8]| -> Vec<u8> {
        String::from_utf8_lossy(bytes)
            .replace(&dir.to_string_lossy().to_string(), "{scratch}")
            .replace(&root.to_string_lossy().to_string(), "{root}")
            .into_bytes()
    };
    let mut out = BTreeMap::new();
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    for step in &case.steps {
        let args: Vec<&str> = step.iter().map(String::as_str).collect();
        let o = common::command(&args)
            .current_dir(dir)
            .env("RAYON_NUM_THREADS", "2")
            .output()
            .expect("run ride");
        assert!(
            o.status.success(),
            "golden {}: ride {args:?} exited {:?}: {}",
            case.name,
            o.status.code(),
            String::from_utf8_lossy(&o.stderr)
        );
        stdout.extend(normalise(&o.stdout));
        stderr.extend(normalise(&o.stderr));
    }
    out.insert("stdout".to_string(), stdout);
    out.insert("stderr".to_string(), stderr);
    let mut files = Vec::new();
    collect(dir, &mut files);
    for f in files {
        let rel = f.strip_prefix(dir).unwrap().to_string_lossy().to_string();
        out.insert(
            format!("file {rel}"),
            normalise(&std::fs::read(&f).unwrap()),
        );
    }
    out
}

fn collect(dir: &Path, files: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            collect(&p, files);
        } else {
            files.push(p);
        }
    }
}

fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .fold(String::new(), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
}

fn manifest(outputs: &BTreeMap<String, Vec<u8>>) -> String {
    outputs
        .iter()
        .map(|(k, v)| format!("{k} {} {}\n", v.len(), sha256(v)))
        .collect()
}

/// The stored copy of output `key` (`stdout`, `stderr`, `file a/b.csv` → `file/a/b.csv`).
fn stored_path(expected: &Path, key: &str) -> PathBuf {
    expected.join(key.replacen(' ', "/", 1))
}

fn bless(expected: &Path, outputs: &BTreeMap<String, Vec<u8>>) {
    let _ = std::fs::remove_dir_all(expected);
    std::fs::create_dir_all(expected).unwrap();
    std::fs::write(expected.join("MANIFEST"), manifest(outputs)).unwrap();
    for (k, v) in outputs {
        if v.len() <= KEEP_BYTES && !v.is_empty() {
            let p = stored_path(expected, k);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, v).unwrap();
        }
    }
}

/// What differs between the stored outputs and these, for the failure message.
fn describe(expected: &Path, outputs: &BTreeMap<String, Vec<u8>>) -> String {
    let old = std::fs::read_to_string(expected.join("MANIFEST")).unwrap_or_default();
    let new = manifest(outputs);
    let old_lines: Vec<&str> = old.lines().collect();
    let mut msg = String::new();
    for line in new.lines().filter(|l| !old_lines.contains(l)) {
        let key = line.rsplitn(3, ' ').nth(2).unwrap_or(line);
        let _ = write!(msg, "\n  changed or new: {line}");
        if let (Ok(was), Some(now)) = (std::fs::read(stored_path(expected, key)), outputs.get(key))
        {
            let (was, now) = (String::from_utf8_lossy(&was), String::from_utf8_lossy(now));
            if let Some((i, (a, b))) = was
                .lines()
                .zip(now.lines())
                .enumerate()
                .find(|(_, (a, b))| a != b)
            {
                let _ = write!(msg, "\n    line {}:\n    was: {a}\n    now: {b}", i + 1);
            } else {
                let _ = write!(
                    msg,
                    "\n    {} lines were, {} now",
                    was.lines().count(),
                    now.lines().count()
                );
            }
        }
    }
    let new_lines: Vec<&str> = new.lines().collect();
    for line in old_lines.iter().filter(|l| !new_lines.contains(l)) {
        let _ = write!(msg, "\n  was: {line}");
    }
    msg
}

#[test]
fn every_golden_run_writes_what_it_wrote_before() {
    let root = common::root();
    let blessing = std::env::var_os("RIDE_BLESS").is_some();
    let cases = cases();
    assert!(cases.len() >= 50, "the golden runs cover every command");
    let failures: Vec<String> = std::thread::scope(|s| {
        let chunks: Vec<&[Case]> = cases.chunks(cases.len().div_ceil(2)).collect();
        let handles: Vec<_> = chunks
            .into_iter()
            .map(|chunk| {
                let root = &root;
                s.spawn(move || {
                    let mut failures = Vec::new();
                    for case in chunk {
                        let dir = common::scratch(&format!("golden-{}", case.name));
                        let outputs = run(case, &dir);
                        let _ = std::fs::remove_dir_all(&dir);
                        let expected = root.join("tests/golden/expected").join(&case.name);
                        if blessing {
                            bless(&expected, &outputs);
                            continue;
                        }
                        let stored =
                            std::fs::read_to_string(expected.join("MANIFEST")).unwrap_or_default();
                        if stored != manifest(&outputs) {
                            failures.push(format!(
                                "{}:{}",
                                case.name,
                                describe(&expected, &outputs)
                            ));
                        }
                    }
                    failures
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert!(
        failures.is_empty(),
        "{} golden run(s) differ (RIDE_BLESS=1 rewrites them if the change is intended):\n{}",
        failures.len(),
        failures.join("\n")
    );
}
