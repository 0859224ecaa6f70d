//! The bench's plot, drawn with plotters' SVG backend: one panel per knob, wall time (s)
//! against region Hausdorff error (mm) on log-log axes with labelled ticks and a grid, every
//! run a dot labelled by its setting, the default ringed, the Pareto front of each recording
//! as a line, the [`DEFAULT_ERROR_LIMIT_MM`] limit as a vertical line and the observed orders
//! of convergence in the panel's title. A last cell explains the marks (and names the
//! recordings when there are several).
//!
//! Panels are [`PANEL_WIDTH_PX`] by [`PANEL_HEIGHT_PX`], [`PANEL_COLUMNS`] to a row, in
//! [`Knob::ALL`] order.

use std::ops::Range;

use plotters::coord::combinators::{BindKeyPoints, LogCoord, WithKeyPoints};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{pareto_front, Knob, Row, DEFAULT_ERROR_LIMIT_MM};
use crate::error::{BristleError, Result};

/// Width of one panel, px.
pub const PANEL_WIDTH_PX: u32 = 440;
/// Height of one panel, px.
pub const PANEL_HEIGHT_PX: u32 = 340;
/// Panels per row.
pub const PANEL_COLUMNS: usize = 3;

/// Errors and times below these are drawn at them (a log axis has no zero), mm and s.
const ERROR_FLOOR_MM: f64 = 1e-5;
const TIME_FLOOR_S: f64 = 1e-5;

/// Colours of the recordings' dots and fronts when there are several (tab10 without its red,
/// which marks the front when there is one recording).
const INPUT_COLOURS: [RGBColor; 9] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0x17, 0xbe, 0xcf),
];
const FRONT_RED: RGBColor = RGBColor(0xd6, 0x27, 0x28);
const DEFAULT_RING: RGBColor = RGBColor(0x2c, 0xa0, 0x2c);
const LIMIT_ORANGE: RGBColor = RGBColor(0xe0, 0x8a, 0x00);

/// Room left around the values on a log axis: a factor, about 0.06 decades.
const MARGIN: f64 = 1.15;

/// A log axis: its range in whole decades and its ticks.
struct LogAxis {
    range: Range<f64>,
    /// Labelled ticks: 1, 2, 3, 5 per decade over one decade, 1, 2, 5 over two or three,
    /// else 1.
    labelled: Vec<f64>,
    /// Grid lines: 1..9 per decade.
    grid: Vec<f64>,
}

