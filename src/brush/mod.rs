//! Brushes: tip shapes, presets, bristle placement and the stylus-to-brush pose (SPEC.md 5).
//!
//! A brush is described by [`BrushParams`] (serde JSON, so presets can be saved, edited and
//! loaded back) and built into a [`Brush`]: one [`BristleSpec`] per bristle with its root in
//! the ferrule's cross-section, rest length from the tip's length profile, direction (fan
//! spread) and a coverage-preserving diameter. Placement is Poisson-disk sampling with a
//! seeded generator, so a seed always gives the same brush. [`pose`] maps stylus samples to
//! the ferrule pose (position, tilt, twist as a quaternion, pressure to height).
//!
//! Brush frame (SPEC.md 3): origin at the ferrule centre, +z along the handle toward the tip,
//! +x along a flat brush's width; millimetres here, SI inside the physics.

mod placement;
pub mod pose;
mod presets;

use serde::{Deserialize, Serialize};

use crate::error::{out_of_range, within, BristleError, Result};

pub use placement::SplitMix64;
pub use pose::{FerrulePose, PressureMapping};
pub use presets::{preset, preset_names, PRESET_DESCRIPTIONS};

/// Most bristles a brush may have.
pub const MAX_BRISTLES: u32 = 4096;

/// Ranges (inclusive) of the numeric brush parameters, shared by brush JSON files and the
/// command line's overrides. Each means something physically; outside them a brush is
/// either not a brush or a render runs away (a 0.01 mm brush of 8 bristles stamps half a
/// million poses along a 10 cm stroke).
pub mod ranges {
    /// Brush size (round diameter, flat width), mm: a fine liner to a wide wall brush.
    pub const SIZE_MM: (f64, f64) = (0.1, 300.0);
    /// Length of the longest bristle, mm.
    pub const LENGTH_MM: (f64, f64) = (0.5, 300.0);
    /// Simulated bristles.
    pub const BRISTLES: (u32, u32) = (1, super::MAX_BRISTLES);
    /// Stiffness, thickness and opacity: fractions.
    pub const FRACTION: (f64, f64) = (0.0, 1.0);
    /// Random lean of a bristle from its ideal direction, degrees.
    pub const JITTER_DEG: (f64, f64) = (0.0, 30.0);
    /// Full opening angle of a fan, degrees.
    pub const FAN_SPREAD_DEG: (f64, f64) = (0.0, 170.0);
    /// Coordinates of a cross-section polygon, in units of the brush size.
    pub const SECTION: (f64, f64) = (-100.0, 100.0);
    /// Rest length of a bristle as a fraction of the longest (a length profile's values).
    pub const LENGTH_FRACTION: (f64, f64) = (0.01, 1.0);
}
/// Young's modulus of nylon, Pa: the modulus at stiffness 0.5.
pub const NYLON_YOUNGS_MODULUS_PA: f64 = 3.0e9;
/// Density of nylon, kg/m^3.
pub const NYLON_DENSITY_KG_M3: f64 = 1150.0;

/// A named cross-section or a user polygon, in units of the brush size (x along the width).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(untagged)]
pub enum CrossSection {
    /// `"round"` (a disc of diameter 1) or `"flat"` (a 1 x 0.3 rectangle with rounded ends).
    Named(NamedSection),
    /// A simple polygon `[[x, y], ...]` (at least 3 points), scaled by `size_mm`.
    Polygon(Vec<[f64; 2]>),
}

#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum NamedSection {
    Round,
    Flat,
}

/// Which coordinate of a root the length profile is a function of.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ProfileAxis {
    /// Distance from the centre over the outline's largest distance, 0..1.
    Radius,
    /// Position across the width over the outline's half width, -1..1.
    X,
}

/// Bristle rest length over the cross-section, as a fraction of `length_mm`: piecewise linear
/// through `points` (`[coordinate, fraction]`, coordinates increasing), constant beyond them.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LengthProfile {
    pub along: ProfileAxis,
    pub points: Vec<[f64; 2]>,
}

/// A tip shape: cross-section outline, length profile and fan spread.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Tip {
    pub cross_section: CrossSection,
    pub length_profile: LengthProfile,
    /// Full opening angle of a fan, degrees: a bristle at the rim leaves the ferrule at half
    /// this angle from the axis, one at the centre straight down; 0 for parallel bristles.
    #[serde(default)]
    pub fan_spread_deg: f64,
}

