//! The readers on the bundled fixtures (always present). Expected values are worked out by
//! hand from the fixture text; fixtures/README.md says what each file exercises.

mod common;

use bristle::input::{read_recording, InputFormat, Recording, Tilt};
use common::{assert_close, bristle, fixture};

fn read(relative: &str) -> Recording {
    let path = fixture(relative);
    let bytes = std::fs::read(&path).unwrap();
    read_recording(&bytes, &path.to_string_lossy(), None).unwrap()
}

#[test]
fn json_example() {
    let rec = read("json/example.json");
    assert_eq!(rec.format, InputFormat::Json);
    assert_eq!(rec.document_size_mm, Some([100.0, 60.0]));
    assert_eq!(rec.strokes.len(), 2);
    assert_eq!(rec.sample_count(), 9);
    let s = rec.strokes[0].samples[1];
    assert_eq!((s.t_s, s.x_mm, s.y_mm, s.pressure), (0.05, 20.0, 26.0, 0.45));
    let (tx, ty) = (30f64.to_radians().tan(), 5f64.to_radians().tan());
    assert_close(s.tilt.altitude_rad, 1.0f64.atan2(tx.hypot(ty)), 1e-12);
    assert_close(s.tilt.azimuth_rad, ty.atan2(tx), 1e-12);
    assert_close(s.twist_rad, 2f64.to_radians(), 1e-15);
    let s = rec.strokes[1].samples[2];
    assert_close(s.tilt.altitude_rad, 60f64.to_radians(), 1e-15);
    assert_close(s.tilt.azimuth_rad, std::f64::consts::PI, 1e-15);
    let c = rec.channels;
    assert!(c.time && c.pressure && c.tilt && c.twist);
}

#[test]
fn perfect_freehand_captures() {
    // Converted from perfect-freehand's inputs.json: [x, y, pressure, t_ms] in px.
    let rec = read("json/perfect_freehand_waves.json");
    assert_eq!((rec.strokes.len(), rec.sample_count()), (1, 272));
    let s = rec.strokes[0].samples[1];
    assert_close(s.x_mm, 0.0, 0.0);
    assert_close(s.y_mm, 398.37 * 25.4 / 96.0, 1e-12);
    assert_eq!((s.t_s, s.pressure), (0.154, 0.5));
    let rec = read("json/perfect_freehand_onePoint.json");
    // A single sample is kept as a dab, at time 0.
    assert_eq!(rec.sample_count(), 1);
    assert_close(rec.strokes[0].samples[0].x_mm, 464.91 * 25.4 / 96.0, 1e-12);
    assert_eq!(rec.strokes[0].samples[0].t_s, 0.0);
    let rec = read("json/perfect_freehand_hey.json");
    // No time: synthesised at 100 mm/s from the polyline length.
    let s = &rec.strokes[0].samples;
    assert_close(s[1].t_s, (547.15 - 546.25) * 25.4 / 96.0 / 100.0, 1e-12);
    assert!(!rec.channels.time && !rec.channels.pressure);
}

#[test]
fn inkml_journal_style_difference_encoding() {
    let rec = read("inkml/synthetic_journal_style.inkml");
    assert_eq!(rec.strokes.len(), 2);
    // Channels T Y X F OTx OTy; X, Y at 1000/cm; T in ms, shifted so the file starts at 0.
    let s = &rec.strokes[0].samples;
    let x: Vec<f64> = s.iter().map(|s| s.x_mm).collect();
    let t: Vec<f64> = s.iter().map(|s| s.t_s).collect();
    let p: Vec<f64> = s.iter().map(|s| s.pressure * 1023.0).collect();
    for (i, (&xi, &ti)) in x.iter().zip(&t).enumerate() {
        assert_close(xi, 10.0 + i as f64, 1e-12);
        assert_close(ti, 0.01 * i as f64, 1e-12);
        assert_close(s[i].y_mm, 20.0, 1e-12);
    }
    for (pi, want) in p.iter().zip([512.0, 612.0, 712.0, 812.0, 1023.0]) {
        assert_close(*pi, want, 1e-9);
    }
    let want = Tilt::from_plane_angles(30f64.to_radians(), (-15f64).to_radians());
    assert_close(s[4].tilt.altitude_rad, want.altitude_rad, 1e-12);
    assert_close(s[4].tilt.azimuth_rad, want.azimuth_rad, 1e-12);
    // Second trace: packed first differences `5-10-10-256` continuing a `'` prefix.
    let s = &rec.strokes[1].samples;
    let got: Vec<(f64, f64, f64, f64)> =
        s.iter().map(|s| (s.t_s, s.x_mm, s.y_mm, s.pressure * 1023.0)).collect();
    let want = [(1.0, 40.0, 30.0, 256.0), (1.005, 39.9, 29.9, 512.0), (1.01, 39.8, 29.8, 256.0)];
    for (g, w) in got.iter().zip(want) {
        assert_close(g.0, w.0, 1e-12);
        assert_close(g.1, w.1, 1e-12);
        assert_close(g.2, w.2, 1e-12);
        assert_close(g.3, w.3, 1e-9);
    }
    assert!(rec.channels.time && rec.channels.pressure && rec.channels.tilt);
}