impl LogAxis {
    /// The decades around `values` (and `also`), with at least [`MARGIN`] to spare
    /// at each end.
    fn around(values: impl Iterator<Item = f64>, also: Option<f64>, floor: f64) -> LogAxis {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.chain(also) {
            let v = v.max(floor);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() || !hi.is_finite() {
            (lo, hi) = (floor, floor);
        }
        // The epsilons keep an exact power of ten (0.05 mm doubled) from rounding outward.
        let lo_exp = ((lo / MARGIN).max(floor).log10() + 1e-9).floor() as i32;
        let hi_exp = (((hi * MARGIN).log10() - 1e-9).ceil() as i32).max(lo_exp + 1);
        let mantissas: &[f64] = match hi_exp - lo_exp {
            1 => &[1.0, 2.0, 3.0, 5.0],
            2 | 3 => &[1.0, 2.0, 5.0],
            _ => &[1.0],
        };
        let (mut labelled, mut grid) = (Vec::new(), Vec::new());
        for e in lo_exp..=hi_exp {
            for m in 1..=9 {
                let v = times_power_of_ten(f64::from(m), e);
                if e == hi_exp && m > 1 {
                    break;
                }
                grid.push(v);
                if mantissas.contains(&f64::from(m)) {
                    labelled.push(v);
                }
            }
        }
        LogAxis {
            range: times_power_of_ten(1.0, lo_exp)..times_power_of_ten(1.0, hi_exp),
            labelled,
            grid,
        }
    }

    fn coord(&self) -> WithKeyPoints<LogCoord<f64>> {
        self.range
            .clone()
            .log_scale()
            .with_key_points(self.labelled.clone())
            .with_light_points(self.grid.clone())
    }
}

/// `m 10^e`, correctly rounded (0.005, not 5 x 0.001 = 0.005000000000000001).
fn times_power_of_ten(m: f64, e: i32) -> f64 {
    if e >= 0 {
        m * 10f64.powi(e)
    } else {
        m / 10f64.powi(-e)
    }
}

/// A tick label: the value with as many decimals as its first significant digit needs
/// ("0.002", "0.5", "20").
pub fn tick_label(v: f64) -> String {
    let decimals = (-v.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// A setting as its dot's label.
fn setting_label(v: f64) -> String {
    format!("{v}")
}

/// The panel's title: the knob and its observed orders of convergence (coarse to fine for
/// one recording; the median over every run for several).
fn title(knob: Knob, rows: &[&Row], inputs: usize) -> String {
    if !knob.is_accuracy() {
        return format!("{}: look knob, no order", knob.name());
    }
    let mut orders: Vec<f64> = rows.iter().filter_map(|r| r.observed_order).collect();
    if orders.is_empty() {
        return format!("{}: observed order -", knob.name());
    }
    if inputs <= 1 {
        let list: Vec<String> = orders.iter().map(|p| format!("{p:.2}")).collect();
        return format!("{}: observed order {}", knob.name(), list.join(", "));
    }
    orders.sort_by(f64::total_cmp);
    let n = orders.len();
    let median = if n % 2 == 1 { orders[n / 2] } else { (orders[n / 2 - 1] + orders[n / 2]) / 2.0 };
    format!("{}: observed order {median:.2} (median of {})", knob.name(), orders.len())
}

fn draw_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> BristleError {
    BristleError::internal(format!("cannot draw the bench plot: {e}"))
}

/// The recordings in `rows`, in order of first appearance.
fn inputs_of(rows: &[Row]) -> Vec<&str> {
    let mut inputs: Vec<&str> = Vec::new();
    for r in rows {
        if !inputs.contains(&r.input.as_str()) {
            inputs.push(&r.input);
        }
    }
    inputs
}

/// The colours of recording `i` of `n`: its dots and its front.
fn colours(i: usize, n: usize) -> (RGBColor, RGBColor) {
    if n <= 1 {
        (INPUT_COLOURS[0], FRONT_RED)
    } else {
        let c = INPUT_COLOURS[i % INPUT_COLOURS.len()];
        (c, c)
    }
}

/// The plot of `rows` as an SVG document.
pub fn plot_svg(rows: &[Row]) -> Result<String> {
    let knobs: Vec<Knob> =
        Knob::ALL.into_iter().filter(|k| rows.iter().any(|r| r.knob == *k)).collect();
    let cells = knobs.len() + 1;
    let columns = cells.min(PANEL_COLUMNS);
    let lines = cells.div_ceil(columns);
    let size = (PANEL_WIDTH_PX * columns as u32, PANEL_HEIGHT_PX * lines as u32);
    let inputs = inputs_of(rows);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_error)?;
        let areas = root.split_evenly((lines, columns));
        for (knob, area) in knobs.iter().zip(&areas) {
            let panel: Vec<&Row> = rows.iter().filter(|r| r.knob == *knob).collect();
            draw_panel(area, *knob, &panel, &inputs)?;
        }
        if let Some(area) = areas.get(knobs.len()) {
            draw_legend(area, &inputs)?;
        }
        root.present().map_err(draw_error)?;
    }
    Ok(svg)
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<WithKeyPoints<LogCoord<f64>>, WithKeyPoints<LogCoord<f64>>>,
>;

fn draw_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    knob: Knob,
    panel: &[&Row],
    inputs: &[&str],
) -> Result<()> {
    let error = |r: &Row| r.region_hausdorff_mm.max(ERROR_FLOOR_MM);
    let time = |r: &Row| r.wall_s.max(TIME_FLOOR_S);
    let x = LogAxis::around(
        panel.iter().map(|r| error(r)),
        Some(DEFAULT_ERROR_LIMIT_MM),
        ERROR_FLOOR_MM,
    );
    let y = LogAxis::around(panel.iter().map(|r| time(r)), None, TIME_FLOOR_S);
    let present: Vec<&str> =
        inputs.iter().copied().filter(|i| panel.iter().any(|r| r.input == *i)).collect();
    let mut chart: Chart = ChartBuilder::on(area)
        .caption(title(knob, panel, present.len()), ("sans-serif", 15))
        .margin(10)
        .margin_right(18)
        .x_label_area_size(42)
        .y_label_area_size(58)
        .build_cartesian_2d(x.coord(), y.coord())
        .map_err(draw_error)?;
    let x_label = |v: &f64| tick_label(*v);
    let y_label = |v: &f64| tick_label(*v);
    chart
        .configure_mesh()
        .x_desc("region Hausdorff error, mm")
        .y_desc("wall time, s")
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .bold_line_style(RGBColor(0xc8, 0xc8, 0xc8))
        .light_line_style(RGBColor(0xee, 0xee, 0xee))
        .draw()
        .map_err(draw_error)?;

    // The limit, across the panel's full height.
    let (y_lo, y_hi) = (y.range.start, y.range.end);
    chart
        .draw_series(LineSeries::new(
            [(DEFAULT_ERROR_LIMIT_MM, y_lo), (DEFAULT_ERROR_LIMIT_MM, y_hi)],
            LIMIT_ORANGE.stroke_width(2),
        ))
        .map_err(draw_error)?;
    let limit_label = format!("{DEFAULT_ERROR_LIMIT_MM} mm limit");
    chart
        .draw_series(std::iter::once(
            EmptyElement::at((DEFAULT_ERROR_LIMIT_MM, y_hi))
                + Text::new(
                    limit_label,
                    (4, 4),
                    ("sans-serif", 11).into_font().color(&LIMIT_ORANGE),
                ),
        ))
        .map_err(draw_error)?;

    let mut placed = Vec::new();
    for (i, input) in present.iter().enumerate() {
        let (dot, front_colour) =
            colours(inputs.iter().position(|n| n == input).unwrap_or(i), inputs.len());
        let runs: Vec<&Row> = panel.iter().copied().filter(|r| r.input == *input).collect();
        let mut front: Vec<(f64, f64)> =
            pareto_front(&runs).into_iter().map(|j| (error(runs[j]), time(runs[j]))).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        if front.len() > 1 {
            chart
                .draw_series(LineSeries::new(front, front_colour.stroke_width(2)))
                .map_err(draw_error)?;
        }
        draw_runs(&mut chart, &runs, dot, error, time, &mut placed)?;
    }
    Ok(())
}

/// Every run as a dot labelled by its setting, the default ringed. A label goes above and to
/// the right of its dot, or else to the first of the other corners where it stays inside the
/// plotting area and covers no label placed before it (`placed`: boxes in pixels) and no
/// other run's dot or ring.
fn draw_runs(
    chart: &mut Chart,
    runs: &[&Row],
    dot: RGBColor,
    error: impl Fn(&Row) -> f64,
    time: impl Fn(&Row) -> f64,
    placed: &mut Vec<[i32; 4]>,
) -> Result<()> {
    let label_font = ("sans-serif", 11).into_font().color(&RGBColor(0x44, 0x44, 0x44));
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let at: Vec<(i32, i32)> =
        runs.iter().map(|r| chart.backend_coord(&(error(r), time(r)))).collect();
    // The other runs' dots and rings, which a label must not cover either.
    let marks: Vec<[i32; 4]> = runs
        .iter()
        .zip(&at)
        .map(|(r, &(x, y))| {
            let m = if r.is_default { 8 } else { 4 };
            [x - m, y - m, x + m, y + m]
        })
        .collect();
    let mut offsets = Vec::new();
    for (i, r) in runs.iter().enumerate() {
        let (x, y) = at[i];
        let label = setting_label(r.setting);
        // About the advance of DejaVu Sans at the 8.9 px that plotters writes for size 11.
        let (w, h) = (label.len() as i32 * 6, 11);
        let candidates = [(6, -15), (6, 4), (-6 - w, -15), (-6 - w, 4), (9, -5), (-9 - w, -5)];
        let fits = |(dx, dy): (i32, i32)| {
            let b = [x + dx, y + dy, x + dx + w, y + dy + h];
            let inside = xs.start <= b[0] && b[2] <= xs.end && ys.start <= b[1] && b[3] <= ys.end;
            let meets = |p: &[i32; 4]| b[0] < p[2] && p[0] < b[2] && b[1] < p[3] && p[1] < b[3];
            let others = marks.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, m)| m);
            inside && !placed.iter().any(meets) && !others.into_iter().any(meets)
        };
        let (dx, dy) = candidates.into_iter().find(|c| fits(*c)).unwrap_or(candidates[0]);
        placed.push([x + dx, y + dy, x + dx + w, y + dy + h]);
        offsets.push((label, (dx, dy)));
    }
    chart
        .draw_series(runs.iter().zip(offsets).map(|(r, (label, offset))| {
            EmptyElement::at((error(r), time(r)))
                + Circle::new((0, 0), 3, dot.filled())
                + Text::new(label, offset, label_font.clone())
        }))
        .map_err(draw_error)?;
    chart
        .draw_series(
            runs.iter()
                .filter(|r| r.is_default)
                .map(|r| Circle::new((error(r), time(r)), 7, DEFAULT_RING.stroke_width(2))),
        )
        .map_err(draw_error)?;
    Ok(())
}

