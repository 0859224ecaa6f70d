//! Issue 19: the bench plot (`bench.svg`) drawn by plotters, read back through usvg and
//! rendered with resvg. From a small synthetic set of rows (no bench run): every panel has
//! tick labels on both axes, each dot's error and time read off the ticks land within a tick
//! (in fact within a few per cent) of the row's values, the 0.05 mm limit line reads 0.05,
//! the default is ringed, the front drawn, and the titles carry the observed orders.
//!
//! usvg turns text into glyph outlines only with a font loaded: the test loads DejaVu Sans
//! (Debian's fonts-dejavu-core, which .ci/run installs) from the usual folders.

mod common;

use bristle::bench::plot::{PANEL_COLUMNS, PANEL_HEIGHT_PX, PANEL_WIDTH_PX};
use bristle::bench::{plot_svg, Knob, Row};
use resvg::{tiny_skia, usvg};

fn row(input: &str, knob: Knob, setting: f64, default: bool, wall_s: f64, error: f64) -> Row {
    Row {
        input: input.to_string(),
        knob,
        accuracy_knob: knob.is_accuracy(),
        setting,
        is_default: default,
        wall_s,
        cpu_s: wall_s,
        hausdorff_mm: error * 1.5,
        region_hausdorff_mm: error,
        area_error_mm: error / 10.0,
        tip_rms_mm: None,
        contact_rms_mm: None,
        next_distance_mm: None,
        observed_order: None,
        output_bytes: 30_000,
        curve_segments: 1_000,
    }
}

/// Rows shaped like BENCHMARKS.md's `bench --quick` table: ranges of under one decade (stamp
/// spacing: one error for all), and over three (bristles).
fn rows() -> Vec<Row> {
    let e = "example.json";
    let mut rows = vec![
        row(e, Knob::PhysicsStep, 0.5, false, 0.155, 0.0116),
        row(e, Knob::PhysicsStep, 0.25, true, 0.390, 0.0104),
        row(e, Knob::PhysicsStep, 0.125, false, 0.702, 0.0036),
        row(e, Knob::StampSpacing, 1.0, false, 0.308, 0.0104),
        row(e, Knob::StampSpacing, 0.5, true, 0.390, 0.0104),
        row(e, Knob::StampSpacing, 0.25, false, 0.299, 0.0104),
        row(e, Knob::Vertices, 3.0, false, 0.374, 0.153),
        row(e, Knob::Vertices, 4.0, false, 0.618, 0.048),
        row(e, Knob::Vertices, 6.0, true, 0.390, 0.0091),
        row(e, Knob::Bristles, 16.0, false, 0.152, 1.27),
        row(e, Knob::Bristles, 32.0, false, 0.122, 0.93),
        row(e, Knob::Bristles, 64.0, true, 0.390, 0.0007),
        row(e, Knob::Tolerance, 0.1, false, 0.453, 0.0848),
        row(e, Knob::Tolerance, 0.03, false, 0.548, 0.0253),
        row(e, Knob::Tolerance, 0.01, true, 0.390, 0.0084),
    ];
    rows[0].observed_order = Some(1.64);
    rows[1].observed_order = Some(2.11);
    rows[6].observed_order = Some(1.2);
    rows
}

/// Options with DejaVu Sans as the sans-serif family.
fn options() -> usvg::Options<'static> {
    let candidates = [
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/TTF/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    ];
    let font = candidates.iter().find_map(|p| std::fs::read(p).ok()).unwrap_or_else(|| {
        panic!("DejaVu Sans not found in {candidates:?}: install fonts-dejavu-core (.ci/run does)")
    });
    let mut opt = usvg::Options::default();
    let db = opt.fontdb_mut();
    db.load_font_data(font);
    db.set_sans_serif_family("DejaVu Sans");
    opt
}

/// A text of the plot: its string and its box in the canvas, px.
#[derive(Debug, Clone)]
struct Label {
    text: String,
    left: f32,
    right: f32,
    cy: f32,
    cx: f32,
}

/// A filled or stroked shape: its box and its colour.
#[derive(Debug, Clone)]
struct Shape {
    left: f32,
    top: f32,
    right: f32,
    bottom: f32,
    fill: Option<(u8, u8, u8)>,
    stroke: Option<(u8, u8, u8)>,
}

impl Shape {
    fn centre(&self) -> (f32, f32) {
        ((self.left + self.right) / 2.0, (self.top + self.bottom) / 2.0)
    }
    fn width(&self) -> f32 {
        self.right - self.left
    }
    fn height(&self) -> f32 {
        self.bottom - self.top
    }
}

