//! Bad files of the issue-17 formats through the real binary: exit code 2 and one line naming
//! the file and the place (chunk offset, shape id, element index, block offset, point), never
//! a panic.

mod common;

use std::io::Write;

use common::{fixture, inspect_bad};

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    enc.write_all(bytes).unwrap();
    enc.finish().unwrap()
}

fn deep(prefix: &str, suffix: &str) -> String {
    format!("{prefix}{}{}{suffix}", "[".repeat(20_000), "]".repeat(20_000))
}

#[test]
fn rnote() {
    let full = std::fs::read(fixture("rnote/synthetic.rnote")).unwrap();
    let got = inspect_bad("rnote_cut", "cut.rnote", &full[..full.len() / 2], &[]);
    assert_eq!(got, "cut.rnote: gzip stream: corrupt gzip data: incomplete deflate stream");
    let doc = br#"{"version": "0.9.4", "data": {"engine_snapshot": {"stroke_components": [
        {"value": {"brushstroke": {"path": {"start": {"pos": [1, 2]}, "segments": []}}}}]}}}"#;
    let got = inspect_bad("rnote_missing", "m.rnote", &gzip(doc), &[]);
    assert_eq!(got, "m.rnote: stroke_components[0] (brushstroke), start: `pressure` is missing");
    let doc = deep(r#"{"version": "0.9.4", "data": "#, "}");
    let got = inspect_bad("rnote_deep", "d.rnote", &gzip(doc.as_bytes()), &[]);
    assert_eq!(got, "d.rnote: line 1, column 156: invalid Rnote JSON: recursion limit exceeded");
}

#[test]
fn uim() {
    let full = std::fs::read(fixture("uim/special_ink.uim")).unwrap();
    let got = inspect_bad("uim_cut", "cut.uim", &full[..1000], &[]);
    assert_eq!(
        got,
        "cut.uim: byte 4: RIFF size 20136 does not fit the file (992 bytes after the size field)"
    );
    // The INKD chunk claims 100000 bytes.
    let at = full.windows(4).position(|w| w == b"INKD").unwrap();
    let mut long = full.clone();
    long[at + 4..at + 8].copy_from_slice(&100_000u32.to_le_bytes());
    let got = inspect_bad("uim_long", "long.uim", &long, &[]);
    assert!(
        got.starts_with(&format!(
            "long.uim: chunk `INKD` at byte {at}: chunk size 100000 runs past the end of the RIFF \
             data ("
        )),
        "{got}"
    );
    // A varint that never ends inside the INKD protobuf message.
    let mut bad = full.clone();
    bad[at + 8..at + 8 + 12].fill(0xff);
    let got = inspect_bad("uim_varint", "varint.uim", &bad, &[]);
    assert!(
        got.starts_with(&format!("varint.uim: chunk `INKD` at byte {at}: protobuf InkData: ")),
        "{got}"
    );
    let mut form = full.clone();
    form[8..12].copy_from_slice(b"WAVE");
    let got = inspect_bad("uim_form", "form.uim", &form, &["--input-format", "uim"]);
    assert_eq!(got, "form.uim: byte 8: RIFF form `WAVE`, not `UINK`");
}

