//! The readers on the real recordings of the shared corpus (skipped when it is absent).
//! Every expected number was read off the files by hand (and cross-checked with an
//! independent decoder): positions are raw values converted with the file's own units.

mod common;

use bristle::input::{read_recording, InputFormat, Recording};
use common::{assert_close, bristle, corpus_file};

const MM_PER_PX: f64 = 25.4 / 96.0;
const MM_PER_PT: f64 = 25.4 / 72.0;

fn read(relative: &str) -> Option<Recording> {
    let path = corpus_file(relative)?;
    let bytes = std::fs::read(&path).unwrap();
    Some(read_recording(&bytes, &path.to_string_lossy(), None).unwrap())
}

struct Facts {
    format: InputFormat,
    strokes: usize,
    samples: usize,
    first_mm: (f64, f64),
    pressure: (f64, f64),
}

#[track_caller]
fn check(rec: &Recording, f: Facts) {
    assert_eq!(rec.format, f.format);
    assert_eq!(rec.strokes.len(), f.strokes, "stroke count");
    assert_eq!(rec.sample_count(), f.samples, "sample count");
    let first = rec.strokes[0].samples[0];
    assert_close(first.x_mm, f.first_mm.0, 1e-9);
    assert_close(first.y_mm, f.first_mm.1, 1e-9);
    let all = rec.strokes.iter().flat_map(|s| s.samples.iter());
    let (lo, hi) =
        all.fold((f64::MAX, f64::MIN), |(l, h), s| (l.min(s.pressure), h.max(s.pressure)));
    assert_close(lo, f.pressure.0, 1e-12);
    assert_close(hi, f.pressure.1, 1e-12);
    for s in rec.strokes.iter().flat_map(|s| s.samples.iter()) {
        assert!(s.x_mm.is_finite() && s.y_mm.is_finite() && s.t_s >= 0.0);
    }
    for s in &rec.strokes {
        assert!(s.samples.windows(2).all(|w| w[1].t_s >= w[0].t_s), "time runs backwards");
    }
}

#[test]
fn journal_difference_encoded_traces_are_continuous() {
    let Some(rec) = read("inkml/msoffice_journal_output.inkml") else { return };
    // X, Y at 1000/cm (0.01 mm); F 0..32767; OTx, OTy at 100/deg. First point
    // "2988 13425 13823 1902 244".
    check(
        &rec,
        Facts {
            format: InputFormat::Inkml,
            strokes: 116,
            samples: 7064,
            first_mm: (29.88, 134.25),
            pressure: (919.0 / 32767.0, 31559.0 / 32767.0),
        },
    );
    assert!(rec.channels.pressure && rec.channels.tilt && !rec.channels.time);
    let first = rec.strokes[0].samples[0];
    assert_close(first.pressure, 13823.0 / 32767.0, 1e-12);
    let (tx, ty) = (19.02f64.to_radians().tan(), 2.44f64.to_radians().tan());
    assert_close(first.tilt.altitude_rad, 1.0f64.atan2(tx.hypot(ty)), 1e-12);
    assert_close(first.tilt.azimuth_rad, ty.atan2(tx), 1e-12);
    // Second differences undone correctly: consecutive samples are at most 5.46 mm apart
    // (measured), where a wrong decoding drifts by metres.
    let mut max_jump = 0.0f64;
    for s in &rec.strokes {
        for w in s.samples.windows(2) {
            max_jump = max_jump.max((w[1].x_mm - w[0].x_mm).hypot(w[1].y_mm - w[0].y_mm));
        }
    }
    assert_close(max_jump, 5.459267350112101, 1e-9);
    // Everything lies on a letter-size page.
    for s in rec.strokes.iter().flat_map(|s| s.samples.iter()) {
        assert!((0.0..216.0).contains(&s.x_mm) && (0.0..280.0).contains(&s.y_mm));
    }
}

#[test]
fn onenote_multiple_contexts() {
    let Some(rec) = read("inkml/msoffice_onenote_multiple_contexts.inkml") else { return };
    // 555 traces, 8748 points; trace 16 (4 points) has F = 0 throughout, i.e. hover, so it
    // is dropped. 480 traces use ctx2 (X, Y only), so pressure is not present everywhere.
    check(
        &rec,
        Facts {
            format: InputFormat::Inkml,
            strokes: 554,
            samples: 8744,
            first_mm: (173.36, 28.25),
            pressure: (2303.0 / 32767.0, 1.0),
        },
    );
    assert!(!rec.channels.pressure && !rec.channels.tilt);
}

#[test]
fn onenote_correct_with_zero_resolution_pressure() {
    let Some(rec) = read("inkml/msoffice_correct.inkml") else { return };
    check(
        &rec,
        Facts {
            format: InputFormat::Inkml,
            strokes: 1,
            samples: 140,
            first_mm: (74.64, 136.70),
            pressure: (18887.0 / 32767.0, 28423.0 / 32767.0),
        },
    );
    // OA/OE are all 0 in this file: read as "no tilt", not as a pen lying flat.
    assert!(rec.channels.pressure && !rec.channels.tilt);
    assert_eq!(rec.strokes[0].samples[0].tilt, bristle::input::Tilt::VERTICAL);
}

#[test]
fn onenote_highlighter_without_pressure() {
    let Some(rec) = read("inkml/msoffice_highlighter_onenote.inkml") else { return };
    check(
        &rec,
        Facts {
            format: InputFormat::Inkml,
            strokes: 1,
            samples: 219,
            first_mm: (92.12, 652.94),
            pressure: (0.5, 0.5),
        },
    );
    assert_eq!(rec.channels, bristle::input::Channels::default());
}

