//! Bad input through the real binary: exit code 2, one line on stderr naming the file and the
//! place, never a panic.

mod common;

use common::{bristle, fixture, inspect_bad, scratch_dir};

const INKML_HEAD: &str = r#"<ink xmlns="http://www.w3.org/2003/InkML">
<traceFormat><channel name="X"/><channel name="Y"/><channel name="F" max="100"/></traceFormat>
"#;

#[test]
fn truncated_xml() {
    let full = std::fs::read(fixture("inkml/synthetic_journal_style.inkml")).unwrap();
    let cut = &full[..1500];
    let got = inspect_bad("truncated_xml", "cut.inkml", cut, &[]);
    assert_eq!(
        got,
        "cut.inkml: line 27, column 78: malformed XML: the root node was opened but never closed"
    );
}

#[test]
fn unknown_channel() {
    let data = r#"<ink><traceFormat><channel name="X"/><channel name="Y"/>
<channel name="Q"/></traceFormat><trace>1 2 3</trace></ink>"#;
    let got = inspect_bad("unknown_channel", "q.inkml", data.as_bytes(), &[]);
    assert!(got.starts_with("q.inkml: line 2: unknown channel `Q` (known: X, Y, F,"), "{got}");
}

#[test]
fn trace_with_fewer_values_than_channels() {
    let data = format!("{INKML_HEAD}<trace>1 2 3, 4 5 6</trace>\n<trace>1 2 3,\n4 5</trace></ink>");
    let got = inspect_bad("fewer_values", "few.inkml", data.as_bytes(), &[]);
    assert_eq!(got, "few.inkml: line 4, trace 2, sample 2: 2 values for 3 channels (X Y F)");
}

#[test]
fn infinite_and_nan_values() {
    let data = format!("{INKML_HEAD}<trace id=\"t7\">1 2 3, '1e999 0 0</trace></ink>");
    let got = inspect_bad("infinite_inkml", "inf.inkml", data.as_bytes(), &[]);
    assert_eq!(
        got,
        "inf.inkml: line 3, trace 1 (id t7), sample 2: channel X is inf, not a finite number"
    );
    let data = format!("{INKML_HEAD}<trace>1 2 3, NaN 0 0</trace></ink>");
    let got = inspect_bad("nan_inkml", "nan.inkml", data.as_bytes(), &[]);
    assert_eq!(got, "nan.inkml: line 3, trace 1, sample 2: unexpected character `N` in trace data");
    let got = inspect_bad("nan_mypaint", "nan.dat", b"0 1 1 0.5\n0.1 nan 1 0.5\n", &[]);
    assert_eq!(got, "nan.dat: line 2: x is NaN, not a finite number");
    let data = br#"{"strokes": [{"samples": [{"x": 1, "y": 1e999}]}]}"#;
    let got = inspect_bad("inf_json", "inf.json", data, &[]);
    assert_eq!(got, "inf.json: line 1, column 45: invalid recording JSON: number out of range");
}

#[test]
fn empty_file() {
    let got = inspect_bad("empty_file", "empty.json", b"", &[]);
    assert_eq!(got, "empty.json: line 1: file is empty");
}

#[test]
fn unknown_extension() {
    let got = inspect_bad("unknown_extension", "notes.foo", b"hello\n", &[]);
    assert_eq!(
        got,
        "notes.foo: unknown extension `.foo` and content of no known format; choose one with \
         --input-format (json, inkml, mypaint, xopp, svg, rnote, uim, tldraw, excalidraw, \
         remarkable, perfect-freehand)"
    );
}

#[test]
fn gzip_that_is_not_gzip() {
    let got = inspect_bad("not_gzip", "plain.xopp", b"hello, I am not compressed\n", &[]);
    assert_eq!(
        got,
        "plain.xopp: byte 0: not a gzip file (an .xopp file is gzip-compressed Xournal++ XML)"
    );
    // A gzip stream cut short.
    let full = std::fs::read(fixture("xopp/synthetic.xopp")).unwrap();
    let got = inspect_bad("cut_gzip", "cut.xopp", &full[..full.len() / 2], &[]);
    assert_eq!(got, "cut.xopp: gzip stream: corrupt gzip data: incomplete deflate stream");
}