/// Everything that defines a brush. Missing fields take the `round-point` preset's values.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct BrushParams {
    pub name: String,
    /// Diameter of a round brush, width of a flat one, mm.
    pub size_mm: f64,
    /// Length of the longest bristle outside the ferrule, mm.
    pub length_mm: f64,
    /// Number of simulated bristles, 1..4096.
    pub bristles: u32,
    /// 0 (soft) .. 1 (stiff): Young's modulus on a log scale around nylon, and how far full
    /// pressure pushes the brush down (see `docs/BRUSHES.md`).
    pub stiffness: f64,
    /// 0..1: bristle diameter relative to the one that exactly keeps coverage.
    pub thickness: f64,
    /// Paint opacity, 0..1.
    pub opacity: f64,
    /// Paint colour, `#rrggbb` or `#rgb`.
    pub color: String,
    /// Seed of the bristle placement (and direction jitter).
    pub seed: u64,
    /// Largest random lean of a bristle from its ideal direction, degrees. Real bristles are
    /// never perfectly parallel; the jitter also decides which way a bristle pressed straight
    /// into the canvas bends, which an exactly axial rod cannot.
    pub jitter_deg: f64,
    /// User pressure curve: points `[stylus, effective]` in 0..1, stylus increasing, joined
    /// linearly from (0, 0) to (1, 1). Empty: effective pressure = stylus pressure.
    pub pressure_curve: Vec<[f64; 2]>,
    pub tip: Tip,
}

impl Default for BrushParams {
    fn default() -> Self {
        presets::round_point()
    }
}

/// One bristle of a built brush (brush frame, mm).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct BristleSpec {
    pub id: u32,
    pub diameter_mm: f64,
    /// Where the bristle leaves the ferrule (z = 0), mm.
    pub root_mm: [f64; 3],
    /// Length from the root to the tip, mm.
    pub rest_length_mm: f64,
    /// Unit direction from the root toward the tip at rest.
    pub direction: [f64; 3],
}

impl BristleSpec {
    /// Rest position of the tip, brush frame, mm.
    pub fn rest_tip_mm(&self) -> [f64; 3] {
        let (r, d, l) = (self.root_mm, self.direction, self.rest_length_mm);
        [r[0] + d[0] * l, r[1] + d[1] * l, r[2] + d[2] * l]
    }
}

/// A built brush: parameters and bristles in id order.
#[derive(Clone, Debug, PartialEq)]
pub struct Brush {
    pub params: BrushParams,
    pub bristles: Vec<BristleSpec>,
    /// Young's modulus of every bristle, Pa.
    pub youngs_modulus_pa: f64,
    /// Bristle density, kg/m^3.
    pub density_kg_m3: f64,
    /// Pressure to ferrule height.
    pub pressure: PressureMapping,
    /// The cross-section outline at the ferrule (brush frame, z = 0), mm.
    pub outline_mm: Vec<[f64; 2]>,
    /// Extents over all bristles, computed once (poses are built per stamp).
    extents: Extents,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Extents {
    reach_along_axis_mm: f64,
    reach_radius_mm: f64,
    max_diameter_mm: f64,
}

impl Extents {
    fn of(bristles: &[BristleSpec]) -> Extents {
        let fold = |f: &dyn Fn(&BristleSpec) -> f64| bristles.iter().map(f).fold(0.0, f64::max);
        Extents {
            reach_along_axis_mm: fold(&|b| b.rest_tip_mm()[2]),
            reach_radius_mm: fold(&|b| {
                b.root_mm[0].hypot(b.root_mm[1]) + b.rest_length_mm + b.diameter_mm
            }),
            max_diameter_mm: fold(&|b| b.diameter_mm),
        }
    }
}

impl Brush {
    /// Validates `params` and places the bristles.
    pub fn build(params: &BrushParams) -> Result<Brush> {
        validate(params)?;
        let outline = outline_mm(params);
        let area = polygon_area(&outline).abs();
        let count = params.bristles as usize;
        let roots = placement::poisson_disk(&outline, count, params.seed);
        let diameter_mm = bristle_diameter_mm(area, count, params.thickness);
        let max_radius = outline.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
        let half_width = outline.iter().map(|p| p[0].abs()).fold(0.0, f64::max);
        let spread = params.tip.fan_spread_deg.to_radians() / 2.0;
        let mut rng = SplitMix64::new(params.seed ^ 0x6a69_7474_6572);
        let bristles = roots
            .iter()
            .enumerate()
            .map(|(i, root)| {
                let radius = root[0].hypot(root[1]);
                let coordinate = match params.tip.length_profile.along {
                    ProfileAxis::Radius => radius / max_radius,
                    ProfileAxis::X => root[0] / half_width,
                };
                let fraction = profile_value(&params.tip.length_profile.points, coordinate);
                // Fan: leaning outward in proportion to the distance from the centre.
                let lean = spread * (radius / max_radius).min(1.0);
                let (dx, dy) =
                    if radius > 0.0 { (root[0] / radius, root[1] / radius) } else { (1.0, 0.0) };
                let fan = glam::DVec3::new(lean.sin() * dx, lean.sin() * dy, lean.cos());
                let direction = jittered(fan, params.jitter_deg.to_radians(), &mut rng);
                BristleSpec {
                    id: i as u32,
                    diameter_mm,
                    root_mm: [root[0], root[1], 0.0],
                    rest_length_mm: params.length_mm * fraction,
                    direction: direction.to_array(),
                }
            })
            .collect::<Vec<BristleSpec>>();
        Ok(Brush {
            extents: Extents::of(&bristles),
            params: params.clone(),
            bristles,
            youngs_modulus_pa: youngs_modulus_pa(params.stiffness),
            density_kg_m3: NYLON_DENSITY_KG_M3,
            pressure: PressureMapping::new(params),
            outline_mm: outline,
        })
    }