#[test]
fn inkml_onenote_style_contexts_and_groups() {
    let rec = read("inkml/synthetic_onenote_style.inkml");
    assert_eq!(rec.strokes.len(), 2);
    let s = &rec.strokes[0].samples;
    // himetric: 1000 -> 10 mm; `1200-500` is packed: y = -5 mm.
    assert_eq!(s.len(), 3);
    assert_close(s[0].x_mm, 10.0, 1e-12);
    assert_close(s[2].y_mm, -5.0, 1e-12);
    assert_close(s[0].pressure, 16384.0 / 32767.0, 1e-12);
    assert_close(s[1].pressure, 1.0, 1e-12);
    assert_close(s[0].tilt.altitude_rad, 60f64.to_radians(), 1e-12);
    assert_close(s[0].tilt.azimuth_rad, 90f64.to_radians(), 1e-12);
    assert_close(s[2].tilt.azimuth_rad, 180f64.to_radians(), 1e-12);
    // Second context: X, Y only, 1000/cm, first differences with `100-50` packed.
    let s = &rec.strokes[1].samples;
    let xy: Vec<(f64, f64)> = s.iter().map(|s| (s.x_mm, s.y_mm)).collect();
    for (g, w) in xy.iter().zip([(50.0, 60.0), (51.0, 59.5), (52.0, 59.0)]) {
        assert_close(g.0, w.0, 1e-12);
        assert_close(g.1, w.1, 1e-12);
    }
    assert_eq!(s[0].pressure, 0.5);
    // Synthetic time at 100 mm/s, including the pen-up travel between strokes.
    let first_len = 1.0 + 1.0f64.hypot(10.0);
    assert_close(s[0].t_s, (first_len + 38.0f64.hypot(65.0)) / 100.0, 1e-12);
    assert!(!rec.channels.pressure && !rec.channels.time);
}

#[test]
fn xopp_synthetic() {
    let rec = read("xopp/synthetic.xopp");
    let mm = |pt: f64| pt * 25.4 / 72.0;
    // The eraser stroke is skipped; page 2 starts 100 pt down.
    assert_eq!(rec.strokes.len(), 3);
    let s = &rec.strokes[0].samples;
    let p: Vec<f64> = s.iter().map(|s| s.pressure).collect();
    // widths "2 1 2 3": ratios 0.5, 1, 1.5 scaled by 1/1.5; the last point takes the last segment.
    for (g, w) in p.iter().zip([1.0 / 3.0, 2.0 / 3.0, 1.0, 1.0]) {
        assert_close(*g, w, 1e-12);
    }
    assert_close(s[1].x_mm, 50.8, 1e-12);
    assert_eq!(rec.strokes[1].samples[0].pressure, 0.5);
    let dab = &rec.strokes[2].samples;
    assert_eq!(dab.len(), 1);
    assert_close(dab[0].y_mm, mm(136.0), 1e-12);
    let doc = rec.document_size_mm.unwrap();
    assert_close(doc[0], mm(300.0), 1e-12);
    assert_close(doc[1], mm(150.0), 1e-12);
}

