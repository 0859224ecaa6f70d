//! Shared helpers for integration tests: where the corpus and fixtures are, and running the
//! real `bristle` binary.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The shared corpus of real recordings: `$BRISTLE_CORPUS` if set (and only that), else
/// `$CARGO_MANIFEST_DIR/../shared/corpus` (a clone next to `shared/`), else
/// `$CARGO_MANIFEST_DIR/../../shared/corpus` (a worktree one level deeper). `None` (and a
/// printed message) when none exists, so tests can skip.
pub fn corpus_dir() -> Option<PathBuf> {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let candidates = match std::env::var_os("BRISTLE_CORPUS") {
        // An explicit choice is the only candidate (set it to a missing path to skip).
        Some(dir) => vec![PathBuf::from(dir)],
        None => vec![manifest.join("../shared/corpus"), manifest.join("../../shared/corpus")],
    };
    let found = candidates.into_iter().find(|dir| dir.is_dir());
    if found.is_none() {
        eprintln!(
            "skipping: corpus not found (set BRISTLE_CORPUS or place it at ../shared/corpus)"
        );
    }
    found
}

/// A file of the corpus, or `None` (with a message) when the corpus is absent.
pub fn corpus_file(relative: &str) -> Option<PathBuf> {
    let path = corpus_dir()?.join(relative);
    assert!(path.is_file(), "corpus present but {} missing", path.display());
    Some(path)
}

/// The bundled fixtures (always present).
pub fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures")
}

pub fn fixture(relative: &str) -> PathBuf {
    fixtures_dir().join(relative)
}

/// Runs the real binary with `args`.
pub fn bristle(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bristle"))
        .args(args)
        .output()
        .expect("cannot start the bristle binary")
}

/// A fresh scratch directory for one test.
pub fn scratch_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("cannot create scratch dir");
    dir
}

/// Asserts `a` and `b` agree to within `tol`.
#[track_caller]
pub fn assert_close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} differs from {b} by more than {tol}");
}

/// How a child process ended, and its peak resident memory.
#[derive(Debug, Clone, Copy)]
pub struct Ended {
    /// Exit code, when it exited.
    pub code: Option<i32>,
    /// The signal that ended it, when one did.
    pub signal: Option<i32>,
    /// Peak resident memory of the child alone, bytes (`wait4`'s resource usage).
    pub max_rss_bytes: u64,
}

/// Waits for `child` with `wait4`, which also reports its peak resident memory (the child is
/// reaped here: do not wait for it again).
pub fn wait_measured(child: &std::process::Child) -> Ended {
    let mut status: libc::c_int = 0;
    // SAFETY: rusage is plain data; wait4 fills it and the status of our own child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = child.id() as libc::pid_t;
    let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(reaped, pid, "wait4 failed");
    Ended {
        code: libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status)),
        signal: libc::WIFSIGNALED(status).then(|| libc::WTERMSIG(status)),
        // ru_maxrss is in kilobytes on Linux.
        max_rss_bytes: usage.ru_maxrss as u64 * 1024,
    }
}

/// Starts the real binary with `args`, standard output discarded and standard error piped;
/// end it with [`wait_with_stderr`].
#[allow(clippy::zombie_processes)] // reaped by `wait_with_stderr`
pub fn spawn_bristle(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_bristle"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("cannot start the bristle binary")
}

/// Waits for a child of [`spawn_bristle`]: how it ended and its standard error (a few lines,
/// which the pipe holds until then).
pub fn wait_with_stderr(mut child: std::process::Child) -> (Ended, String) {
    let ended = wait_measured(&child);
    let mut err = String::new();
    if let Some(mut stderr) = child.stderr.take() {
        let _ = std::io::Read::read_to_string(&mut stderr, &mut err);
    }
    (ended, err)
}

/// Writes `bytes` as `name` in a scratch folder, inspects it, and returns the stderr line
/// with the folder stripped (so expectations read "name: place: message").
pub fn inspect_bad(test: &str, name: &str, bytes: &[u8], extra: &[&str]) -> String {
    let dir = scratch_dir(test);
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    let path_str = path.to_str().unwrap();
    let mut args = vec!["inspect"];
    args.extend_from_slice(extra);
    args.push(path_str);
    let out = bristle(&args);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert!(out.stdout.is_empty(), "no report for a failed file");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    let prefix = format!("bristle: {path_str}: ");
    assert!(stderr.starts_with(&prefix), "names the file: {stderr}");
    format!("{name}: {}", stderr[prefix.len()..].trim_end())
}
