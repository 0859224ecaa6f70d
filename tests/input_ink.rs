//! The readers of issue 17 (Rnote, Wacom UIM, tldraw, Excalidraw, reMarkable,
//! perfect-freehand) on real files: the MIT and Apache samples copied into `fixtures/`, the
//! GPL Rnote note read from `../shared/corpus` (skipped when absent).
//!
//! Every expected number was read off the files by an independent decoder (a Python script
//! written for the check: its own protobuf wire decoder for UIM, struct unpacking for the
//! reMarkable blocks and tldraw's Float16, JSON walks for the rest, applying each format's
//! placement rules and our hover rule), then the raw values are written here with their
//! conversions. Bounds are checked too: a recording's extent in mm is its extent in the app's
//! own coordinates times the unit (25.4/96 mm per px, 25.4/226 per reMarkable px, metres
//! times 1000 for UIM).

mod common;

use bristle::input::summary::summarize;
use bristle::input::{read_described, Described, InputFormat};
use common::{assert_close, bristle, corpus_file, fixture, scratch_dir};

const PX: f64 = 25.4 / 96.0;
const RM_PX: f64 = 25.4 / 226.0;

fn read_path(path: &std::path::Path) -> Described {
    let bytes = std::fs::read(path).unwrap();
    read_described(&bytes, &path.to_string_lossy(), None).unwrap()
}

fn read_fixture(relative: &str) -> Described {
    read_path(&fixture(relative))
}

struct Facts {
    format: InputFormat,
    strokes: usize,
    samples: usize,
    first_mm: (f64, f64),
    pressure: (f64, f64),
    /// min x, max x, min y, max y, mm.
    bounds: [f64; 4],
    duration_s: Option<f64>,
}

#[track_caller]
fn check(d: &Described, f: Facts) {
    let rec = &d.recording;
    assert_eq!(rec.format, f.format);
    assert_eq!(rec.strokes.len(), f.strokes, "stroke count");
    assert_eq!(rec.sample_count(), f.samples, "sample count");
    let first = rec.strokes[0].samples[0];
    assert_close(first.x_mm, f.first_mm.0, 1e-9);
    assert_close(first.y_mm, f.first_mm.1, 1e-9);
    let s = summarize(rec);
    let [lo, hi] = s.pressure_range.unwrap();
    assert_close(lo, f.pressure.0, 1e-12);
    assert_close(hi, f.pressure.1, 1e-12);
    let b = s.bounds_mm.unwrap();
    for (got, want) in [b.min_x, b.max_x, b.min_y, b.max_y].into_iter().zip(f.bounds) {
        assert_close(got, want, 1e-9);
    }
    match f.duration_s {
        Some(t) => {
            assert!(rec.channels.time);
            assert_close(s.duration_s, t, 1e-9);
        }
        None => assert!(!rec.channels.time, "these formats store no time"),
    }
    for st in &rec.strokes {
        assert!(st.samples.windows(2).all(|w| w[1].t_s >= w[0].t_s), "time runs backwards");
    }
    assert!(!d.found.is_empty(), "inspect has something to name");
}

