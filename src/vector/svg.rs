//! SVG writer: mm-sized document with a matching viewBox, one `<g>` per stroke (paint on the
//! group, inherited), one nonzero `<path id="s<stroke>-b<bristle>">` per bristle, the settings
//! JSON in `<metadata>`.
//!
//! Path data is relative (`c`, `l`) over coordinates rounded once to a fixed grid of
//! [`decimals`] digits, so rounding never accumulates and numbers stay short.

use std::fmt::Write;

use kurbo::{BezPath, PathEl, Point};

use super::Drawing;

/// Decimal digits for coordinates: rounding moves a point at most a twentieth of the tolerance.
pub fn decimals(tolerance_mm: f64) -> usize {
    let tol = if tolerance_mm.is_finite() && tolerance_mm > 0.0 {
        tolerance_mm
    } else {
        super::DEFAULT_TOLERANCE_MM
    };
    (10.0 / tol).log10().ceil().clamp(0.0, 9.0) as usize
}

/// Integer coordinates on the 10^-digits grid.
struct Grid {
    scale: f64,
    digits: usize,
}

impl Grid {
    fn new(digits: usize) -> Grid {
        Grid { scale: 10f64.powi(digits as i32), digits }
    }

    fn snap(&self, p: Point) -> (i64, i64) {
        ((p.x * self.scale).round() as i64, (p.y * self.scale).round() as i64)
    }

    /// Writes `v` grid units as a short decimal ("-.25", "3", "1.5").
    fn push(&self, out: &mut String, v: i64) {
        if !out.is_empty() && !out.ends_with(|c: char| c.is_ascii_alphabetic()) && v >= 0 {
            out.push(' ');
        }
        if v < 0 {
            out.push('-');
        }
        let a = v.unsigned_abs();
        let unit = 10u64.pow(self.digits as u32);
        let (int, frac) = (a / unit, a % unit);
        if frac == 0 {
            let _ = write!(out, "{int}");
            return;
        }
        let mut frac_s = format!("{frac:0width$}", width = self.digits);
        while frac_s.ends_with('0') {
            frac_s.pop();
        }
        if int == 0 {
            let _ = write!(out, ".{frac_s}");
        } else {
            let _ = write!(out, "{int}.{frac_s}");
        }
    }

    fn push_pair(&self, out: &mut String, d: (i64, i64)) {
        self.push(out, d.0);
        self.push(out, d.1);
    }
}

/// SVG path data of `path` with coordinates on a `digits` grid.
pub fn path_data(path: &BezPath, digits: usize) -> String {
    let grid = Grid::new(digits);
    let mut out = String::new();
    let mut cur = (0i64, 0i64);
    let mut start = (0i64, 0i64);
    let rel = |p: (i64, i64), from: (i64, i64)| (p.0 - from.0, p.1 - from.1);
    for el in path.elements() {
        match *el {
            PathEl::MoveTo(p) => {
                let q = grid.snap(p);
                out.push('M');
                grid.push_pair(&mut out, q);
                cur = q;
                start = q;
            }
            PathEl::LineTo(p) => {
                let q = grid.snap(p);
                out.push('l');
                grid.push_pair(&mut out, rel(q, cur));
                cur = q;
            }
            PathEl::QuadTo(p1, p2) => {
                let (q1, q2) = (grid.snap(p1), grid.snap(p2));
                out.push('q');
                grid.push_pair(&mut out, rel(q1, cur));
                grid.push_pair(&mut out, rel(q2, cur));
                cur = q2;
            }
            PathEl::CurveTo(p1, p2, p3) => {
                let (q1, q2, q3) = (grid.snap(p1), grid.snap(p2), grid.snap(p3));
                out.push('c');
                grid.push_pair(&mut out, rel(q1, cur));
                grid.push_pair(&mut out, rel(q2, cur));
                grid.push_pair(&mut out, rel(q3, cur));
                cur = q3;
            }
            PathEl::ClosePath => {
                out.push('z');
                cur = start;
            }
        }
    }
    out
}

/// Escapes text for XML character data.
fn escape_xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            _ => out.push(c),
        }
    }
    out
}

/// Shortest decimal for a view-box number (mm), on the same grid as the paths.
fn number(v: f64, digits: usize) -> String {
    let grid = Grid::new(digits);
    let mut s = String::new();
    grid.push(&mut s, (v * grid.scale).round() as i64);
    if s.starts_with('.') {
        s.insert(0, '0');
    } else if s.starts_with("-.") {
        s.insert(1, '0');
    }
    s
}

/// The drawing as an SVG document.
pub fn write_svg(d: &Drawing) -> String {
    let digits = decimals(d.tolerance_mm);
    let [x, y, w, h] = d.view_box_mm;
    let (xs, ys, ws, hs) =
        (number(x, digits), number(y, digits), number(w, digits), number(h, digits));
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{ws}mm\" height=\"{hs}mm\" \
         viewBox=\"{xs} {ys} {ws} {hs}\">"
    );
    let _ = writeln!(out, "<metadata>{}</metadata>", escape_xml(&d.metadata_json));
    for (si, stroke) in d.strokes.iter().enumerate() {
        let [r, g, b] = stroke.paint.color;
        let opacity = stroke.paint.opacity.clamp(0.0, 1.0);
        let _ = writeln!(
            out,
            "<g id=\"s{si}\" fill=\"#{r:02x}{g:02x}{b:02x}\" fill-opacity=\"{}\">",
            number(opacity, 4)
        );
        for sweep in &stroke.sweeps {
            if sweep.path.elements().is_empty() {
                continue;
            }
            let _ = writeln!(
                out,
                "<path id=\"s{si}-b{}\" fill-rule=\"nonzero\" d=\"{}\"/>",
                sweep.id,
                path_data(&sweep.path, digits)
            );
        }
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digits_follow_the_tolerance() {
        assert_eq!(decimals(0.01), 3);
        assert_eq!(decimals(0.1), 2);
        assert_eq!(decimals(0.001), 4);
        assert_eq!(decimals(f64::NAN), 3);
    }

    #[test]
    fn relative_data_does_not_accumulate_rounding() {
        let mut p = BezPath::new();
        p.move_to((0.0004, 1.2344));
        for k in 1..=1000 {
            p.line_to((0.0004 + 0.0013 * k as f64, 1.2344));
        }
        p.close_path();
        let d = path_data(&p, 3);
        assert!(d.starts_with("M0 1.234l"), "{d}");
        // Sum of the relative x steps lands on the rounded absolute end, 1.3004 -> 1.3.
        let steps: i64 = d
            .trim_start_matches("M0 1.234")
            .split('l')
            .filter(|s| !s.is_empty())
            .map(|s| {
                let x = s.trim_end_matches('z').split(' ').next().unwrap_or("0");
                (x.parse::<f64>().unwrap() * 1000.0).round() as i64
            })
            .sum();
        assert_eq!(steps, 1300);
        assert_eq!(number(-0.25, 3), "-0.25");
        assert_eq!(number(12.0, 3), "12");
    }
}