fn colour(paint: &usvg::Paint) -> Option<(u8, u8, u8)> {
    match paint {
        usvg::Paint::Color(c) => Some((c.red, c.green, c.blue)),
        _ => None,
    }
}

fn collect(group: &usvg::Group, labels: &mut Vec<Label>, shapes: &mut Vec<Shape>) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => collect(g, labels, shapes),
            usvg::Node::Text(t) => {
                let b = t.abs_bounding_box();
                let text: String = t.chunks().iter().map(|c| c.text()).collect();
                labels.push(Label {
                    text,
                    left: b.left(),
                    right: b.right(),
                    cx: (b.left() + b.right()) / 2.0,
                    cy: (b.top() + b.bottom()) / 2.0,
                });
            }
            usvg::Node::Path(p) => {
                let b = p.abs_bounding_box();
                shapes.push(Shape {
                    left: b.left(),
                    top: b.top(),
                    right: b.right(),
                    bottom: b.bottom(),
                    fill: p.fill().and_then(|f| colour(f.paint())),
                    stroke: p.stroke().and_then(|s| colour(s.paint())),
                });
            }
            _ => {}
        }
    }
}

/// The panel (cell index) a point of the canvas is in.
fn cell(x: f32, y: f32) -> usize {
    let (col, line) = ((x / PANEL_WIDTH_PX as f32) as usize, (y / PANEL_HEIGHT_PX as f32) as usize);
    line * PANEL_COLUMNS + col
}

/// One axis's tick labels: (pixel position, value), in order of position.
type Ticks = Vec<(f32, f64)>;

/// The labels of `panel` that are numbers, grouped by `key` (rounded to a pixel); the group
/// `pick` chooses among those of at least two labels.
fn tick_group(
    labels: &[&Label],
    key: impl Fn(&Label) -> f32,
    position: impl Fn(&Label) -> f32,
    pick_max: bool,
) -> Ticks {
    let mut groups: Vec<(f32, Vec<&Label>)> = Vec::new();
    for l in labels.iter().copied().filter(|l| l.text.parse::<f64>().is_ok()) {
        let k = key(l);
        match groups.iter_mut().find(|(g, _)| (g - k).abs() < 1.0) {
            Some((_, members)) => members.push(l),
            None => groups.push((k, vec![l])),
        }
    }
    groups.retain(|(_, m)| m.len() >= 2);
    groups.sort_by(|a, b| a.0.total_cmp(&b.0));
    let group = if pick_max { groups.pop() } else { groups.into_iter().next() };
    let mut ticks: Ticks = group
        .map(|(_, m)| m.iter().map(|l| (position(l), l.text.parse().unwrap_or(f64::NAN))).collect())
        .unwrap_or_default();
    ticks.sort_by(|a, b| a.0.total_cmp(&b.0));
    ticks
}

/// The value at pixel `p` read off log-axis `ticks` as a reader would: interpolating (in log)
/// between the two labels around it (the nearest two outside them).
fn read(ticks: &Ticks, p: f32) -> f64 {
    let i = ticks.iter().position(|t| t.0 > p).unwrap_or(ticks.len() - 1).clamp(1, ticks.len() - 1);
    let ((p0, v0), (p1, v1)) = (ticks[i - 1], ticks[i]);
    let f = f64::from((p - p0) / (p1 - p0));
    10f64.powf(v0.log10() + f * (v1.log10() - v0.log10()))
}

/// The largest log gap between neighbouring labels: "one tick" on the axis.
fn tick_gap(ticks: &Ticks) -> f64 {
    ticks.windows(2).map(|w| (w[1].1.log10() - w[0].1.log10()).abs()).fold(0.0, f64::max)
}

const BLUE: (u8, u8, u8) = (0x1f, 0x77, 0xb4);
const RING: (u8, u8, u8) = (0x2c, 0xa0, 0x2c);
const RED: (u8, u8, u8) = (0xd6, 0x27, 0x28);
const ORANGE: (u8, u8, u8) = (0xe0, 0x8a, 0x00);