#[test]
fn rnote_lecture_note() {
    let Some(path) = corpus_file("rnote/lecture_note_1.rnote") else { return };
    let d = read_path(&path);
    // 490 brushstrokes, 42671 elements, pressure 0.014..0.773; first in chrono order is
    // stroke_components[1465], starting at pos [66.069, 79.981] px (format dpi 96).
    check(
        &d,
        Facts {
            format: InputFormat::Rnote,
            strokes: 490,
            samples: 42671,
            first_mm: (66.069 * PX, 79.981 * PX),
            pressure: (0.014, 0.773),
            bounds: [9.914995833333332, 156.72064583333335, 11.165681249999999, 266.0478020833333],
            duration_s: None,
        },
    );
    assert_eq!(d.found[0], "Rnote 0.9.4: 490 brushstrokes");
    assert_eq!(d.found[2], "skipped: 11 shapestroke");
    // Independently: the bounds of every brushstroke element, in px, from the JSON itself.
    let bytes = std::fs::read(&path).unwrap();
    let mut text = Vec::new();
    std::io::Read::read_to_end(&mut flate2::read::GzDecoder::new(&bytes[..]), &mut text).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&text).unwrap();
    let mut xs = Vec::new();
    for c in v["data"]["engine_snapshot"]["stroke_components"].as_array().unwrap() {
        let Some(path) = c["value"]["brushstroke"]["path"].as_object() else { continue };
        xs.push(path["start"]["pos"][0].as_f64().unwrap());
        for seg in path["segments"].as_array().unwrap() {
            let end = &seg.as_object().unwrap().values().next().unwrap()["end"];
            xs.push(end["pos"][0].as_f64().unwrap());
        }
    }
    let (lo, hi) = xs.iter().fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(*x), h.max(*x)));
    let b = summarize(&d.recording).bounds_mm.unwrap();
    assert_close(b.max_x - b.min_x, (hi - lo) * PX, 1e-9);
}

#[test]
fn rnote_synthetic() {
    let d = read_fixture("rnote/synthetic.rnote");
    // Chrono order: the stroke of t 2 (components[3]) first. Its hover element (pressure 0)
    // splits it; Bezier control points are not samples.
    check(
        &d,
        Facts {
            format: InputFormat::Rnote,
            strokes: 3,
            samples: 7,
            first_mm: (25.4, 76.2),
            pressure: (0.2, 0.9),
            bounds: [25.4, 101.6, 25.4, 101.6],
            duration_s: None,
        },
    );
    let counts: Vec<usize> = d.recording.strokes.iter().map(|s| s.samples.len()).collect();
    assert_eq!(counts, [2, 1, 4]);
}

#[test]
fn uim_different_input_providers() {
    let d = read_fixture("uim/different_input_providers_3.1.uim");
    // 16 strokes of 58, 22, 62, ... sensor samples (the splines have 5 more points each).
    // Stroke 0: X 17819, Y 8132 at 1778.601204263153/m, precision 2 (touch); time from
    // 1629105777422 ms over 1292.535 s; pressure NORMALIZED p2 on the 6 pen strokes only.
    let div = 1778.601204263153 * 100.0;
    check(
        &d,
        Facts {
            format: InputFormat::Uim,
            strokes: 16,
            samples: 1050,
            first_mm: (17819.0 / div * 1000.0, 8132.0 / div * 1000.0),
            pressure: (0.06, 0.75),
            bounds: [40.745833333289326, 257.2133645830555, 45.72132291661729, 170.01562760398306],
            duration_s: Some(1292.535),
        },
    );
    let counts: Vec<usize> = d.recording.strokes.iter().map(|s| s.samples.len()).collect();
    assert_eq!(counts, [58, 22, 62, 72, 123, 86, 42, 19, 78, 118, 35, 116, 69, 55, 45, 50]);
    // Touch and mouse strokes have no pressure: not present in every stroke.
    let c = d.recording.channels;
    assert!(c.time && !c.pressure && !c.tilt);
    assert_eq!(d.found[1], "24 sensor records; input providers: 5 mouse, 6 pen, 5 touch");
    // The first stroke spans 26.380 x 41.774 mm (extent of its raw X, Y in metres x 1000).
    let b = summarize(&d.recording).stroke_list[0].bounds_mm.unwrap();
    assert_close(b.max_x - b.min_x, 26.380281249971517, 1e-9);
    assert_close(b.max_y - b.min_y, 41.77440104162154, 1e-9);
}

