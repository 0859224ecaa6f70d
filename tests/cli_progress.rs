//! A single render shows its progress (stage, path length done, rate, time left) when
//! standard error is a terminal, and prints nothing when it is not; the output is the same
//! bytes either way, on one thread or two.

mod common;

use std::io::Read;
use std::os::fd::{FromRawFd, OwnedFd};
use std::path::Path;
use std::process::{Command, Stdio};

/// A pseudo-terminal 100 columns wide: (controller, terminal end).
fn pty() -> (std::fs::File, OwnedFd) {
    let (mut controller, mut terminal) = (-1, -1);
    let size = libc::winsize { ws_row: 24, ws_col: 100, ws_xpixel: 0, ws_ypixel: 0 };
    // SAFETY: openpty fills the two descriptors, which we then own.
    let r = unsafe {
        libc::openpty(&mut controller, &mut terminal, std::ptr::null_mut(), std::ptr::null(), &size)
    };
    assert_eq!(r, 0, "openpty failed");
    unsafe { (std::fs::File::from_raw_fd(controller), OwnedFd::from_raw_fd(terminal)) }
}

/// Renders `input` to `svg` and `png` on `threads` threads, standard error on a terminal or a
/// pipe; returns what standard error received.
fn render(input: &Path, svg: &Path, png: &Path, threads: &str, terminal: bool) -> String {
    let mut command = Command::new(env!("CARGO_BIN_EXE_bristle"));
    command
        .args(["render", input.to_str().unwrap(), "-o", svg.to_str().unwrap()])
        // 600 dpi: a raster stage long enough to be drawn (the bar redraws at most 20 times a
        // second, so a stage over within 50 ms may never show).
        .args(["--preview", png.to_str().unwrap(), "--dpi", "600"])
        .env("RAYON_NUM_THREADS", threads)
        .stdout(Stdio::null());
    if !terminal {
        let out = command.output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        return String::from_utf8_lossy(&out.stderr).into_owned();
    }
    let (mut controller, terminal_end) = pty();
    command.stderr(Stdio::from(terminal_end));
    let mut child = command.spawn().unwrap();
    // Our copy of the terminal end goes with the command, so reading ends when the child's
    // does.
    drop(command);
    let reader = std::thread::spawn(move || {
        let mut seen = Vec::new();
        let mut buf = [0u8; 4096];
        // Linux reports EIO once the terminal end is closed.
        while let Ok(n) = controller.read(&mut buf) {
            if n == 0 {
                break;
            }
            seen.extend_from_slice(&buf[..n]);
        }
        seen
    });
    let status = child.wait().unwrap();
    let seen = String::from_utf8_lossy(&reader.join().unwrap()).into_owned();
    assert!(status.success(), "{seen}");
    seen
}

#[test]
fn progress_shows_on_a_terminal_only_and_changes_no_byte() {
    let dir = common::scratch_dir("cli_progress");
    let input = common::fixture("svg/centerlines.svg");
    let runs = [("1", false), ("1", true), ("2", true)];
    let mut outputs = Vec::new();
    for (i, (threads, terminal)) in runs.into_iter().enumerate() {
        let (svg, png) = (dir.join(format!("{i}.svg")), dir.join(format!("{i}.png")));
        let stderr = render(&input, &svg, &png, threads, terminal);
        if terminal {
            // The stages, the path length done, the rate and the time left.
            for part in ["physics", "sweeps", "raster", " mm (", "strokes)", "mm/s", "left"] {
                assert!(stderr.contains(part), "no {part:?} in {stderr:?}");
            }
        } else {
            assert_eq!(stderr, "", "nothing is printed when standard error is not a terminal");
        }
        outputs.push((std::fs::read(&svg).unwrap(), std::fs::read(&png).unwrap()));
    }
    for (i, out) in outputs.iter().enumerate().skip(1) {
        assert!(out.0 == outputs[0].0, "SVG of run {i} differs");
        assert!(out.1 == outputs[0].1, "PNG of run {i} differs");
    }
}