#[test]
fn every_panel_has_readable_ticks_on_both_axes() {
    let rows = rows();
    let svg = plot_svg(&rows).expect("plot draws");
    let tree = usvg::Tree::from_str(&svg, &options()).expect("the plot parses in usvg");
    let (mut labels, mut shapes) = (Vec::new(), Vec::new());
    collect(tree.root(), &mut labels, &mut shapes);
    assert!(labels.len() > 50, "text kept as text nodes with the font loaded: {}", labels.len());

    for (k, knob) in Knob::ALL.iter().enumerate() {
        let in_panel: Vec<&Label> = labels.iter().filter(|l| cell(l.cx, l.cy) == k).collect();
        let title = in_panel
            .iter()
            .find(|l| l.text.starts_with(knob.name()))
            .unwrap_or_else(|| panic!("{}: no title in {in_panel:?}", knob.name()));
        // x ticks: the lowest row of numbers; y ticks: the leftmost column, right-aligned.
        let x_ticks = tick_group(&in_panel, |l| l.cy, |l| l.cx, true);
        let y_ticks = tick_group(&in_panel, |l| l.right, |l| l.cy, false);
        println!("{}: title {:?}\n  x {x_ticks:?}\n  y {y_ticks:?}", knob.name(), title.text);
        assert!(x_ticks.len() >= 3, "{}: x tick labels {x_ticks:?}", knob.name());
        assert!(y_ticks.len() >= 3, "{}: y tick labels {y_ticks:?}", knob.name());
        // Log axes: the value rises by the same factor per pixel along each axis (x to the
        // right, time upwards).
        for (ticks, up) in [(&x_ticks, true), (&y_ticks, false)] {
            let per_px: Vec<f64> = ticks
                .windows(2)
                .map(|w| (w[1].1 / w[0].1).log10() / f64::from(w[1].0 - w[0].0))
                .collect();
            for s in &per_px {
                assert!(if up { *s > 0.0 } else { *s < 0.0 }, "{}: {ticks:?}", knob.name());
                assert!((s / per_px[0] - 1.0).abs() < 0.05, "{}: not log: {per_px:?}", knob.name());
            }
        }
        // Every dot (in the order drawn) read off both axes: within one tick, and within
        // 0.03 decades (7 %; the labels' centres and the dots are placed to the pixel, 0.004
        // to 0.012 decades here).
        let dots: Vec<&Shape> = shapes
            .iter()
            .filter(|s| s.fill == Some(BLUE) && (s.width() - 6.0).abs() < 0.5)
            .filter(|s| cell(s.centre().0, s.centre().1) == k)
            .collect();
        let panel_rows: Vec<&Row> = rows.iter().filter(|r| r.knob == *knob).collect();
        assert_eq!(dots.len(), panel_rows.len(), "{}: dots", knob.name());
        for (dot, r) in dots.iter().zip(&panel_rows) {
            let (cx, cy) = dot.centre();
            let (error, time) = (read(&x_ticks, cx), read(&y_ticks, cy));
            let (ex, ey) = ((error / r.region_hausdorff_mm).log10(), (time / r.wall_s).log10());
            println!("  {}: read {error:.5} mm {time:.4} s", r.setting);
            assert!(ex.abs() < tick_gap(&x_ticks) && ey.abs() < tick_gap(&y_ticks));
            assert!(ex.abs() < 0.03, "{}: error {error} for {r:?}", knob.name());
            assert!(ey.abs() < 0.03, "{}: time {time} for {r:?}", knob.name());
            // Its label, the setting, at one of its corners.
            let label = format!("{}", r.setting);
            assert!(
                in_panel.iter().any(|l| l.text == label
                    && (l.left > cx + 4.0 || l.right < cx - 4.0)
                    && l.left < cx + 12.0
                    && l.right > cx - 12.0
                    && (l.cy - cy).abs() < 15.0),
                "{}: no label {label} by its dot",
                knob.name()
            );
        }
        // The default ringed, around its dot.
        let rings: Vec<&Shape> = shapes
            .iter()
            .filter(|s| s.stroke == Some(RING) && s.fill.is_none())
            .filter(|s| cell(s.centre().0, s.centre().1) == k)
            .collect();
        assert_eq!(rings.len(), 1, "{}: rings {rings:?}", knob.name());
        let default = panel_rows.iter().position(|r| r.is_default).expect("a default row");
        let (rc, dc) = (rings[0].centre(), dots[default].centre());
        assert!((rc.0 - dc.0).abs() < 1.0 && (rc.1 - dc.1).abs() < 1.0, "{rc:?} {dc:?}");
        // The limit: a vertical orange line at 0.05 mm.
        let limit = shapes
            .iter()
            .find(|s| s.stroke == Some(ORANGE) && cell(s.centre().0, s.centre().1) == k)
            .unwrap_or_else(|| panic!("{}: no limit line", knob.name()));
        assert!(limit.height() > 150.0 && limit.width() < 3.0, "{limit:?}");
        let at = read(&x_ticks, limit.centre().0);
        assert!((at / 0.05 - 1.0).abs() < 0.03, "{}: limit reads {at}", knob.name());
    }

    // The front is drawn where it has two points or more: the fast-and-coarse end and the
    // accurate end of physics_step_mm (0.5 and 0.125; 0.25 is dominated by neither).
    let fronts: Vec<&Shape> = shapes.iter().filter(|s| s.stroke == Some(RED)).collect();
    assert!(fronts.iter().any(|s| cell(s.centre().0, s.centre().1) == 0), "{fronts:?}");
    // Titles: the observed orders, coarse to fine; none for the look knob.
    let texts: Vec<&str> = labels.iter().map(|l| l.text.as_str()).collect();
    assert!(texts.contains(&"physics_step_mm: observed order 1.64, 2.11"), "{texts:?}");
    assert!(texts.contains(&"vertices: observed order 1.20"), "{texts:?}");
    assert!(texts.contains(&"bristles: look knob, no order"), "{texts:?}");
    assert!(texts.contains(&"region Hausdorff error, mm") && texts.contains(&"wall time, s"));
}

