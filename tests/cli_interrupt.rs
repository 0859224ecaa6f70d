//! SIGINT and SIGTERM leave no output and no temporary file: a single render leaves its output
//! folder as it was, a batch keeps the files it finished and its summary says which were not
//! done. The real binary is started on a render that takes seconds and sent the signal.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Every file of `dir` with its contents.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| {
            (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap())
        })
        .collect()
}

/// Starts the binary with `args`, sends `signal` once `ready` holds (checked every 20 ms, at
/// least `after` from the start), and returns how it ended and its standard error.
fn interrupt(
    args: &[&str],
    signal: i32,
    after: Duration,
    ready: impl Fn() -> bool,
) -> (common::Ended, String) {
    let child = common::spawn_bristle(args);
    let start = Instant::now();
    while start.elapsed() < after || !ready() {
        assert!(start.elapsed() < Duration::from_secs(120), "never ready");
        std::thread::sleep(Duration::from_millis(20));
    }
    // SAFETY: a signal to our own child, which has not been waited for yet.
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, signal) }, 0);
    let (ended, err) = common::wait_with_stderr(child);
    (ended, err)
}

/// The slow input: 30 strokes, 29 s of painting, several seconds to render.
fn painting() -> PathBuf {
    common::fixture("mypaint/painting30sec.dat")
}

fn single(test: &str, signal: i32) {
    let dir = common::scratch_dir(test);
    // What the folder held before: an older render of the same name and another file.
    std::fs::write(dir.join("painting.svg"), "an older render").unwrap();
    std::fs::write(dir.join("notes.txt"), "keep me").unwrap();
    let before = snapshot(&dir);
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let (svg, png, stats) = (path("painting.svg"), path("painting.png"), path("stats.json"));
    let input = painting();
    let args =
        ["render", input.to_str().unwrap(), "-o", &svg, "--preview", &png, "--stats", &stats];
    let (ended, err) = interrupt(&args, signal, Duration::from_millis(800), || true);
    assert_eq!(ended.code, Some(128 + signal), "{ended:?} {err}");
    assert!(err.contains("interrupted"), "{err}");
    assert_eq!(snapshot(&dir), before, "{err}");
}

#[test]
fn sigint_leaves_a_single_render_folder_as_it_was() {
    single("interrupt_single_int", libc::SIGINT);
}

#[test]
fn sigterm_leaves_a_single_render_folder_as_it_was() {
    single("interrupt_single_term", libc::SIGTERM);
}

#[test]
fn a_signal_while_an_output_is_staged_removes_its_temporary_file() {
    let dir = common::scratch_dir("interrupt_single_staged");
    std::fs::write(dir.join("example.svg"), "an older render").unwrap();
    let before = snapshot(&dir);
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let (svg, png) = (path("example.svg"), path("example.png"));
    let input = common::fixture("json/example.json");
    // The SVG is staged within a second; painting the 1200 dpi preview takes longer.
    let args = ["render", input.to_str().unwrap(), "-o", &svg, "--preview", &png, "--dpi", "1200"];
    let staged = || snapshot_names(&dir).iter().any(|n| n.ends_with(".tmp"));
    let (ended, err) = interrupt(&args, libc::SIGTERM, Duration::ZERO, staged);
    assert_eq!(ended.code, Some(128 + libc::SIGTERM), "{ended:?} {err}");
    assert_eq!(snapshot(&dir), before, "{err}");
}

fn snapshot_names(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect()
}

fn batch(test: &str, signal: i32) {
    let dir = common::scratch_dir(test);
    let inputs_dir = dir.join("inputs");
    let out = dir.join("out");
    std::fs::create_dir_all(&inputs_dir).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "keep me").unwrap();
    // The slow one first, so it is started at once; three quick dabs after it.
    let mut inputs = vec![painting()];
    for name in ["dab1", "dab2", "dab3"] {
        let dab = inputs_dir.join(format!("{name}.json"));
        std::fs::copy(common::fixture("json/perfect_freehand_onePoint.json"), &dab).unwrap();
        inputs.push(dab);
    }
    let summary = dir.join("summary.json");
    let mut args = vec!["render".to_string()];
    args.extend(inputs.iter().map(|p| p.to_string_lossy().into_owned()));
    args.extend(["-o".into(), format!("{}/", out.display())]);
    args.extend(["--summary".into(), summary.to_string_lossy().into_owned()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    // Interrupted once a dab is done, while the painting still renders.
    let (ended, err) = interrupt(&args, signal, Duration::from_millis(300), || {
        out.join("dab1.svg").exists()
            || out.join("dab2.svg").exists()
            || out.join("dab3.svg").exists()
    });
    assert_eq!(ended.code, Some(128 + signal), "{ended:?} {err}");

    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&summary).unwrap()).unwrap();
    assert_eq!(json["interrupted"], true, "{json}");
    let files = json["files"].as_array().unwrap();
    assert_eq!(files.len(), 4);
    let done: Vec<&serde_json::Value> = files.iter().filter(|f| f["ok"] == true).collect();
    assert!(!done.is_empty(), "{json}");
    assert_eq!(json["rendered"], done.len());
    // The painting was not done, and says so.
    assert_eq!(files[0]["ok"], false, "{json}");
    assert!(files[0]["error"].as_str().unwrap().contains("interrupted"), "{json}");
    assert_eq!(json["not_done"], 4 - done.len(), "{json}");
    // The folder holds exactly what it held, plus the finished files (complete SVGs).
    let mut expected: Vec<String> = vec!["notes.txt".into()];
    for f in &done {
        let output = f["output"].as_str().unwrap();
        expected.push(Path::new(output).file_name().unwrap().to_string_lossy().into_owned());
        let svg = std::fs::read_to_string(output).unwrap();
        assert!(svg.trim_end().ends_with("</svg>"), "{output}");
    }
    expected.sort();
    let found: Vec<String> = snapshot(&out).into_keys().collect();
    assert_eq!(found, expected, "{err}");
    assert_eq!(std::fs::read(out.join("notes.txt")).unwrap(), b"keep me");
}

#[test]
fn sigint_keeps_a_batch_s_finished_files_and_says_which_were_not_done() {
    batch("interrupt_batch_int", libc::SIGINT);
}

#[test]
fn sigterm_keeps_a_batch_s_finished_files_and_says_which_were_not_done() {
    batch("interrupt_batch_term", libc::SIGTERM);
}