/// The last cell: what the marks mean, and the recordings' colours when there are several.
fn draw_legend(area: &DrawingArea<SVGBackend<'_>, Shift>, inputs: &[&str]) -> Result<()> {
    let font = ("sans-serif", 13).into_font();
    let (x0, mut y) = (30, 40);
    let step = 24;
    let text = |s: &str, x: i32, y: i32| Text::new(s.to_string(), (x, y - 7), font.clone());
    let e = draw_error;
    area.draw(&Circle::new((x0 + 10, y), 3, INPUT_COLOURS[0].filled())).map_err(e)?;
    area.draw(&text("a run; its label is the knob's setting", x0 + 30, y)).map_err(e)?;
    y += step;
    area.draw(&Circle::new((x0 + 10, y), 7, DEFAULT_RING.stroke_width(2))).map_err(e)?;
    area.draw(&text("the default setting", x0 + 30, y)).map_err(e)?;
    y += step;
    let front = if inputs.len() > 1 { INPUT_COLOURS[0] } else { FRONT_RED };
    area.draw(&PathElement::new([(x0, y), (x0 + 20, y)], front.stroke_width(2))).map_err(e)?;
    area.draw(&text("Pareto front: no other run is faster and closer", x0 + 30, y)).map_err(e)?;
    y += step;
    area.draw(&PathElement::new(
        [(x0 + 10, y - 8), (x0 + 10, y + 8)],
        LIMIT_ORANGE.stroke_width(2),
    ))
    .map_err(e)?;
    let limit = format!("limit on the defaults' error ({DEFAULT_ERROR_LIMIT_MM} mm)");
    area.draw(&text(&limit, x0 + 30, y)).map_err(e)?;
    y += step;
    area.draw(&text("errors against the knob's finest setting;", x0, y)).map_err(e)?;
    y += 18;
    area.draw(&text("order: observed order of convergence", x0, y)).map_err(e)?;
    if inputs.len() > 1 {
        y += step;
        for (i, input) in inputs.iter().enumerate() {
            let (c, _) = colours(i, inputs.len());
            area.draw(&Circle::new((x0 + 10, y), 4, c.filled())).map_err(e)?;
            let name = std::path::Path::new(input)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| input.to_string());
            area.draw(&text(&name, x0 + 30, y)).map_err(e)?;
            y += 18;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axis_spans_whole_decades_with_labelled_ticks() {
        let axis = LogAxis::around([0.0036, 0.0116].into_iter(), Some(0.05), ERROR_FLOOR_MM);
        assert_eq!(axis.range, 0.001..0.1);
        let labels: Vec<String> = axis.labelled.iter().map(|v| tick_label(*v)).collect();
        assert_eq!(labels, ["0.001", "0.002", "0.005", "0.01", "0.02", "0.05", "0.1"]);
        assert_eq!(axis.grid.len(), 19);
        // 0.09 mm is less than 0.06 decades below 0.1: the axis goes on to 1.
        let near = LogAxis::around([0.02, 0.09].into_iter(), None, ERROR_FLOOR_MM);
        assert_eq!(near.range, 0.01..1.0);
        // One decade: 1, 2, 3 and 5 labelled.
        let one = LogAxis::around([0.15, 0.7].into_iter(), None, TIME_FLOOR_S);
        assert_eq!(one.range, 0.1..1.0);
        let labels: Vec<String> = one.labelled.iter().map(|v| tick_label(*v)).collect();
        assert_eq!(labels, ["0.1", "0.2", "0.3", "0.5", "1"]);
        // Five decades: only the powers of ten are labelled.
        let wide = LogAxis::around([0.0007, 3.0].into_iter(), None, ERROR_FLOOR_MM);
        assert_eq!(wide.range, 0.0001..10.0);
        assert_eq!(wide.labelled.len(), 6);
    }

    #[test]
    fn zero_values_sit_on_the_floor() {
        let axis = LogAxis::around([0.0, 0.2].into_iter(), None, 1e-3);
        assert_eq!(axis.range, 0.001..1.0);
    }

    #[test]
    fn tick_labels_show_the_first_significant_digit() {
        assert_eq!(tick_label(0.002), "0.002");
        assert_eq!(tick_label(0.5), "0.5");
        assert_eq!(tick_label(1.0), "1");
        assert_eq!(tick_label(20.0), "20");
        assert_eq!(tick_label(0.0001), "0.0001");
    }
}