#[test]
fn resvg_renders_the_tick_labels_as_glyphs() {
    let rows = rows();
    let svg = plot_svg(&rows).expect("plot draws");
    let tree = usvg::Tree::from_str(&svg, &options()).expect("the plot parses in usvg");
    let size = tree.size().to_int_size();
    assert_eq!(
        (size.width(), size.height()),
        (PANEL_WIDTH_PX * PANEL_COLUMNS as u32, PANEL_HEIGHT_PX * 2),
        "five panels and the legend, three to a row"
    );
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).expect("pixmap");
    resvg::render(&tree, tiny_skia::Transform::identity(), &mut pixmap.as_mut());
    let dir = common::scratch_dir("bench_plot");
    pixmap.save_png(dir.join("plot.png")).expect("png written");
    std::fs::write(dir.join("plot.svg"), &svg).expect("svg written");

    let (mut labels, mut shapes) = (Vec::new(), Vec::new());
    collect(tree.root(), &mut labels, &mut shapes);
    // Every numeric label (ticks and settings) has dark pixels in its box: glyphs, not
    // blanks.
    let dark = |l: &Label| {
        let (x0, x1) = (l.left.max(0.0) as u32, l.right as u32);
        let (y0, y1) = ((l.cy - 4.0).max(0.0) as u32, (l.cy + 4.0) as u32);
        (x0..=x1).flat_map(|x| (y0..=y1).map(move |y| (x, y))).any(|(x, y)| {
            pixmap.pixel(x, y).is_some_and(|p| u16::from(p.red()) + u16::from(p.green()) < 300)
        })
    };
    let numeric: Vec<&Label> = labels.iter().filter(|l| l.text.parse::<f64>().is_ok()).collect();
    assert!(numeric.len() > 60, "{}", numeric.len());
    for l in numeric {
        assert!(dark(l), "label {l:?} renders blank");
    }
    // The plot's background is white, its corners untouched.
    let corner = pixmap.pixel(1, 1).expect("pixel");
    assert_eq!((corner.red(), corner.green(), corner.blue()), (255, 255, 255));
}

#[test]
fn several_recordings_get_a_colour_each_and_a_legend_line() {
    let mut rows = rows();
    let other: Vec<Row> = rows
        .iter()
        .map(|r| Row {
            input: "fixtures/json/perfect_freehand_hey.json".into(),
            wall_s: r.wall_s * 2.0,
            ..r.clone()
        })
        .collect();
    rows.extend(other);
    let svg = plot_svg(&rows).expect("plot draws");
    let tree = usvg::Tree::from_str(&svg, &options()).expect("the plot parses in usvg");
    let (mut labels, mut shapes) = (Vec::new(), Vec::new());
    collect(tree.root(), &mut labels, &mut shapes);
    let texts: Vec<&str> = labels.iter().map(|l| l.text.as_str()).collect();
    assert!(texts.contains(&"example") && texts.contains(&"perfect_freehand_hey"), "{texts:?}");
    assert!(texts.contains(&"physics_step_mm: observed order 1.88 (median of 4)"), "{texts:?}");
    let dot_colours: std::collections::BTreeSet<_> = shapes
        .iter()
        .filter(|s| (s.width() - 6.0).abs() < 0.5 && cell(s.centre().0, s.centre().1) < 5)
        .filter_map(|s| s.fill)
        .collect();
    assert_eq!(dot_colours.len(), 2, "{dot_colours:?}");
}