#[test]
fn onenote_web_himetric() {
    let Some(rec) = read("inkml/msoffice_onenote_web.inkml") else { return };
    // himetric = 0.01 mm: first point "1423 7569 3456".
    check(
        &rec,
        Facts {
            format: InputFormat::Inkml,
            strokes: 6,
            samples: 281,
            first_mm: (14.23, 75.69),
            pressure: (128.0 / 32767.0, 14976.0 / 32767.0),
        },
    );
    assert_close(rec.strokes[0].samples[0].pressure, 3456.0 / 32767.0, 1e-12);
    assert_eq!(rec.strokes[0].samples.len(), 59);
}

#[test]
fn word_output() {
    let Some(rec) = read("inkml/msoffice_word_output.inkml") else { return };
    check(
        &rec,
        Facts {
            format: InputFormat::Inkml,
            strokes: 1,
            samples: 237,
            first_mm: (25.61, 0.01),
            pressure: (9115.0 / 32767.0, 29855.0 / 32767.0),
        },
    );
}

#[test]
fn crohme_plain_decimals_with_trace_ids() {
    let Some(rec) = read("inkml/crohme2011_formulaire001-equation001.inkml") else { return };
    // No units stated: coordinates are taken as mm. Traces of 26, 16, 16, 33, 14 points.
    check(
        &rec,
        Facts {
            format: InputFormat::Inkml,
            strokes: 5,
            samples: 105,
            first_mm: (11.7004, 15.5288),
            pressure: (0.5, 0.5),
        },
    );
    let counts: Vec<usize> = rec.strokes.iter().map(|s| s.samples.len()).collect();
    assert_eq!(counts, [26, 16, 16, 33, 14]);
}

#[test]
fn mypaint_events() {
    let Some(rec) = read("mypaint/painting30sec.dat") else { return };
    // 2937 rows, 684 with pressure 0 (hover) between 30 strokes. First pen-down row (line 52):
    // "0.512 178.410658 246.862069 0.043053" (px at 96 dpi).
    check(
        &rec,
        Facts {
            format: InputFormat::Mypaint,
            strokes: 30,
            samples: 2937 - 684,
            first_mm: (178.410658 * MM_PER_PX, 246.862069 * MM_PER_PX),
            pressure: (0.005871, 0.545988),
        },
    );
    let first = rec.strokes[0].samples[0];
    assert_eq!((first.t_s, first.pressure), (0.512, 0.043053));
    assert_eq!(rec.strokes[0].samples.len(), 89);
    assert!(rec.channels.time && rec.channels.pressure);
}

#[test]
fn xopp_readme_eraser_and_padded_box() {
    let Some(rec) = read("xopp/README-Eraser-and-padded-box.xopp") else { return };
    // Points in pt; first point "39.59448928 71.72769180". The third stroke has 593 points
    // and 593 widths (nominal 0.85 then per segment, up to 1.27407456 = 1.499 x nominal).
    check(
        &rec,
        Facts {
            format: InputFormat::Xopp,
            strokes: 6,
            samples: 945,
            first_mm: (39.59448928 * MM_PER_PT, 71.72769180 * MM_PER_PT),
            pressure: (0.57606127 / 1.27407456, 1.0),
        },
    );
    assert_eq!(rec.strokes[2].samples.len(), 593);
    let doc = rec.document_size_mm.unwrap();
    assert_close(doc[0], 340.152 * MM_PER_PT, 1e-9);
    assert_close(doc[1], 198.422 * MM_PER_PT, 1e-9);
}

#[test]
fn xopp_strokes_skips_the_eraser() {
    let Some(rec) = read("xopp/strokes.xopp") else { return };
    // 12 strokes, one of them an eraser. Pressure strokes: nominal 2.26, widths
    // 0.41932136..1.0570094 (stroke 1) and 0.49808314..1.4773218 (stroke 3).
    check(
        &rec,
        Facts {
            format: InputFormat::Xopp,
            strokes: 11,
            samples: 1305,
            first_mm: (210.17715 * MM_PER_PT, 200.96557 * MM_PER_PT),
            pressure: (0.41932136 / 2.26, 1.4773218 / 2.26),
        },
    );
    let counts: Vec<usize> = rec.strokes.iter().map(|s| s.samples.len()).collect();
    assert_eq!(counts, [69, 5, 47, 2, 672, 325, 69, 110, 2, 2, 2]);
}

#[test]
fn xopp_suite_trailing_zero_width_is_pen_up() {
    let Some(rec) = read("xopp/suite.xopp") else { return };
    // The first stroke's last segment width is 0: its last two points are hover.
    check(
        &rec,
        Facts {
            format: InputFormat::Xopp,
            strokes: 7,
            samples: 1219 - 2,
            first_mm: (41.650834 * MM_PER_PT, 115.51842 * MM_PER_PT),
            pressure: (0.36498168 / 1.41, 0.80089377 / 1.41),
        },
    );
    assert_eq!(rec.strokes[0].samples.len(), 191);
}

#[test]
fn inspect_json_over_the_inkml_corpus() {
    let Some(dir) = common::corpus_dir() else { return };
    let files: Vec<String> = std::fs::read_dir(dir.join("inkml"))
        .unwrap()
        .map(|e| e.unwrap().path().to_string_lossy().into_owned())
        .collect();
    let mut args = vec!["inspect", "--json", "--summary"];
    args.extend(files.iter().map(String::as_str));
    let out = bristle(&args);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let total: u64 = v.as_array().unwrap().iter().map(|f| f["samples"].as_u64().unwrap()).sum();
    assert_eq!(v.as_array().unwrap().len(), 7);
    assert_eq!(total, 105 + 140 + 219 + 7064 + 8744 + 281 + 237);
}
