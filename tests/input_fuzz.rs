//! Fuzz-like property tests: random bytes and mutated real files never panic a reader, and
//! whatever a reader accepts obeys the model's invariants.

mod common;

use std::io::Write;

use bristle::input::{read_recording, InputFormat, Recording};
use proptest::prelude::*;

fn check_invariants(rec: &Recording) {
    for stroke in &rec.strokes {
        assert!(!stroke.samples.is_empty(), "empty strokes are dropped");
        for s in &stroke.samples {
            for v in [s.t_s, s.x_mm, s.y_mm, s.pressure, s.tilt.altitude_rad, s.twist_rad] {
                assert!(v.is_finite());
            }
            assert!((0.0..=1.0).contains(&s.pressure) && s.t_s >= 0.0);
        }
        assert!(stroke.samples.windows(2).all(|w| w[1].t_s >= w[0].t_s));
    }
}

/// Reads `bytes` sniffed and as every format; any outcome but a panic is fine.
fn read_all_ways(bytes: &[u8], name: &str) {
    for format in std::iter::once(None).chain(InputFormat::ALL.map(Some)) {
        if let Ok(rec) = read_recording(bytes, name, format) {
            check_invariants(&rec);
        }
    }
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    enc.write_all(bytes).unwrap();
    enc.finish().unwrap()
}

fn inflate(bytes: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    std::io::Read::read_to_end(&mut flate2::read::GzDecoder::new(bytes), &mut out).unwrap();
    out
}

/// Seed files: (name, uncompressed content, re-gzip after mutation).
fn seeds() -> Vec<(&'static str, Vec<u8>, bool)> {
    let f = |p: &str| std::fs::read(common::fixture(p)).unwrap();
    let mut mypaint = f("mypaint/painting30sec.dat");
    mypaint.truncate(4000);
    vec![
        ("a.json", f("json/example.json"), false),
        ("a.inkml", f("inkml/synthetic_journal_style.inkml"), false),
        ("b.inkml", f("inkml/synthetic_onenote_style.inkml"), false),
        ("a.dat", mypaint, false),
        ("a.xopp", inflate(&f("xopp/synthetic.xopp")), true),
        ("a.svg", f("svg/centerlines.svg"), false),
        ("a.rnote", inflate(&f("rnote/synthetic.rnote")), true),
        ("a.uim", f("uim/special_ink.uim"), false),
        ("a.tldr", f("tldraw/synthetic_encodings.tldr"), false),
        ("b.tldr", f("tldraw/remarkable_abcd_strokes.tldr"), false),
        ("a.excalidraw", f("perfect-freehand/excalidraw_edgecases.excalidraw.json"), false),
        ("a.rm", f("remarkable/abcd.strokes.rm"), false),
        (
            "a.json",
            br#"{"a": [[1, 2, 0.5, 0], [3, 4, 0.6, 8]], "b": [{"x": 1, "y": 2}]}"#.to_vec(),
            false,
        ),
    ]
}

#[derive(Debug, Clone)]
enum Edit {
    Set(f64, u8),
    Insert(f64, u8),
    Delete(f64),
    Truncate(f64),
}

fn edit() -> impl Strategy<Value = Edit> {
    // Bytes that matter to our parsers, plus anything.
    let byte = prop_oneof![
        prop::sample::select(b"0123456789-+.,'\"!*? <>/=eE\n#{}[]:".to_vec()),
        // Base64 letters and the bytes of varints and RIFF sizes.
        prop::sample::select(b"AZaz09+/=\x00\x7f\x80\xff".to_vec()),
        any::<u8>(),
    ];
    prop_oneof![
        (0.0..1.0f64, byte.clone()).prop_map(|(p, b)| Edit::Set(p, b)),
        (0.0..1.0f64, byte).prop_map(|(p, b)| Edit::Insert(p, b)),
        (0.0..1.0f64).prop_map(Edit::Delete),
        (0.0..1.0f64).prop_map(Edit::Truncate),
    ]
}

fn apply(bytes: &mut Vec<u8>, e: &Edit) {
    let at = |p: f64, len: usize| ((p * len as f64) as usize).min(len.saturating_sub(1));
    match *e {
        Edit::Set(p, b) if !bytes.is_empty() => {
            let i = at(p, bytes.len());
            bytes[i] = b;
        }
        Edit::Insert(p, b) => {
            let i = at(p, bytes.len() + 1);
            bytes.insert(i, b);
        }
        Edit::Delete(p) if !bytes.is_empty() => {
            let i = at(p, bytes.len());
            bytes.remove(i);
        }
        Edit::Truncate(p) => {
            let i = at(p, bytes.len() + 1);
            bytes.truncate(i);
        }
        _ => {}
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        read_all_ways(&bytes, "random.bin");
        let mut gz = vec![0x1f, 0x8b];
        gz.extend_from_slice(&bytes);
        read_all_ways(&gz, "random.xopp");
    }

    #[test]
    fn mutated_files_never_panic(seed in 0usize..13, edits in prop::collection::vec(edit(), 1..6)) {
        let (name, content, zipped) = seeds().swap_remove(seed);
        let mut bytes = content;
        for e in &edits {
            apply(&mut bytes, e);
        }
        let bytes = if zipped { gzip(&bytes) } else { bytes };
        read_all_ways(&bytes, name);
    }
}

#[test]
fn mutated_corpus_files_never_panic() {
    let Some(dir) = common::corpus_dir() else { return };
    let journal = std::fs::read(dir.join("inkml/msoffice_journal_output.inkml")).unwrap();
    // Deterministic single-byte edits spread over the file.
    let mut rng = 0x2545F4914F6CDD1Du64;
    for _ in 0..40 {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        let mut bytes = journal.clone();
        let i = (rng % bytes.len() as u64) as usize;
        bytes[i] = b"0'\"-,! x<"[(rng >> 40) as usize % 9];
        if let Ok(rec) = read_recording(&bytes, "journal.inkml", None) {
            check_invariants(&rec);
        }
    }
}

#[test]
fn deep_nesting_is_read_or_refused_without_overflow() {
    // Right at the limit (in a test thread's small stack) and far beyond it.
    for n in [997usize, 200_000] {
        let nest = |open: &str, close: &str, inner: &str| {
            format!("{}{inner}{}", open.repeat(n), close.repeat(n))
        };
        let files = [
            (
                "d.inkml",
                format!(
                    "<ink>{}</ink>",
                    nest("<traceGroup>", "</traceGroup>", "<trace>1 2</trace>")
                ),
            ),
            (
                "d.svg",
                format!(
                    "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\">{}</svg>",
                    nest("<g>", "</g>", "<path d=\"M0 0 L 1 1\" stroke=\"black\"/>")
                ),
            ),
            ("d.xopp", format!("<xournal>{}</xournal>", nest("<a>", "</a>", ""))),
        ];
        for (name, text) in files {
            let result = read_recording(text.as_bytes(), name, None);
            if n > 1000 {
                let err = result.unwrap_err().to_string();
                assert_eq!(err, format!("{name}: line 1: elements nested more than 1000 deep"));
            } else if name != "d.svg" {
                // (usvg has its own, lower limit on the number of nodes.)
                assert!(result.is_ok(), "{name}: {:?}", result.err());
            }
        }
    }
}