#[test]
fn uim_special_ink() {
    let d = read_fixture("uim/special_ink.uim");
    // 4 pen strokes of 224, 124, 217, 296 samples; X 27710, Y 18311 at 3779.5275590592/m p2
    // (one unit a DIP); pressure deltas 7, 4, 1 -> 0.07, 0.11, 0.12; altitude 0.60 rad,
    // azimuth 0.72 rad; 6.533 s from 1720722663649 ms.
    let div = 3779.5275590592 * 100.0;
    check(
        &d,
        Facts {
            format: InputFormat::Uim,
            strokes: 4,
            samples: 861,
            first_mm: (27710.0 / div * 1000.0, 18311.0 / div * 1000.0),
            pressure: (0.07, 0.89),
            bounds: [67.32322916659396, 108.06641666654996, 34.469916666629445, 66.06381249992866],
            duration_s: Some(6.533),
        },
    );
    let s = &d.recording.strokes[0].samples;
    assert_close(s[0].x_mm, 277.10 * PX, 1e-9);
    assert_close(s[1].pressure, 0.11, 1e-12);
    assert_close(s[2].pressure, 0.12, 1e-12);
    assert_close(s[0].tilt.altitude_rad, 0.60, 1e-12);
    assert_close(s[0].tilt.azimuth_rad, 0.72, 1e-12);
    let c = d.recording.channels;
    assert!(c.time && c.pressure && c.tilt && !c.twist);
    let counts: Vec<usize> = d.recording.strokes.iter().map(|s| s.samples.len()).collect();
    assert_eq!(counts, [224, 124, 217, 296]);
}

#[test]
fn tldraw_json_points() {
    // Mouse drawings (isPen false, z 0.5): pressure defaulted.
    let d = read_fixture("tldraw/kitschpatrol_shape-record-v4.tldr");
    // Shape 5SYJXuFOA39sodxm95-Tn at (657, 204), first point (0, 0).
    check(
        &d,
        Facts {
            format: InputFormat::Tldraw,
            strokes: 5,
            samples: 2213,
            first_mm: (657.0 * PX, 204.0 * PX),
            pressure: (0.5, 0.5),
            bounds: [84.93125, 226.48333333333335, 48.947916666666664, 254.26458333333335],
            duration_s: None,
        },
    );
    assert!(!d.recording.channels.pressure);
    assert_eq!(d.found[1], "segment encodings: JSON points x5; schema draw 1, highlight 0");
    let d = read_fixture("tldraw/kitschpatrol_schema2-from-browser.tldr");
    check(
        &d,
        Facts {
            format: InputFormat::Tldraw,
            strokes: 1,
            samples: 247,
            first_mm: (662.96484375 * PX, 346.48828125 * PX),
            pressure: (0.5, 0.5),
            bounds: [77.27284407552082, 256.59155240885417, 46.9233994140625, 253.67675358072916],
            duration_s: None,
        },
    );
    // Independently: the extent of the shape's points in px, from the JSON.
    let v: serde_json::Value = serde_json::from_slice(
        &std::fs::read(fixture("tldraw/kitschpatrol_schema2-from-browser.tldr")).unwrap(),
    )
    .unwrap();
    let shape = v["records"].as_array().unwrap().iter().find(|r| r["type"] == "draw").unwrap();
    let xs: Vec<f64> = shape["props"]["segments"][0]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["x"].as_f64().unwrap())
        .collect();
    let (lo, hi) = xs.iter().fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(*x), h.max(*x)));
    let b = summarize(&d.recording).bounds_mm.unwrap();
    assert_close(b.max_x - b.min_x, (hi - lo) * PX, 1e-9);
}

#[test]
fn tldraw_float16_points_from_remarkable() {
    let d = read_fixture("tldraw/remarkable_abcd_strokes.tldr");
    // Shape k4pptby29z at (-856.5474243164062, 556.2006530761719), first Float16 point
    // (81.6875, 33.0625, z 0.7001953125); isPen true, so z is pressure.
    check(
        &d,
        Facts {
            format: InputFormat::Tldraw,
            strokes: 4,
            samples: 205,
            first_mm: ((-856.5474243164062 + 81.6875) * PX, (556.2006530761719 + 33.0625) * PX),
            pressure: (0.7001953125, 1.0),
            bounds: [
                -226.62817268371583,
                -48.5197935740153,
                108.44075654347738,
                182.08771470387777,
            ],
            duration_s: None,
        },
    );
    assert!(d.recording.channels.pressure);
    assert_eq!(
        d.found[1],
        "segment encodings: base64 Float16 points x4; schema draw 3, highlight 2"
    );
}

