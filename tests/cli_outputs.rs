//! Where outputs go: a regular file is replaced whole (temporary file and rename), a device
//! or pipe is written into and never replaced, a symbolic link keeps naming its file, and a
//! write that fails is one line naming the output, a non-zero exit and no temporary file left.

mod common;

use std::os::unix::fs::FileTypeExt;
use std::path::Path;

fn example() -> String {
    common::fixture("json/example.json").to_string_lossy().into_owned()
}

fn is_char_device(path: &str) -> bool {
    std::fs::metadata(path).map(|m| m.file_type().is_char_device()).unwrap_or(false)
}

#[test]
fn a_device_is_written_into_not_replaced() {
    if !is_char_device("/dev/null") {
        eprintln!("skipped: no /dev/null character device");
        return;
    }
    let out = common::bristle(&["render", &example(), "-o", "/dev/null", "--format", "svg"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(is_char_device("/dev/null"), "/dev/null was replaced");
    // Standard output through its /dev name: the SVG arrives on the pipe.
    let out = common::bristle(&["render", &example(), "-o", "/dev/stdout", "--format", "svg"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.starts_with(b"<?xml"), "{:?}", &out.stdout[..out.stdout.len().min(40)]);
    assert!(out.stdout.ends_with(b"</svg>\n"));
}

#[test]
fn a_failed_write_to_a_device_is_an_error_naming_it() {
    if !is_char_device("/dev/full") {
        eprintln!("skipped: no /dev/full character device");
        return;
    }
    let temp = std::env::temp_dir();
    let before = temp_names(&temp);
    let out = common::bristle(&["render", &example(), "-o", "/dev/full", "--format", "svg"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.starts_with("bristle: /dev/full: cannot write:"), "{err}");
    assert!(is_char_device("/dev/full"), "/dev/full was replaced");
    let left: Vec<String> = temp_names(&temp).into_iter().filter(|n| !before.contains(n)).collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

/// Names of this process's kind of temporary files (`.full.PID.N.tmp`) in `dir`.
fn temp_names(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with(".full.") && n.ends_with(".tmp"))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn a_symbolic_link_keeps_naming_its_file() {
    let dir = common::scratch_dir("a_symbolic_link_keeps_naming_its_file");
    let real = dir.join("real.svg");
    let link = dir.join("link.svg");
    std::fs::write(&real, "an older render").unwrap();
    std::os::unix::fs::symlink("real.svg", &link).unwrap();
    let out = common::bristle(&["render", &example(), "-o", link.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read_link(&link).unwrap(), Path::new("real.svg"));
    let svg = std::fs::read_to_string(&real).unwrap();
    assert!(svg.starts_with("<?xml") && svg.ends_with("</svg>\n"), "{}", &svg[..40]);
    // Nothing but the two names is left in the folder.
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["link.svg", "real.svg"]);
}
