//! Issue 5 end to end, on real recordings through the whole pipeline: every bristle's sweep is
//! exact against the hull union of its poses; the fitted output is small; every SVG opens in
//! usvg/resvg, every PDF passes qpdf and renders with poppler like its SVG; `bristle render`
//! succeeds on every fixture and corpus file and is byte-identical across runs and thread
//! counts.

mod common;
mod e2e_support;
mod vector_support;

use std::path::{Path, PathBuf};
use std::process::Command;

use bristle::brush::{preset, Brush};
use bristle::input::{read_recording, Recording};
use bristle::pipeline;
use bristle::stats::Stats;
use bristle::stroke::{DriverSettings, StrokeSimulation};
use common::*;
use e2e_support::{count, render_stats, resvg_render};
use resvg::tiny_skia;
use vector_support::check_exact_coarse;

/// Small real fixtures whose every bristle is checked in full (every pose).
const SMALL_FIXTURES: [&str; 6] = [
    "json/example.json",
    "json/perfect_freehand_withDuplicates.json",
    "json/perfect_freehand_onePoint.json",
    "inkml/synthetic_journal_style.inkml",
    "inkml/synthetic_onenote_style.inkml",
    "xopp/synthetic.xopp",
];

/// Every bundled fixture file of the first five formats (the app formats of issue 17, in
/// fixtures/{rnote,uim,tldraw,excalidraw,remarkable,perfect-freehand}, are rendered by
/// tests/input_ink.rs).
fn all_fixtures() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in std::fs::read_dir(fixtures_dir()).unwrap().flatten() {
        let name = dir.file_name().to_string_lossy().into_owned();
        if dir.path().is_dir()
            && ["inkml", "json", "mypaint", "svg", "xopp"].contains(&name.as_str())
        {
            files.extend(dir.path().read_dir().unwrap().flatten().map(|e| e.path()));
        }
    }
    files.sort();
    files
}