#[test]
fn tldraw_synthetic_encodings() {
    let d = read_fixture("tldraw/synthetic_encodings.tldr");
    let rec = &d.recording;
    assert_eq!((rec.strokes.len(), rec.sample_count()), (3, 11));
    // Pen shape at (96, 96) with the 3D delta path of test vector A.
    let s = &rec.strokes[0].samples;
    assert_close(s[1].x_mm, (96.0 + 10.25) * PX, 1e-9);
    assert_close(s[1].y_mm, (96.0 - 3.5) * PX, 1e-9);
    assert_close(s[1].pressure, 0.6199951171875, 1e-12);
    // Mouse shape in a group at (200, 100) turned 90 degrees, at (10, 0) in it, scaled
    // (2, -1): (3, 4) -> (6, -4) -> (16, -4) -> turned (4, 16) -> (204, 116) px.
    let s = &rec.strokes[1].samples;
    assert_close(s[1].x_mm, 204.0 * PX, 1e-9);
    assert_close(s[1].y_mm, 116.0 * PX, 1e-9);
    assert_eq!(s[1].pressure, 0.5);
    // Highlighter at (0, 480): predictive vector A, then a straight segment to (40, 1).
    let s = &rec.strokes[2].samples;
    assert_eq!(s.len(), 4, "the shared joining point is read once");
    assert_close(s[2].x_mm, 12.5 * PX, 1e-12);
    assert_close(s[2].y_mm, 481.0 * PX, 1e-12);
    assert_close(s[3].x_mm, 40.0 * PX, 1e-12);
    assert_close(s[2].pressure, 0.71, 1e-12);
    assert_eq!(
        d.found[1],
        "segment encodings: Float32+Float16-delta path (3D) x1, Float32+Float16-delta path (2D) \
         x1, predictive varint path x2; schema draw 5, highlight 5"
    );
}

#[test]
fn excalidraw_libraries() {
    let d = read_fixture("excalidraw/dwelle_despair.excalidrawlib");
    // v2, 137 freedraw elements, 2142 points of which 148 have pressure 0 (hover, dropped);
    // the first at x, y (-846.6303374759777, -1808.0959836264662) + [0, -11.729906646652779].
    check(
        &d,
        Facts {
            format: InputFormat::Excalidraw,
            strokes: 137,
            samples: 1994,
            first_mm: (-846.6303374759777 * PX, (-1808.0959836264662 - 11.729906646652779) * PX),
            pressure: (0.0009765625, 0.529296875),
            bounds: [
                -228.89084536656486,
                143.65761762241817,
                -492.3286701533845,
                -85.9910970531091,
            ],
            duration_s: None,
        },
    );
    assert_close(d.recording.strokes[0].samples[0].pressure, 0.0615234375, 1e-15);
    let d = read_fixture("excalidraw/excalidraw_valentine.excalidrawlib");
    check(
        &d,
        Facts {
            format: InputFormat::Excalidraw,
            strokes: 108,
            samples: 2333,
            first_mm: (2232.2270208966615 * PX, 544.9913734817637 * PX),
            pressure: (0.0009765625, 0.5478515625),
            bounds: [494.70923461600825, 647.0048063360041, -56.94950464571281, 307.4813485194309],
            duration_s: None,
        },
    );
    // 37 of them rotated about their points' centre: the bounds above include those turns.
    assert_eq!(
        d.found[0],
        "library v2 (7 items): 108 freedraw elements, 108 with pen pressures, 37 rotated"
    );
    let d = read_fixture("excalidraw/swissarmysam_maps_mouse.excalidrawlib");
    // v1 library of mouse strokes (simulatePressure, no pressures).
    check(
        &d,
        Facts {
            format: InputFormat::Excalidraw,
            strokes: 64,
            samples: 1190,
            first_mm: (-295.62871181603646 * PX, -302.8999786376952 * PX),
            pressure: (0.5, 0.5),
            bounds: [
                -78.21843000132631,
                149.32323060950847,
                -158.3445599231356,
                -14.179563788991976,
            ],
            duration_s: None,
        },
    );
    assert!(!d.recording.channels.pressure);
}

