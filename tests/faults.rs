//! Issue 11: faults a hostile or unlucky user meets, each in a scratch directory of its own: special
//! files at an output path (made there with mknod/mkfifo/bind, never the system's), links, two
//! writers of one output, `ride paper` replacing only what it wrote, signals at random moments of
//! `ride paper`, a full file system (a small tmpfs, where the test may mount one), a standard
//! output or error that cannot be written, endless inputs, long names and absurd thread counts.
mod common;

use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use common::{ride_in, scratch};

/// Makes a character device `name` in `dir` with the numbers of a Linux memory device (1, minor):
/// 3 null, 5 zero, 7 full. `None` (with a message) where mknod is not allowed.
fn char_device(dir: &Path, name: &str, minor: u32) -> Option<PathBuf> {
    let p = dir.join(name);
    let ok = Command::new("mknod")
        .arg(&p)
        .args(["c", "1", &minor.to_string()])
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    if ok {
        Some(p)
    } else {
        eprintln!("skipped: mknod is not allowed here (needs root)");
        None
    }
}

fn is_char_device(p: &Path) -> bool {
    std::fs::symlink_metadata(p)
        .map(|m| m.file_type().is_char_device())
        .unwrap_or(false)
}

/// Names in `dir` that look like ride's temporaries (`.<name>.tmp-…`, `.<name>.old-…`).
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.contains(".tmp-") || n.contains(".old-") || n.starts_with(".ride-"))
        .collect()
}