#[test]
fn negative_time() {
    let got = inspect_bad("negative_time", "neg.dat", b"0 1 1 0.5\n-0.5 1 1 0.5\n", &[]);
    assert_eq!(got, "neg.dat: line 2: negative time -0.5 s");
    let data = br#"{"strokes": [{"samples": [{"x": 1, "y": 2, "t": -1}]}]}"#;
    let got = inspect_bad("negative_time_json", "neg.json", data, &[]);
    assert_eq!(got, "neg.json: stroke 1, sample 1: negative time -1 s");
}

#[test]
fn decreasing_time() {
    let got =
        inspect_bad("decreasing_time", "back.dat", b"0 1 1 0.5\n0.2 1 1 0.5\n0.1 1 1 0.5\n", &[]);
    assert_eq!(got, "back.dat: line 3: time runs backwards (0.1 s after 0.2 s)");
    let data =
        br#"{"strokes": [{"samples": [{"x": 1, "y": 2, "t": 0.5}, {"x": 1, "y": 2, "t": 0.25}]}]}"#;
    let got = inspect_bad("decreasing_time_json", "back.json", data, &[]);
    assert_eq!(got, "back.json: stroke 1, sample 2: time runs backwards (0.25 s after 0.5 s)");
    let data = r#"<ink><traceFormat><channel name="X"/><channel name="Y"/><channel name="T"/>
</traceFormat><trace>0 0 10, 1 1 20, 2 2 15</trace></ink>"#;
    let got = inspect_bad("decreasing_time_inkml", "back.inkml", data.as_bytes(), &[]);
    assert_eq!(
        got,
        "back.inkml: line 2, trace 1, sample 3: time runs backwards (0.005 s after 0.01 s)"
    );
}

#[test]
fn other_malformed_inputs() {
    let got = inspect_bad("odd_xopp", "odd.xopp", b"<xournal><page width=\"10\" height=\"10\"><layer>\n<stroke width=\"1\">1 2 3</stroke></layer></page></xournal>", &[]);
    assert_eq!(
        got,
        "odd.xopp: line 2, stroke 1: odd number of coordinates (3): the last point has no y"
    );
    let got = inspect_bad(
        "json_typo",
        "typo.json",
        b"{\"strokes\": [{\"samples\": [{\"x\": 1, \"y\": 2, \"presure\": 1}]}]}",
        &[],
    );
    assert!(
        got.starts_with(
            "typo.json: line 1, column 52: invalid recording JSON: unknown field `presure`"
        ),
        "{got}"
    );
    let data = format!("{INKML_HEAD}<trace contextRef=\"#nowhere\">1 2 3</trace></ink>");
    let got = inspect_bad("bad_ref", "ref.inkml", data.as_bytes(), &[]);
    assert_eq!(got, "ref.inkml: line 3: reference `#nowhere` names no element");
    let got = inspect_bad("pressure_range", "p.dat", b"0 1 1 1.5\n", &[]);
    assert_eq!(got, "p.dat: line 1: pressure 1.5 is outside 0..1");
    let got = inspect_bad("forced", "ok.dat", b"0 1 1 0.5\n", &["--input-format", "inkml"]);
    assert_eq!(got, "ok.dat: line 1, column 1: malformed XML: unknown token");
}

#[test]
fn a_bad_file_does_not_stop_the_others() {
    let dir = scratch_dir("a_bad_file_does_not_stop_the_others");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, b"{").unwrap();
    let good = fixture("json/example.json");
    let out = bristle(&["inspect", "--summary", bad.to_str().unwrap(), good.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("example.json: json, 2 strokes, 9 samples"), "{stdout}");
    assert_eq!(String::from_utf8(out.stderr).unwrap().lines().count(), 1);
    let missing = dir.join("missing.json");
    let out = bristle(&["inspect", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
}