#[test]
fn excalidraw_scene_of_edge_cases() {
    let d = read_fixture("perfect-freehand/excalidraw_edgecases.excalidraw.json");
    // 8 freedraw elements of 2..5 points whose first pressure is 0 (hover): 5 dabs remain.
    // The first: x, y (735.93, 1201.57) + [-302, -70], pressure 0.08.
    check(
        &d,
        Facts {
            format: InputFormat::Excalidraw,
            strokes: 5,
            samples: 5,
            first_mm: ((735.9285714285713 - 302.0) * PX, (1201.5714285714284 - 70.0) * PX),
            pressure: (0.07999999821186066, 0.07999999821186066),
            bounds: [
                31.177669259909017,
                114.81026785714283,
                175.92782767806267,
                330.03189205962633,
            ],
            duration_s: None,
        },
    );
}

#[test]
fn remarkable_abcd() {
    let d = read_fixture("remarkable/abcd.strokes.rm");
    // 4 line blocks (version 1: six f32 per point) of 52, 46, 40, 67 points; the first
    // point x -437.42742919921875, y 244.63584899902344 px, pressure 0.7 (f32).
    check(
        &d,
        Facts {
            format: InputFormat::Remarkable,
            strokes: 4,
            samples: 205,
            first_mm: ((-437.42742919921875 + 702.0) * RM_PX, 244.63584899902344 * RM_PX),
            pressure: (f64::from(0.7f32), 1.0),
            bounds: [25.144458899033808, 62.972818074184175, 17.412196080030593, 33.05456467349972],
            duration_s: None,
        },
    );
    let counts: Vec<usize> = d.recording.strokes.iter().map(|s| s.samples.len()).collect();
    assert_eq!(counts, [52, 46, 40, 67]);
    assert_eq!(d.recording.document_size_mm, Some([1404.0 * RM_PX, 1872.0 * RM_PX]));
    // The same recording converted to tldraw holds the same four strokes and 205 points.
    let t = read_fixture("tldraw/remarkable_abcd_strokes.tldr");
    assert_eq!(t.recording.sample_count(), d.recording.sample_count());
    // And the same shapes: rmc's converter scaled every stroke by one factor (4.709, i.e.
    // 226/48) in x and in y alike, so our placement keeps the page's aspect.
    let (a, b) = (summarize(&d.recording), summarize(&t.recording));
    for (s, u) in a.stroke_list.iter().zip(&b.stroke_list) {
        let (s, u) = (s.bounds_mm.unwrap(), u.bounds_mm.unwrap());
        let kx = (u.max_x - u.min_x) / (s.max_x - s.min_x);
        let ky = (u.max_y - u.min_y) / (s.max_y - s.min_y);
        assert_close(kx, 226.0 / 48.0, 0.01);
        assert_close(ky, 226.0 / 48.0, 0.01);
    }
}

#[test]
fn perfect_freehand_inputs() {
    let d = read_fixture("perfect-freehand/inputs.json");
    // 12 named captures in file order, the first `onePoint` [[464.91, 286.51]].
    check(
        &d,
        Facts {
            format: InputFormat::Freehand,
            strokes: 12,
            samples: 2041,
            first_mm: (464.91 * PX, 286.51 * PX),
            pressure: (0.5, 0.5),
            bounds: [
                -0.08021081012229209,
                397.94656249999997,
                -50.712055797019325,
                170.45252083333335,
            ],
            duration_s: None,
        },
    );
    // `waves` is [x, y, 0.5, t_ms]: its second point is at 154 ms.
    let waves = &d.recording.strokes[9].samples;
    assert_eq!(waves.len(), 272);
    assert_eq!(waves[1].t_s, 0.154);
    assert_close(waves[1].y_mm, 398.37 * PX, 1e-12);
    // The converted fixtures in our JSON format are still read as our JSON.
    let j = read_fixture("json/perfect_freehand_waves.json");
    assert_eq!(j.recording.format, InputFormat::Json);
    let converted = &j.recording.strokes[0].samples;
    assert_eq!(converted.len(), waves.len());
    for (a, b) in converted.iter().zip(waves) {
        assert_eq!((a.t_s, a.pressure), (b.t_s, b.pressure));
        assert_close(a.x_mm, b.x_mm, 1e-12);
        assert_close(a.y_mm, b.y_mm, 1e-12);
    }
}