    /// Largest distance of a rest tip below the ferrule along the handle, mm.
    pub fn reach_along_axis_mm(&self) -> f64 {
        self.extents.reach_along_axis_mm
    }

    /// Radius of a ball around the ferrule centre holding every bristle whatever its shape
    /// (bristles are inextensible), mm.
    pub fn reach_radius_mm(&self) -> f64 {
        self.extents.reach_radius_mm
    }

    /// Largest bristle diameter, mm.
    pub fn max_bristle_diameter_mm(&self) -> f64 {
        self.extents.max_diameter_mm
    }

    /// Paint colour as 8-bit RGB.
    pub fn color_rgb(&self) -> [u8; 3] {
        parse_color(&self.params.color).unwrap_or([0, 0, 0])
    }
}

/// `direction` leaned by a random angle up to `max_rad` toward a random side.
fn jittered(direction: glam::DVec3, max_rad: f64, rng: &mut SplitMix64) -> glam::DVec3 {
    let angle = max_rad * rng.next_f64().sqrt();
    let side = std::f64::consts::TAU * rng.next_f64();
    let ortho = direction.any_orthonormal_vector();
    let axis = ortho * side.cos() + direction.cross(ortho) * side.sin();
    (glam::DQuat::from_axis_angle(axis, angle) * direction).normalize()
}

/// Young's modulus for stiffness 0..1: log scale, 0.3 GPa (soft) .. 3 GPa (nylon, 0.5) ..
/// 30 GPa (stiff).
pub fn youngs_modulus_pa(stiffness: f64) -> f64 {
    NYLON_YOUNGS_MODULUS_PA * 10f64.powf(2.0 * (stiffness.clamp(0.0, 1.0) - 0.5))
}

/// Diameter that makes `count` discs cover `area_mm2` exactly, scaled by thickness
/// (0 gives a tenth of it, 1 the full diameter), mm.
pub fn bristle_diameter_mm(area_mm2: f64, count: usize, thickness: f64) -> f64 {
    let full = 2.0 * (area_mm2 / (count.max(1) as f64 * std::f64::consts::PI)).sqrt();
    full * (0.1 + 0.9 * thickness.clamp(0.0, 1.0))
}

/// The cross-section outline scaled to the brush size, mm.
pub fn outline_mm(params: &BrushParams) -> Vec<[f64; 2]> {
    let unit = match &params.tip.cross_section {
        CrossSection::Named(NamedSection::Round) => presets::round_outline(),
        CrossSection::Named(NamedSection::Flat) => presets::flat_outline(),
        CrossSection::Polygon(points) => points.clone(),
    };
    unit.iter().map(|p| [p[0] * params.size_mm, p[1] * params.size_mm]).collect()
}

/// Signed area (shoelace), positive counter-clockwise in a y-up frame.
pub fn polygon_area(points: &[[f64; 2]]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

/// Piecewise linear through `points`, constant beyond the ends.
pub(crate) fn profile_value(points: &[[f64; 2]], x: f64) -> f64 {
    let Some(first) = points.first() else { return 1.0 };
    if x <= first[0] {
        return first[1];
    }
    for w in points.windows(2) {
        if x <= w[1][0] {
            let span = w[1][0] - w[0][0];
            let f = if span > 0.0 { (x - w[0][0]) / span } else { 1.0 };
            return w[0][1] + (w[1][1] - w[0][1]) * f;
        }
    }
    points[points.len() - 1][1]
}

/// `#rrggbb` or `#rgb` to RGB.
pub fn parse_color(text: &str) -> Option<[u8; 3]> {
    let hex = text.strip_prefix('#')?;
    if !hex.is_ascii() {
        return None;
    }
    let digit = |s: &str| u8::from_str_radix(s, 16).ok();
    match hex.len() {
        6 => Some([digit(&hex[0..2])?, digit(&hex[2..4])?, digit(&hex[4..6])?]),
        3 => {
            let mut rgb = [0u8; 3];
            for (i, c) in hex.chars().enumerate() {
                rgb[i] = digit(&c.to_string())? * 17;
            }
            Some(rgb)
        }
        _ => None,
    }
}

fn validate(p: &BrushParams) -> Result<()> {
    // Errors are placed at the field ("size_mm: must be in ..."), so a brush file's error
    // reads `FILE: FIELD: message`.
    let bad = |field: &str, msg: String| Err(BristleError::usage(msg).at(field));
    let range = |field: &str, v: f64, r: (f64, f64), unit: &str| {
        if within(v, r) {
            Ok(())
        } else {
            bad(field, out_of_range(v, r, unit))
        }
    };
    range("size_mm", p.size_mm, ranges::SIZE_MM, "mm")?;
    range("length_mm", p.length_mm, ranges::LENGTH_MM, "mm")?;
    if !(ranges::BRISTLES.0..=ranges::BRISTLES.1).contains(&p.bristles) {
        return bad("bristles", out_of_range(p.bristles, ranges::BRISTLES, ""));
    }
    for (field, v) in
        [("stiffness", p.stiffness), ("thickness", p.thickness), ("opacity", p.opacity)]
    {
        range(field, v, ranges::FRACTION, "")?;
    }
    if parse_color(&p.color).is_none() {
        return bad("color", format!("must be #rrggbb or #rgb, got {:?}", p.color));
    }
    let mut last = -1.0;
    for (i, q) in p.pressure_curve.iter().enumerate() {
        if !(within(q[0], ranges::FRACTION) && within(q[1], ranges::FRACTION)) || q[0] < last {
            return bad(
                "pressure_curve",
                format!("point {i} must lie in 0 ..= 1 with increasing stylus pressure"),
            );
        }
        last = q[0];
    }
    range("jitter_deg", p.jitter_deg, ranges::JITTER_DEG, "degrees")?;
    let tip = &p.tip;
    range("tip.fan_spread_deg", tip.fan_spread_deg, ranges::FAN_SPREAD_DEG, "degrees")?;
    if let CrossSection::Polygon(points) = &tip.cross_section {
        if points.len() < 3 || points.iter().flatten().any(|&v| !within(v, ranges::SECTION)) {
            return bad(
                "tip.cross_section",
                format!(
                    "needs at least 3 points [x, y] with coordinates in {} ..= {}",
                    ranges::SECTION.0,
                    ranges::SECTION.1
                ),
            );
        }
        if polygon_area(points).abs() < 1e-6 {
            return bad("tip.cross_section", "encloses no area".into());
        }
    }
    let profile = &tip.length_profile.points;
    if profile.is_empty() {
        return bad(
            "tip.length_profile.points",
            "needs at least one [coordinate, fraction]".into(),
        );
    }
    let mut last = f64::NEG_INFINITY;
    for (i, q) in profile.iter().enumerate() {
        if !q[0].is_finite() || q[0] < last || !within(q[1], ranges::LENGTH_FRACTION) {
            return bad(
                "tip.length_profile.points",
                format!(
                    "point {i} must have increasing coordinate and fraction in {} ..= {}",
                    ranges::LENGTH_FRACTION.0,
                    ranges::LENGTH_FRACTION.1
                ),
            );
        }
        last = q[0];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(f: impl FnOnce(&mut BrushParams)) -> BrushParams {
        let mut p = preset("round-blunt").unwrap();
        f(&mut p);
        p
    }

    #[test]
    fn every_preset_builds_with_roots_inside_and_lengths_from_the_profile() {
        assert_eq!(preset_names().len(), 10);
        for name in preset_names() {
            let params = preset(name).unwrap();
            assert_eq!(params.name, name);
            let brush = Brush::build(&params).unwrap();
            assert_eq!(brush.bristles.len(), params.bristles as usize);
            let outline = outline_mm(&params);
            for b in &brush.bristles {
                assert!(placement::inside(&outline, [b.root_mm[0], b.root_mm[1]]), "{name}");
                assert!(b.rest_length_mm > 0.0 && b.rest_length_mm <= params.length_mm + 1e-12);
                let d = b.direction;
                assert!(((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn coverage_is_kept_across_bristle_counts() {
        for count in [10, 50, 100] {
            let brush = Brush::build(&with(|p| {
                p.bristles = count;
                p.thickness = 1.0;
            }))
            .unwrap();
            let d = brush.bristles[0].diameter_mm;
            let covered = count as f64 * std::f64::consts::PI * d * d / 4.0;
            let area = polygon_area(&outline_mm(&brush.params)).abs();
            assert!((covered / area - 1.0).abs() < 1e-12, "{count}: {covered} vs {area}");
        }
        let half = Brush::build(&with(|p| p.thickness = 0.5)).unwrap();
        let full = Brush::build(&with(|p| p.thickness = 1.0)).unwrap();
        let ratio = half.bristles[0].diameter_mm / full.bristles[0].diameter_mm;
        assert!((ratio - 0.55).abs() < 1e-12);
    }

    #[test]
    fn placement_is_deterministic_per_seed() {
        let a = Brush::build(&with(|p| p.seed = 7)).unwrap();
        let b = Brush::build(&with(|p| p.seed = 7)).unwrap();
        let c = Brush::build(&with(|p| p.seed = 8)).unwrap();
        assert_eq!(a.bristles, b.bristles);
        let moved = a.bristles.iter().zip(&c.bristles).filter(|(x, y)| x.root_mm != y.root_mm);
        assert!(moved.count() > a.bristles.len() / 2);
    }

    #[test]
    fn poisson_disk_keeps_bristles_apart() {
        let brush = Brush::build(&with(|p| p.bristles = 200)).unwrap();
        let area = polygon_area(&outline_mm(&brush.params)).abs();
        let hex_spacing = (2.0 * area / (3f64.sqrt() * 200.0)).sqrt();
        let mut min_dist = f64::INFINITY;
        for (i, a) in brush.bristles.iter().enumerate() {
            for b in &brush.bristles[i + 1..] {
                let d = (a.root_mm[0] - b.root_mm[0]).hypot(a.root_mm[1] - b.root_mm[1]);
                min_dist = min_dist.min(d);
            }
        }
        // Dart throwing reaches about 0.5..0.8 of the hexagonal spacing; white noise would
        // give pairs far closer (expected minimum ~0.05 of it for 200 points).
        assert!(min_dist > 0.4 * hex_spacing, "{min_dist} vs {hex_spacing}");
    }

    #[test]
    fn tip_shapes_give_their_profiles() {
        let point = Brush::build(&preset("round-point").unwrap()).unwrap();
        let centre = point.bristles.iter().min_by(|a, b| {
            a.root_mm[0].hypot(a.root_mm[1]).total_cmp(&b.root_mm[0].hypot(b.root_mm[1]))
        });
        let rim = point.bristles.iter().max_by(|a, b| {
            a.root_mm[0].hypot(a.root_mm[1]).total_cmp(&b.root_mm[0].hypot(b.root_mm[1]))
        });
        assert!(centre.unwrap().rest_length_mm > rim.unwrap().rest_length_mm * 1.5);
        // Angle: long at +x, short at -x.
        let angle = Brush::build(&preset("flat-angle").unwrap()).unwrap();
        let by_x = |b: &&BristleSpec| b.root_mm[0];
        let left = angle.bristles.iter().min_by(|a, b| by_x(a).total_cmp(&by_x(b))).unwrap();
        let right = angle.bristles.iter().max_by(|a, b| by_x(a).total_cmp(&by_x(b))).unwrap();
        assert!(right.rest_length_mm > left.rest_length_mm * 1.5);
        // Fan: rim bristles lean outward.
        let fan = Brush::build(&preset("flat-fan").unwrap()).unwrap();
        let edge = fan.bristles.iter().max_by(|a, b| by_x(a).total_cmp(&by_x(b))).unwrap();
        assert!(edge.direction[0] > 0.3 && edge.direction[2] < 0.95);
        let tips_span = fan.bristles.iter().map(|b| b.rest_tip_mm()[0]).fold(0.0, f64::max);
        assert!(tips_span > fan.params.size_mm);
    }

    #[test]
    fn user_tip_round_trips_through_json() {
        let json = r##"{"name": "wedge", "bristles": 30, "color": "#a0f",
            "tip": {"cross_section": [[-0.5, -0.2], [0.5, -0.2], [0.0, 0.4]],
                    "length_profile": {"along": "x", "points": [[-1, 0.5], [1, 1]]}}}"##;
        let params: BrushParams = serde_json::from_str(json).unwrap();
        assert_eq!(params.size_mm, preset("round-point").unwrap().size_mm);
        let brush = Brush::build(&params).unwrap();
        assert_eq!(brush.bristles.len(), 30);
        assert_eq!(brush.color_rgb(), [0xaa, 0x00, 0xff]);
        let text = serde_json::to_string(&params).unwrap();
        let back: BrushParams = serde_json::from_str(&text).unwrap();
        assert_eq!(back, params);
        for name in preset_names() {
            let p = preset(name).unwrap();
            let back: BrushParams =
                serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
            assert_eq!(back, p);
        }
    }

    #[test]
    fn bad_parameters_are_usage_errors() {
        let cases: Vec<(BrushParams, &str)> = vec![
            (with(|p| p.bristles = 0), "bristles"),
            (with(|p| p.bristles = 5000), "bristles"),
            (with(|p| p.size_mm = f64::NAN), "size_mm"),
            (with(|p| p.stiffness = 1.5), "stiffness"),
            (with(|p| p.color = "red".into()), "color"),
            (with(|p| p.pressure_curve = vec![[0.5, 0.5], [0.2, 0.9]]), "pressure_curve"),
            (
                with(|p| p.tip.cross_section = CrossSection::Polygon(vec![[0.0, 0.0], [1.0, 1.0]])),
                "cross_section",
            ),
            (with(|p| p.tip.length_profile.points.clear()), "length_profile"),
            (with(|p| p.tip.length_profile.points = vec![[0.0, 0.001]]), "length_profile"),
            (with(|p| p.jitter_deg = 31.0), "jitter_deg"),
        ];
        for (params, field) in cases {
            let err = Brush::build(&params).unwrap_err();
            assert_eq!(err.kind, crate::error::ErrorKind::Usage);
            assert!(err.to_string().contains(field), "{err}");
        }
        assert!(serde_json::from_str::<BrushParams>(r#"{"sise_mm": 3}"#).is_err());
        let err = Brush::build(&with(|p| p.size_mm = 0.05)).unwrap_err();
        assert_eq!(err.to_string(), "size_mm: must be in 0.1 ..= 300 mm, got 0.05");
        let (size, length) = (ranges::SIZE_MM, ranges::LENGTH_MM);
        for (size, length) in [(size.0, length.0), (size.1, length.1)] {
            assert!(Brush::build(&with(|p| (p.size_mm, p.length_mm) = (size, length))).is_ok());
        }
    }

    #[test]
    fn stiffness_maps_to_modulus_on_a_log_scale() {
        assert!((youngs_modulus_pa(0.5) - 3.0e9).abs() < 1.0);
        assert!((youngs_modulus_pa(0.0) - 3.0e8).abs() < 1.0);
        assert!((youngs_modulus_pa(1.0) - 3.0e10).abs() < 10.0);
    }
}