#[test]
fn svg_centerlines() {
    let rec = read("svg/centerlines.svg");
    // usvg works in f32, so positions are good to about 1e-5 mm.
    let tol = 1e-4;
    assert_eq!(rec.strokes.len(), 5);
    let doc = rec.document_size_mm.unwrap();
    assert_close(doc[0], 100.0, tol);
    assert_close(doc[1], 50.0, tol);
    let line = &rec.strokes[0].samples;
    assert_eq!(line.len(), 2);
    assert_close(line[1].x_mm, 90.0, tol);
    assert_close(line[0].pressure, 1.0, 1e-9);
    let curve = &rec.strokes[1].samples;
    assert_close(curve[0].pressure, 0.5, 1e-6);
    // The flattened cubic stays within 0.01 mm of the curve: its apex is at y = 25.
    let apex = curve.iter().map(|s| s.y_mm).fold(f64::MAX, f64::min);
    assert!((25.0 - tol..25.0 + 0.01 + tol).contains(&apex), "apex {apex}");
    // The closed triangle (translated by 50, 25) returns to its start; it has no stroke.
    let tri = &rec.strokes[2].samples;
    assert_eq!(tri.len(), 4);
    assert_close(tri[3].x_mm, 50.0, tol);
    assert_close(tri[1].x_mm, 60.0, tol);
    assert_eq!(tri[0].pressure, 0.5);
    // Two subpaths of one path are two strokes.
    assert_close(rec.strokes[4].samples[0].x_mm, 60.0, tol);
}

#[test]
fn inspect_text_on_a_fixture() {
    let path = fixture("json/example.json");
    let out = bristle(&["inspect", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].ends_with("example.json: json, 2 strokes, 9 samples, 0.800 s"), "{text}");
    assert_eq!(lines[1], "  bounds: x 10.000..80.000 mm, y 24.000..48.000 mm");
    assert_eq!(lines[2], "  document: 100.000 x 60.000 mm");
    assert_eq!(lines[3], "  pressure: 0.1000..0.9000");
    assert_eq!(lines[4], "  channels present: x, y, time, pressure, tilt, twist; defaulted: none");
    assert!(lines[5].starts_with("  stroke 1: 6 samples, 0.000..0.250 s (0.250 s)"), "{text}");
}

#[test]
fn inspect_json_and_format_override() {
    let path = fixture("mypaint/painting30sec.dat");
    // Renamed to an unknown extension, the content still tells the format.
    let dir = common::scratch_dir("inspect_json_and_format_override");
    let renamed = dir.join("events.bin");
    std::fs::copy(&path, &renamed).unwrap();
    let out = bristle(&["inspect", "--json", renamed.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = &v[0];
    assert_eq!(f["format"], "mypaint");
    assert_eq!(f["strokes"], 30);
    assert_eq!(f["samples"], 2253);
    assert_eq!(f["stroke_list"][0]["samples"], 89);
    assert_eq!(f["channels"]["present"], serde_json::json!(["x", "y", "time", "pressure"]));
    assert_eq!(f["channels"]["defaulted"], serde_json::json!(["tilt", "twist"]));
    // Forcing another format reads the bytes as that format (and fails here, cleanly).
    let out = bristle(&["inspect", "--input-format", "json", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let out = bristle(&["inspect", "--input-format", "png", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.contains(
        "unknown input format `png` (known: json, inkml, mypaint, xopp, svg, rnote, uim, tldraw, \
         excalidraw, remarkable, perfect-freehand)"
    ));
}

#[test]
fn inspect_reads_standard_input() {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let bytes = std::fs::read(fixture("xopp/synthetic.xopp")).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_bristle"))
        .args(["inspect", "--summary", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(&bytes).unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("-: xopp, 3 strokes, 7 samples"), "{text}");
}

/// A reader that closes the pipe early (`bristle inspect FILE | head`) is not an error: the
/// listing stops quietly, exit 0, no panic.
#[test]
fn inspect_into_a_closed_pipe_stops_quietly() {
    use std::process::{Command, Stdio};
    let file = fixture("mypaint/painting30sec.dat");
    let file = file.to_string_lossy();
    // Far more than a pipe holds: the writes after the close must fail with EPIPE.
    let args: Vec<&str> =
        std::iter::once("inspect").chain(std::iter::repeat_n(&*file, 200)).collect();
    let mut child = Command::new(env!("CARGO_BIN_EXE_bristle"))
        .args(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "{err}");
}