/// Every file of the new formats, fixtures and corpus: `inspect --json` names the format and
/// what it found; `render` writes a drawing (one bristle, coarse physics, to stay quick).
fn inspect_and_render(files: &[std::path::PathBuf], test: &str) {
    let dir = scratch_dir(test);
    for (i, path) in files.iter().enumerate() {
        let p = path.to_str().unwrap();
        let out = bristle(&["inspect", "--json", "--summary", p]);
        assert_eq!(out.status.code(), Some(0), "{p}: {}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert!(!v[0]["found"].as_array().unwrap().is_empty(), "{p}");
        let ext = if i % 2 == 0 { "svgz" } else { "svg" };
        let target = dir.join(format!("{i}.{ext}"));
        let t = target.to_str().unwrap();
        let args = ["render", p, "-o", t, "--bristles", "1", "--size", "1", "--physics-step", "2"];
        let out = bristle(&args);
        assert_eq!(out.status.code(), Some(0), "{p}: {}", String::from_utf8_lossy(&out.stderr));
        let bytes = std::fs::read(&target).unwrap();
        if ext == "svgz" {
            assert_eq!(&bytes[..2], [0x1f, 0x8b], "{t} is gzip");
            let mut svg = String::new();
            std::io::Read::read_to_string(&mut flate2::read::GzDecoder::new(&bytes[..]), &mut svg)
                .unwrap();
            assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"), "{t}");
        } else {
            assert!(bytes.starts_with(b"<?xml"), "{t}");
        }
    }
}

fn files_in(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    v.sort();
    v
}

#[test]
fn inspect_and_render_the_fixtures() {
    let mut files = Vec::new();
    for d in ["uim", "tldraw", "remarkable", "rnote", "perfect-freehand"] {
        files.extend(files_in(&fixture(d)));
    }
    inspect_and_render(&files, "ink_fixtures");
}

#[test]
fn inspect_and_render_the_excalidraw_fixtures() {
    inspect_and_render(&files_in(&fixture("excalidraw")), "ink_excalidraw");
}

#[test]
fn inspect_and_render_the_corpus() {
    let Some(dir) = common::corpus_dir() else { return };
    let mut files = Vec::new();
    for d in ["rnote", "wacom_uim", "tldraw", "excalidraw", "remarkable", "perfect-freehand"] {
        files.extend(files_in(&dir.join(d)));
    }
    assert_eq!(files.len(), 12);
    inspect_and_render(&files, "ink_corpus");
}

#[test]
fn input_format_names_the_new_readers() {
    // A .tldr read as perfect-freehand fails on its content, naming the place; named right
    // it is read whatever its extension.
    let scratch = scratch_dir("ink_input_format");
    let renamed = scratch.join("drawing.data");
    std::fs::copy(fixture("tldraw/synthetic_encodings.tldr"), &renamed).unwrap();
    let p = renamed.to_str().unwrap();
    let out = bristle(&["inspect", "--input-format", "tldraw", p]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains(": tldraw, 3 strokes, 11 samples"), "{text}");
    assert!(text.contains("  found: 2 draw shapes, 1 highlight shape (2 with isPen) on 1 page"));
    let out = bristle(&["inspect", "--input-format", "perfect-freehand", p]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with(&format!("bristle: {p}: capture `tldrawFileFormatVersion`: ")),
        "{err}"
    );
    for name in ["rnote", "uim", "excalidraw", "remarkable", "freehand"] {
        let out = bristle(&["inspect", "--input-format", name, p]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(!err.contains("panicked"));
    }
}