const TLDR_HEAD: &str = r#"{"tldrawFileFormatVersion": 1,
  "schema": {"schemaVersion": 2, "sequences": {"com.tldraw.shape.draw": 3, "com.tldraw.shape.highlight": 5}},
  "records": [{"id": "shape:abc", "typeName": "shape", "type": "draw", "x": 0, "y": 0,
  "props": {"isPen": true, "segments": [{"type": "free", "#;

fn tldr(segment_rest: &str) -> Vec<u8> {
    format!("{TLDR_HEAD}{segment_rest}}}]}}}}]}}").into_bytes()
}

#[test]
fn tldraw() {
    // 7 bytes of base64: no whole 6-byte Float16 triple.
    let got = inspect_bad("tldr_len", "len.tldr", &tldr(r#""points": "AAAAAAAAAA==""#), &[]);
    assert_eq!(
        got,
        "len.tldr: shape shape:abc, segment 1: 7 bytes of base64 points: not a whole number of \
         6-byte Float16 triples"
    );
    // Bytes 00 7E: a Float16 NaN as x of the second point.
    let got = inspect_bad("tldr_nan", "nan.tldr", &tldr(r#""points": "AAAAAAAAAH4AAAAA""#), &[]);
    assert_eq!(
        got,
        "nan.tldr: shape shape:abc, segment 1, point 2: Float16 x is NaN, not a finite number"
    );
    // 00 7C: infinity, in a delta of a Float32+Float16 path.
    let got =
        inspect_bad("tldr_inf", "inf.tldr", &tldr(r#""path": "AAAAAAAAAAAAAAAAAAAAfAAA""#), &[]);
    assert_eq!(
        got,
        "inf.tldr: shape shape:abc, segment 1, point 2: Float16 delta y is inf, not a finite number"
    );
    let got = inspect_bad("tldr_b64", "b64.tldr", &tldr(r#""points": "AA*A""#), &[]);
    assert!(
        got.starts_with("b64.tldr: shape shape:abc, segment 1: bad base64 (4 characters): "),
        "{got}"
    );
    // A predictive path (highlight, schema 5) whose last varint never ends.
    let doc = String::from_utf8(tldr(r#""path": "AAkDig""#))
        .unwrap()
        .replace(r#""type": "draw""#, r#""type": "highlight""#);
    let got = inspect_bad("tldr_varint", "varint.tldr", doc.as_bytes(), &[]);
    assert_eq!(
        got,
        "varint.tldr: shape shape:abc, segment 1: the path ends inside a varint (a continuation \
         character last)"
    );
    let doc = r#"{"tldrawFileFormatVersion": 1, "schema": {}, "records": [
        {"id": "shape:q", "typeName": "shape", "type": "draw", "props": {"isPen": false}}]}"#;
    let got = inspect_bad("tldr_missing", "missing.tldr", doc.as_bytes(), &[]);
    assert_eq!(got, "missing.tldr: shape shape:q: `segments` is missing");
    let doc = deep(r#"{"tldrawFileFormatVersion": 1, "records": "#, "}");
    let got = inspect_bad("tldr_deep", "deep.tldr", doc.as_bytes(), &[]);
    assert_eq!(got, "deep.tldr: line 1, column 169: invalid tldraw JSON: recursion limit exceeded");
}

#[test]
fn excalidraw() {
    let doc = br#"{"type": "excalidraw", "elements": [{"type": "text"},
        {"id": "q7", "type": "freedraw", "y": 0, "points": []}]}"#;
    let got = inspect_bad("exc_missing", "m.excalidraw", doc, &[]);
    assert_eq!(got, "m.excalidraw: element 2 (id q7): `x` is missing");
    let doc = br#"{"type": "excalidrawlib", "version": 2, "libraryItems": [{"elements": []},
        {"elements": [{"type": "freedraw", "x": 0, "y": 0, "points": [[0, 0]],
          "pressures": ["hard"], "simulatePressure": false}]}]}"#;
    let got = inspect_bad("exc_type", "t.excalidrawlib", doc, &[]);
    assert_eq!(
        got,
        "t.excalidrawlib: library item 2, element 1, point 1: pressure is a string, not a number"
    );
    let doc = deep(r#"{"type": "excalidraw", "elements": "#, "}");
    let got = inspect_bad("exc_deep", "d.excalidraw", doc.as_bytes(), &[]);
    assert_eq!(
        got,
        "d.excalidraw: line 1, column 162: invalid Excalidraw JSON: recursion limit exceeded"
    );
    let full =
        std::fs::read(fixture("perfect-freehand/excalidraw_edgecases.excalidraw.json")).unwrap();
    let got = inspect_bad("exc_cut", "cut.excalidraw", &full[..5000], &[]);
    assert!(got.starts_with("cut.excalidraw: line "), "{got}");
    assert!(got.ends_with("invalid Excalidraw JSON: EOF while parsing a value"), "{got}");
}

#[test]
fn remarkable() {
    let full = std::fs::read(fixture("remarkable/abcd.strokes.rm")).unwrap();
    let got = inspect_bad("rm_cut", "cut.rm", &full[..1000], &[]);
    assert_eq!(got, "cut.rm: block at byte 254: block of type 5 needs 1303 bytes, 738 are left");
    // The first line block's points sub-block claims 4 bytes more than it has.
    let mut long = full.clone();
    let sub = long[254..].windows(1).position(|w| w[0] == 0x5c).unwrap() + 254;
    let n = u32::from_le_bytes([long[sub + 1], long[sub + 2], long[sub + 3], long[sub + 4]]);
    long[sub + 1..sub + 5].copy_from_slice(&(n + 4).to_le_bytes());
    let got = inspect_bad("rm_long", "long.rm", &long, &[]);
    assert!(got.starts_with("long.rm: byte "), "{got}");
    assert!(got.ends_with(": points needs 1252 bytes, 1251 are left"), "{got}");
    let got = inspect_bad(
        "rm_v5",
        "v5.rm",
        b"reMarkable .lines file, version=5          ",
        &["--input-format", "remarkable"],
    );
    assert_eq!(got, "v5.rm: byte 0: lines file version 5: only version 6 is read");
}

#[test]
fn perfect_freehand() {
    let got = inspect_bad(
        "pf_type",
        "p.json",
        br#"{"a": [[1, 2]], "b": [[1, 2], {"x": 1, "y": true}]}"#,
        &[],
    );
    assert_eq!(got, "p.json: capture `b`, point 2: `y` is a boolean, not a number");
    let doc = deep("", "");
    let got = inspect_bad("pf_deep", "deep.json", doc.as_bytes(), &[]);
    assert_eq!(
        got,
        "deep.json: line 1, column 128: invalid perfect-freehand JSON: recursion limit exceeded"
    );
}