#[test]
fn a_device_at_the_output_is_written_through_and_never_replaced() {
    let dir = scratch("faults-device");
    let Some(null) = char_device(&dir, "null", 3) else {
        return;
    };
    // Without --force (the usual way to discard output), and with it.
    for extra in [&[][..], &["--force"][..]] {
        let mut args = vec!["frf", "--points", "3", "--out", "null"];
        args.extend_from_slice(extra);
        let r = ride_in(&dir, &args, &[]);
        assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
        assert!(is_char_device(&null), "{args:?} replaced the device");
    }
    // Through a symbolic link (like /dev/stdout): the link and the device stay.
    std::os::unix::fs::symlink(&null, dir.join("link")).unwrap();
    let r = ride_in(
        &dir,
        &[
            "spectral",
            "--psd-out",
            "link",
            "--force",
            "--psd-points",
            "5",
        ],
        &[],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(std::fs::symlink_metadata(dir.join("link"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(is_char_device(&null));
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
}

#[test]
fn a_fifo_at_the_output_receives_the_csv() {
    let dir = scratch("faults-fifo");
    let fifo = dir.join("pipe");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let r = ride_in(
        &dir,
        &[
            "weighting",
            "--curve",
            "wk",
            "--points",
            "4",
            "--out",
            "pipe",
        ],
        &[],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let text = reader.join().unwrap();
    assert_eq!(text.lines().count(), 5, "{text}");
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
}

#[test]
fn a_socket_is_refused_and_links_need_force() {
    let dir = scratch("faults-links");
    let _socket = std::os::unix::net::UnixListener::bind(dir.join("sock")).unwrap();
    let r = ride_in(
        &dir,
        &["frf", "--points", "3", "--out", "sock", "--force"],
        &[],
    );
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.starts_with("error: --out sock: is a socket"),
        "{}",
        r.stderr
    );

    // A dangling link is an existing entry: refused without --force, replaced with it.
    std::os::unix::fs::symlink(dir.join("nowhere"), dir.join("dangling")).unwrap();
    let r = ride_in(&dir, &["frf", "--points", "3", "--out", "dangling"], &[]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("--force"), "{}", r.stderr);
    assert!(std::fs::symlink_metadata(dir.join("dangling"))
        .unwrap()
        .file_type()
        .is_symlink());

    // A link to a file: --force rewrites the file it points to, and the link stays a link.
    std::fs::write(dir.join("target.csv"), "old\n").unwrap();
    std::os::unix::fs::symlink("target.csv", dir.join("alias.csv")).unwrap();
    let r = ride_in(&dir, &["frf", "--points", "3", "--out", "alias.csv"], &[]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let r = ride_in(
        &dir,
        &["frf", "--points", "3", "--out", "alias.csv", "--force"],
        &[],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(std::fs::symlink_metadata(dir.join("alias.csv"))
        .unwrap()
        .file_type()
        .is_symlink());
    let text = std::fs::read_to_string(dir.join("target.csv")).unwrap();
    assert!(text.starts_with("frequency_hz,"), "{text}");
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
}

#[test]
fn concurrent_writers_of_one_output_one_wins_the_others_exit_2() {
    let dir = scratch("faults-race");
    for round in 0..3 {
        let out = format!("same{round}.csv");
        let children: Vec<_> = (0..4)
            .map(|_| {
                common::command(&["frf", "--points", "100000", "--out", &out])
                    .current_dir(&dir)
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        let results: Vec<_> = children
            .into_iter()
            .map(|c| c.wait_with_output().unwrap())
            .collect();
        let wins = results.iter().filter(|o| o.status.success()).count();
        assert_eq!(wins, 1, "round {round}: {wins} writers succeeded");
        for o in results.iter().filter(|o| !o.status.success()) {
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{err}");
            assert!(
                err.contains("appeared while ride was running") || err.contains("the file exists"),
                "{err}"
            );
        }
        let text = std::fs::read_to_string(dir.join(&out)).unwrap();
        assert_eq!(text.lines().count(), 100_001, "a complete file");
    }
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
}

/// Every file the manifest of report `dir` lists is there with its size.
fn report_is_whole(dir: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join("ride-manifest.json")) else {
        return false;
    };
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["files"].as_array().unwrap().iter().all(|f| {
        std::fs::metadata(dir.join(f["path"].as_str().unwrap()))
            .map(|m| m.len() == f["bytes"].as_u64().unwrap())
            .unwrap_or(false)
    })
}

#[test]
fn paper_replaces_only_what_its_manifest_lists() {
    let dir = scratch("faults-manifest");
    let run = |extra: &[&str]| {
        let mut a = vec!["paper", "--out", "rep", "--quiet", "--sobol-samples", "32"];
        a.extend_from_slice(extra);
        ride_in(&dir, &a, &[])
    };
    assert_eq!(run(&[]).code, 0);
    assert!(report_is_whole(&dir.join("rep")));
    // Its own report is replaced without --force.
    let r = run(&[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // An edited report needs --force.
    std::fs::write(dir.join("rep/report.md"), "my edits\n").unwrap();
    let r = run(&[]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains("changed since ride wrote them"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("report.md"), "{}", r.stderr);
    let r = run(&["--force"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(report_is_whole(&dir.join("rep")));
    // A file ride did not write is never deleted, not even with --force.
    std::fs::write(dir.join("rep/plots/mine.svg"), "<svg/>").unwrap();
    for extra in [&[][..], &["--force"][..]] {
        let r = run(extra);
        assert_eq!(r.code, 2, "{extra:?}");
        assert!(r.stderr.contains("plots/mine.svg"), "{}", r.stderr);
        assert!(dir.join("rep/plots/mine.svg").exists());
    }
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
}

#[test]
fn a_signal_at_any_moment_of_paper_leaves_the_old_report_or_the_new_one() {
    let dir = scratch("faults-signals");
    let old = ride_in(
        &dir,
        &["paper", "--out", "rep", "--quiet", "--sobol-samples", "32"],
        &[],
    );
    assert_eq!(old.code, 0, "{}", old.stderr);
    let old_manifest = std::fs::read_to_string(dir.join("rep/ride-manifest.json")).unwrap();
    let new = ride_in(&dir, &["paper", "--out", "new", "--quiet"], &[]);
    assert_eq!(new.code, 0, "{}", new.stderr);
    let new_manifest = std::fs::read_to_string(dir.join("new/ride-manifest.json")).unwrap();
    assert_ne!(old_manifest, new_manifest);
    // The full run takes about half a second: signals from its start to past its end.
    let mut interrupted = 0;
    for i in 0..16u64 {
        let delay = Duration::from_millis((i * 53 + (i * i * 7) % 41) % 800);
        let signal = ["TERM", "INT", "HUP"][i as usize % 3];
        let child = common::command(&["paper", "--out", "rep", "--quiet"])
            .current_dir(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        let _ = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status();
        let out = child.wait_with_output().unwrap();
        // A signal before main installed its handler kills the process (no status): it had
        // written nothing yet, which the checks below confirm.
        let code = out.status.code().or(Some(130));
        assert!(
            code == Some(130) || code == Some(0),
            "SIG{signal} after {delay:?}: exit {code:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        if code == Some(130) {
            interrupted += 1;
        }
        assert!(
            temporaries(&dir).is_empty(),
            "SIG{signal} after {delay:?} left {:?}",
            temporaries(&dir)
        );
        assert!(
            report_is_whole(&dir.join("rep")),
            "SIG{signal} after {delay:?}: the report is not whole"
        );
        // The old report, or the new one (an interrupt may land after the new one is published).
        let manifest = std::fs::read_to_string(dir.join("rep/ride-manifest.json")).unwrap();
        assert!(
            manifest == old_manifest || manifest == new_manifest,
            "SIG{signal} after {delay:?}: neither the old report nor the new one"
        );
    }
    assert!(interrupted > 0, "no signal arrived during the run");
}

/// Mounts a tmpfs of `kib` KiB at `dir`; `false` (with a message) where mounting is not allowed.
fn small_tmpfs(dir: &Path, kib: u32) -> bool {
    std::fs::create_dir_all(dir).unwrap();
    let ok = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
        .arg(dir)
        .stderr(Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    if !ok {
        eprintln!("skipped: cannot mount a tmpfs here (needs root)");
    }
    ok
}

#[test]
fn a_full_disk_fails_with_exit_1_and_leaves_nothing() {
    let dir = scratch("faults-full");
    let mnt = dir.join("mnt");
    if !small_tmpfs(&mnt, 256) {
        return;
    }
    let cases: [&[&str]; 4] = [
        &["frf", "--points", "100000", "--out", "mnt/f.csv"],
        &[
            "simulate",
            "--excitation",
            "bump",
            "--speed-kmh",
            "30",
            "--duration",
            "60",
            "--out",
            "mnt/t.csv",
        ],
        &["paper", "--out", "mnt/rep", "--quiet"],
        &[
            "sweep",
            "--param",
            "k_s",
            "--from",
            "1e4",
            "--to",
            "3e4",
            "--steps",
            "3000",
            "--out",
            "mnt/s.csv",
            "--quiet",
            "spectral",
            "--band",
            "full",
        ],
    ];
    let mut problems = Vec::new();
    for args in cases {
        let r = ride_in(&dir, args, &[]);
        let left: Vec<_> = std::fs::read_dir(&mnt)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        if r.code != 1 || !r.stderr.contains("No space left") || !left.is_empty() {
            problems.push(format!(
                "{args:?}: exit {}, left {left:?}: {}",
                r.code, r.stderr
            ));
        }
    }
    let _ = Command::new("umount").arg(&mnt).status();
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn unwritable_stdout_and_stderr_are_errors_not_crashes() {
    let dir = scratch("faults-stdio");
    let Some(full) = char_device(&dir, "full", 7) else {
        return;
    };
    let tables: [&[&str]; 7] = [
        &["modes"],
        &["check-model"],
        &["spectral"],
        &["simulate", "--excitation", "bump", "--speed-kmh", "30"],
        &[
            "crosscheck",
            "--road-class",
            "E",
            "--speed-kmh",
            "80",
            "--duration",
            "30",
        ],
        &["bench", "--quick"],
        &["gradient"],
    ];
    for args in tables {
        let out = common::command(args)
            .current_dir(&dir)
            .stdout(std::fs::File::create(&full).unwrap())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.starts_with("error: cannot write to standard output"),
            "{args:?}: {err}"
        );
    }
    // A standard error that cannot take the message: the exit status still tells.
    for (args, code) in [
        (&["modes", "--preset", "nope"][..], 2),
        (&[][..], 2),
        (
            &[
                "simulate",
                "--excitation",
                "bump",
                "--speed-kmh",
                "30",
                "--ramp",
                "0.3",
            ][..],
            2,
        ),
    ] {
        let out = common::command(args)
            .current_dir(&dir)
            .stderr(std::fs::File::create(&full).unwrap())
            .stdout(Stdio::null())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(code), "{args:?}");
    }
}

#[test]
fn endless_inputs_are_read_up_to_their_limit() {
    let dir = scratch("faults-zero");
    let Some(_) = char_device(&dir, "zero", 5) else {
        return;
    };
    for (args, needle) in [
        (
            &["modes", "--model", "zero"][..],
            "--model zero: more than 4194304 bytes",
        ),
        (
            &[
                "simulate",
                "--excitation",
                "profile",
                "--profile",
                "zero",
                "--speed-kmh",
                "30",
            ][..],
            "--profile zero: more than 268435456 bytes",
        ),
    ] {
        let r = ride_in(&dir, args, &[]);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(
            r.stderr.starts_with(&format!("error: {needle}")),
            "{}",
            r.stderr
        );
    }
}

#[test]
fn a_long_output_name_works_and_absurd_thread_counts_are_capped() {
    let dir = scratch("faults-names");
    let long = format!("{}.csv", "x".repeat(240));
    let r = ride_in(&dir, &["frf", "--points", "3", "--out", &long], &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(dir.join(&long).is_file());
    assert!(temporaries(&dir).is_empty());

    let r = ride_in(&dir, &["modes"], &[("RAYON_NUM_THREADS", "100000")]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("warning: RAYON_NUM_THREADS=100000"),
        "{}",
        r.stderr
    );
    let r = ride_in(
        &dir,
        &[
            "sobol",
            "--params",
            "k_s,c_s",
            "--spread",
            "0.1",
            "--samples",
            "64",
            "--quiet",
            "spectral",
            "--band",
            "full",
        ],
        &[("RAYON_NUM_THREADS", "100000")],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn bare_ride_names_the_commands_on_its_first_line() {
    let r = common::ride(&[]);
    assert_eq!(r.code, 2);
    let first = r.stderr.lines().next().unwrap_or("");
    assert!(
        first.starts_with("error: a command is required; allowed: paper, check-model, modes"),
        "{first}"
    );
}

#[test]
fn control_characters_from_files_do_not_reach_the_terminal() {
    let dir = scratch("faults-control");
    std::fs::write(dir.join("esc\u{1b}[31m.toml"), "name = \"x\"\n").unwrap();
    let r = ride_in(&dir, &["modes", "--model", "esc\u{1b}[31m.toml"], &[]);
    assert_eq!(r.code, 2);
    assert!(!r.stderr.contains('\u{1b}'), "{:?}", r.stderr);
    assert!(r.stderr.contains("\\u{1b}"), "{:?}", r.stderr);
}