/// Corpus recordings of InkML, MyPaint and Xournal++ (`readable`), or of the other formats
/// (Rnote, UIM, tldraw, Excalidraw, reMarkable, perfect-freehand: tests/input_ink.rs renders
/// those), or empty when the corpus is absent.
fn corpus_files(readable: bool) -> Vec<PathBuf> {
    let Some(dir) = corpus_dir() else { return Vec::new() };
    let mut files = Vec::new();
    let mut stack = vec![dir];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let ext = p.extension().map(|x| x.to_string_lossy().into_owned()).unwrap_or_default();
            if ext == "md" {
                continue;
            }
            if ["inkml", "dat", "xopp"].contains(&ext.as_str()) == readable {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

fn recording(path: &Path) -> Recording {
    let bytes = std::fs::read(path).unwrap();
    read_recording(&bytes, &path.to_string_lossy(), None).unwrap()
}

/// The default brush with 16 bristles: what `--bristles 16` renders.
fn brush16() -> Brush {
    let mut params = preset("round-point").unwrap();
    params.bristles = 16;
    Brush::build(&params).unwrap()
}

fn simulate(rec: &Recording) -> Vec<StrokeSimulation> {
    pipeline::simulate_recording(rec, &brush16(), &DriverSettings::default(), &mut Stats::default())
}

#[test]
fn every_bristle_of_the_small_fixtures_is_exact() {
    let tol = bristle::pipeline::DEFAULT_TOLERANCE_MM;
    let mut checked = 0;
    for name in SMALL_FIXTURES {
        let sims = simulate(&recording(&fixture(name)));
        for (s, sim) in sims.iter().enumerate() {
            for b in sim.contacts.bristles.iter().filter(|b| !b.runs.is_empty()) {
                check_exact_coarse(&format!("{name} s{s}-b{}", b.id), b, tol);
                checked += 1;
            }
        }
    }
    println!("{checked} bristles checked");
    assert!(checked >= 20, "only {checked} bristles touched the canvas");
}

/// The long recordings, every pose of a deterministic subset of their bristles: in stroke s,
/// the bristles with (id + s) % every == 0, so each bristle id is checked in some stroke. The
/// check costs time in proportion to the stroke's length (dev profile, 16 bristles: about 1 s
/// per 1000 poses). `BRISTLE_EXACT_ALL=1` checks every bristle (about 10x the work; run it in
/// release: `BRISTLE_EXACT_ALL=1 cargo test --release --test e2e_vector long_recordings`).
#[test]
fn long_recordings_are_exact_on_a_subset_of_bristles() {
    let all = std::env::var("BRISTLE_EXACT_ALL").as_deref() == Ok("1");
    let tol = bristle::pipeline::DEFAULT_TOLERANCE_MM;
    let mut checked = 0;
    let mut poses = 0;
    for (name, every) in [
        ("json/perfect_freehand_hey.json", 8),
        ("json/perfect_freehand_corners.json", 16),
        ("json/perfect_freehand_waves.json", 16),
        ("svg/centerlines.svg", 2),
        ("mypaint/painting30sec.dat", 32),
    ] {
        let every = if all { 1 } else { every };
        let sims = simulate(&recording(&fixture(name)));
        for (s, sim) in sims.iter().enumerate() {
            for b in sim.contacts.bristles.iter().filter(|b| !b.runs.is_empty()) {
                if !(b.id as usize + s).is_multiple_of(every) {
                    continue;
                }
                check_exact_coarse(&format!("{name} s{s}-b{}", b.id), b, tol);
                checked += 1;
                poses += b.runs.iter().map(Vec::len).sum::<usize>();
            }
        }
    }
    println!("{checked} bristles, {poses} poses checked");
    assert!(checked >= 10 && poses >= 20_000, "{checked} bristles, {poses} poses");
}

/// Hull pieces, curve segments and bytes per swept bristle of fixtures (16 bristles).
fn size_counters(names: &[&str]) -> Vec<(String, u64, u64, f64)> {
    let dir = scratch_dir("e2e_size");
    let mut rows = Vec::new();
    for name in names {
        let svg = dir.join("out.svg");
        let f = fixture(name);
        let st = render_stats(
            &[f.to_str().unwrap(), "--bristles", "16", "-o", svg.to_str().unwrap()],
            &dir,
        );
        let bytes = std::fs::metadata(&svg).unwrap().len();
        assert_eq!(count(&st, "output_bytes"), bytes, "{name}");
        let per_bristle = bytes as f64 / count(&st, "swept_bristles").max(1) as f64;
        rows.push((
            name.to_string(),
            count(&st, "hull_pieces"),
            count(&st, "curve_segments"),
            per_bristle,
        ));
    }
    for (name, hulls, segs, per) in &rows {
        println!(
            "{name}: hull_pieces {hulls}, curve_segments {segs} (ratio {:.3}), {per:.0} bytes per \
             bristle",
            *segs as f64 / *hulls as f64
        );
    }
    rows
}

#[test]
fn stats_report_size_counters() {
    let names: Vec<&str> =
        SMALL_FIXTURES.iter().copied().chain(["json/perfect_freehand_waves.json"]).collect();
    for (name, hulls, segs, per_bristle) in size_counters(&names) {
        assert!(hulls > 0 && segs > 0, "{name}");
        assert!(per_bristle > 50.0, "{name}: {per_bristle} bytes per bristle");
    }
}

/// Issue 5 "Size", as restated by the physics issue: over all bundled fixtures together
/// (16 bristles) at most 1/5 the segments of the hull representation, and no single fixture
/// more than 1/4. Measured (refined turns, spikes trimmed, backward runs fitted whole):
/// painting30sec 0.214 (the highest), hey 0.166, corners 0.156, all together 0.167.
/// Excluded: the two hand-written InkML files, whose strokes have about 10 poses (9 hull
/// pieces) and the single-sample stroke (1 hull piece): a closed outline needs at least its
/// two caps and two sides, 4 to 10 segments, so 1/5 is impossible there.
#[test]
fn fitted_output_has_a_fifth_of_the_hull_segments() {
    // (fixture, largest segments / hull pieces allowed).
    const BOUNDS: [(&str, f64); 8] = [
        ("json/example.json", 0.25),
        ("json/perfect_freehand_hey.json", 0.25),
        ("json/perfect_freehand_withDuplicates.json", 0.25),
        ("json/perfect_freehand_corners.json", 0.25),
        ("json/perfect_freehand_waves.json", 0.25),
        ("svg/centerlines.svg", 0.25),
        ("xopp/synthetic.xopp", 0.25),
        ("mypaint/painting30sec.dat", 0.25),
    ];
    let names: Vec<&str> = BOUNDS.iter().map(|b| b.0).collect();
    let bundled: Vec<String> = all_fixtures()
        .iter()
        .map(|p| p.strip_prefix(fixtures_dir()).unwrap().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with("inkml/") && !n.contains("onePoint"))
        .collect();
    assert_eq!(bundled.len(), names.len(), "every fixture has a bound: {bundled:?}");
    let rows = size_counters(&names);
    for ((name, hulls, segs, _), (_, bound)) in rows.iter().zip(BOUNDS) {
        let ratio = *segs as f64 / *hulls as f64;
        assert!(ratio <= bound, "{name}: curve_segments / hull_pieces = {ratio:.3} > {bound}");
    }
    let hulls: u64 = rows.iter().map(|r| r.1).sum();
    let segs: u64 = rows.iter().map(|r| r.2).sum();
    let total = segs as f64 / hulls as f64;
    println!("total: {segs} segments / {hulls} hull pieces = {total:.3}");
    assert!(total <= 0.2, "all bundled fixtures: curve_segments / hull_pieces = {total:.3} > 0.2");
}

/// Loose tolerances and fine stamps: every render finishes, and a looser tolerance writes no
/// more segments than the default 0.01 mm. (withDuplicates at --tolerance 0.05 and 0.1, and at
/// --stamp-spacing 0.0625 with a finer fit search, once never finished: kurbo's root finder
/// looped forever on candidate cubics with huge arms, linebender/kurbo#602; fixed in
/// vendor/kurbo.)
#[test]
fn loose_tolerances_finish_and_never_write_more_segments() {
    let dir = scratch_dir("e2e_loose");
    // The default 64 bristles: the case that hung.
    for name in ["json/perfect_freehand_withDuplicates.json"] {
        let f = fixture(name);
        let segments = |tol: &str| {
            let svg = dir.join("out.svg");
            let args = [f.to_str().unwrap(), "--tolerance", tol, "-o", svg.to_str().unwrap()];
            count(&render_stats(&args, &dir), "curve_segments")
        };
        let fine = segments("0.01");
        for tol in ["0.02", "0.05", "0.1", "0.2"] {
            let loose = segments(tol);
            println!("{name}: {loose} segments at {tol} mm, {fine} at 0.01 mm");
            assert!(loose <= fine, "{name} at {tol}: {loose} > {fine} segments");
        }
        let svg = dir.join("fine-stamps.svg");
        let args = [f.to_str().unwrap(), "--stamp-spacing", "0.0625", "-o", svg.to_str().unwrap()];
        assert!(count(&render_stats(&args, &dir), "curve_segments") > 0);
    }
}

/// Are the PDF tools there? Missing tools skip, unless `BRISTLE_REQUIRE_PDF_TOOLS=1`.
fn pdf_tools_present() -> bool {
    let ok = |tool: &str| Command::new(tool).arg("-v").output().is_ok();
    let present = ok("qpdf") && ok("pdftoppm");
    if !present {
        assert!(
            std::env::var("BRISTLE_REQUIRE_PDF_TOOLS").as_deref() != Ok("1"),
            "qpdf / pdftoppm missing and BRISTLE_REQUIRE_PDF_TOOLS=1"
        );
        eprintln!("skipping PDF checks: qpdf or pdftoppm not on PATH (apt-get install qpdf poppler-utils)");
    }
    present
}

/// Reads a binary PPM (P6) as RGB bytes.
fn read_ppm(path: &Path) -> (u32, u32, Vec<u8>) {
    let data = std::fs::read(path).unwrap();
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        while data[i].is_ascii_whitespace() {
            i += 1;
        }
        let start = i;
        while !data[i].is_ascii_whitespace() {
            i += 1;
        }
        fields.push(String::from_utf8_lossy(&data[start..i]).into_owned());
    }
    assert_eq!(fields[0], "P6");
    let (w, h) = (fields[1].parse().unwrap(), fields[2].parse().unwrap());
    (w, h, data[i + 1..].to_vec())
}

/// The resvg render composited on white, RGB.
fn on_white(pixmap: &tiny_skia::Pixmap) -> Vec<u8> {
    let mut rgb = Vec::with_capacity(pixmap.data().len() / 4 * 3);
    for p in pixmap.data().chunks_exact(4) {
        let a = p[3] as f64 / 255.0;
        for &c in &p[..3] {
            // Premultiplied: c + (1 - a) * 255.
            rgb.push((c as f64 + (1.0 - a) * 255.0).round().clamp(0.0, 255.0) as u8);
        }
    }
    rgb
}

#[test]
fn every_svg_opens_and_every_pdf_matches_it() {
    let dir = scratch_dir("e2e_consumers");
    let tools = pdf_tools_present();
    for name in SMALL_FIXTURES.iter().chain(&["json/perfect_freehand_waves.json"]) {
        let f = fixture(name);
        let (svg, pdf) = (dir.join("d.svg"), dir.join("d.pdf"));
        for out in [&svg, &pdf] {
            render_stats(
                &[f.to_str().unwrap(), "--bristles", "16", "-o", out.to_str().unwrap()],
                &dir,
            );
        }
        let svg_bytes = std::fs::read(&svg).unwrap();
        let pixmap = resvg_render(&svg_bytes, 150.0);
        let painted = pixmap.data().chunks_exact(4).filter(|p| p[3] > 0).count();
        assert!(painted > 10, "{name}: resvg painted {painted} pixels");
        if !tools {
            continue;
        }
        let check = Command::new("qpdf").arg("--check").arg(&pdf).output().unwrap();
        assert!(
            check.status.success(),
            "{name}: qpdf --check: {}",
            String::from_utf8_lossy(&check.stdout)
        );
        let prefix = dir.join("page");
        let ppm = Command::new("pdftoppm")
            .args(["-r", "150", "-singlefile"])
            .arg(&pdf)
            .arg(&prefix)
            .output()
            .unwrap();
        assert!(ppm.status.success(), "{name}: pdftoppm failed");
        let (w, h, poppler) = read_ppm(&dir.join("page.ppm"));
        let ours = on_white(&pixmap);
        // Page sizes round to whole pixels differently; compare the common area.
        let (cw, ch) = (w.min(pixmap.width()), h.min(pixmap.height()));
        assert!(w.abs_diff(pixmap.width()) <= 1 && h.abs_diff(pixmap.height()) <= 1, "{name}");
        let mut diff = 0u64;
        for y in 0..ch {
            for x in 0..cw {
                for c in 0..3 {
                    let a = poppler[((y * w + x) * 3 + c) as usize] as i64;
                    let b = ours[((y * pixmap.width() + x) * 3 + c) as usize] as i64;
                    diff += a.abs_diff(b);
                }
            }
        }
        let mean = diff as f64 / (cw as f64 * ch as f64 * 3.0) / 255.0;
        println!("{name}: poppler vs resvg mean absolute difference {:.4}%", mean * 100.0);
        assert!(mean < 0.01, "{name}: mean pixel difference {mean}");
    }
}

/// Renders `input` to `out` with `bristles` bristles and `RAYON_NUM_THREADS` set or not; returns the bytes.
fn render_bytes(input: &Path, out: &Path, bristles: &str, threads: Option<&str>) -> Vec<u8> {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_bristle"));
    cmd.args(["render", input.to_str().unwrap(), "--bristles", bristles]);
    cmd.args(["-o", out.to_str().unwrap()]);
    match threads {
        Some(n) => cmd.env("RAYON_NUM_THREADS", n),
        None => cmd.env_remove("RAYON_NUM_THREADS"),
    };
    let result = cmd.output().unwrap();
    assert!(
        result.status.success(),
        "render {} failed: {}",
        input.display(),
        String::from_utf8_lossy(&result.stderr)
    );
    std::fs::read(out).unwrap()
}

#[test]
fn every_fixture_renders_deterministically() {
    let dir = scratch_dir("e2e_determinism");
    let files = all_fixtures();
    assert_eq!(files.len(), 11, "{files:?}");
    for (i, f) in files.iter().enumerate() {
        let out = dir.join(format!("{i}.svg"));
        let first = render_bytes(f, &out, "8", None);
        let second = render_bytes(f, &out, "8", None);
        let single = render_bytes(f, &out, "8", Some("1"));
        assert!(first.starts_with(b"<?xml") || first.starts_with(b"<svg"), "{}", f.display());
        assert!(first == second, "{}: two runs differ", f.display());
        assert!(first == single, "{}: 1 thread differs from the default", f.display());
    }
}

/// Every readable corpus file renders; the small ones byte-identically across runs and thread
/// counts (8 bristles). The two 100+ KB InkML files take ~25 and ~50 s each in the dev profile
/// with 16 bristles, so they render once with 4 bristles.
#[test]
fn every_corpus_file_renders_deterministically() {
    let dir = scratch_dir("e2e_corpus");
    let files = corpus_files(true);
    for (i, f) in files.iter().enumerate() {
        let out = dir.join(format!("{i}.svg"));
        if std::fs::metadata(f).unwrap().len() > 50_000 && !f.to_string_lossy().ends_with(".dat") {
            let bytes = render_bytes(f, &out, "4", None);
            assert!(bytes.len() > 1000, "{}", f.display());
            continue;
        }
        let first = render_bytes(f, &out, "8", None);
        let single = render_bytes(f, &out, "8", Some("1"));
        assert!(first.len() > 500, "{}", f.display());
        assert!(first == single, "{}: 1 thread differs from the default", f.display());
    }
    println!("{} corpus files rendered", files.len());
}

/// Corpus files read as the wrong format (MyPaint) fail alone with a one-line message and exit
/// code 2, leaving no output.
#[test]
fn unreadable_corpus_formats_fail_cleanly() {
    let dir = scratch_dir("e2e_corpus_bad");
    for f in corpus_files(false) {
        let out = dir.join("x.svg");
        let (f_str, out_str) = (f.to_str().unwrap(), out.to_str().unwrap());
        let result = bristle(&["render", f_str, "-o", out_str, "--input-format", "mypaint"]);
        let err = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{}: {err}", f.display());
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(f.to_str().unwrap()), "{err}");
        assert!(!out.exists(), "half-written output for {}", f.display());
    }
}
