//! The ten preset tips (paper section 3.6): point, blunt, curve, angle and fan, each round or
//! flat. A preset is plain [`BrushParams`]; `bristle brushes --save NAME` prints it as JSON.

use super::{BrushParams, CrossSection, LengthProfile, NamedSection, ProfileAxis, Tip};

/// Preset names with a one-line description, in listing order.
pub const PRESET_DESCRIPTIONS: [(&str, &str); 10] = [
    ("round-point", "round, tapering to a point (conical)"),
    ("round-blunt", "round, cut square with softened rim"),
    ("round-curve", "round, domed tip"),
    ("round-angle", "round, cut at a slant"),
    ("round-fan", "round, bristles splayed outward (mop)"),
    ("flat-point", "flat, tapering to a point at the middle"),
    ("flat-blunt", "flat, cut square"),
    ("flat-curve", "flat with a rounded end (filbert)"),
    ("flat-angle", "flat, cut at a slant (angular shader)"),
    ("flat-fan", "flat, bristles spread in a fan"),
];

/// Names of the presets, in listing order.
pub fn preset_names() -> Vec<&'static str> {
    PRESET_DESCRIPTIONS.iter().map(|(name, _)| *name).collect()
}

/// The preset called `name`.
pub fn preset(name: &str) -> Option<BrushParams> {
    let (section, shape) = name.split_once('-')?;
    let round = match section {
        "round" => true,
        "flat" => false,
        _ => return None,
    };
    // Profiles: [coordinate, fraction of length]; round tips over the radius, flat over x.
    // Non-fan tips still splay a little (rim bristles lean 3 degrees out), as a real brush's
    // belly does, so pressed bristles bend outward rather than into each other.
    const NATURAL: f64 = 6.0;
    let (along, points, fan_spread_deg): (ProfileAxis, Vec<[f64; 2]>, f64) = match (round, shape) {
        (true, "point") => {
            (ProfileAxis::Radius, vec![[0.0, 1.0], [0.4, 0.9], [0.75, 0.78], [1.0, 0.66]], NATURAL)
        }
        (true, "blunt") => {
            (ProfileAxis::Radius, vec![[0.0, 1.0], [0.75, 0.97], [1.0, 0.88]], NATURAL)
        }
        (true, "curve") => (
            ProfileAxis::Radius,
            vec![[0.0, 1.0], [0.4, 0.96], [0.7, 0.87], [0.9, 0.76], [1.0, 0.68]],
            NATURAL,
        ),
        (true, "angle") => (ProfileAxis::X, vec![[-1.0, 0.55], [1.0, 1.0]], NATURAL),
        (true, "fan") => (ProfileAxis::Radius, vec![[0.0, 1.0], [1.0, 0.9]], 50.0),
        (false, "point") => (ProfileAxis::X, vec![[-1.0, 0.5], [0.0, 1.0], [1.0, 0.5]], NATURAL),
        (false, "blunt") => {
            (ProfileAxis::X, vec![[-1.0, 0.92], [-0.85, 1.0], [0.85, 1.0], [1.0, 0.92]], NATURAL)
        }
        (false, "curve") => (
            ProfileAxis::X,
            vec![
                [-1.0, 0.62],
                [-0.7, 0.86],
                [-0.35, 0.97],
                [0.0, 1.0],
                [0.35, 0.97],
                [0.7, 0.86],
                [1.0, 0.62],
            ],
            NATURAL,
        ),
        (false, "angle") => (ProfileAxis::X, vec![[-1.0, 0.5], [1.0, 1.0]], NATURAL),
        (false, "fan") => (ProfileAxis::X, vec![[-1.0, 0.9], [0.0, 1.0], [1.0, 0.9]], 70.0),
        _ => return None,
    };
    let (size_mm, length_mm, bristles) = if round { (6.0, 14.0, 64) } else { (10.0, 14.0, 96) };
    Some(BrushParams {
        name: name.to_string(),
        size_mm,
        length_mm,
        bristles,
        stiffness: 0.5,
        thickness: 0.8,
        opacity: 0.4,
        color: "#1f2a44".to_string(),
        seed: 1,
        jitter_deg: 1.0,
        pressure_curve: Vec::new(),
        tip: Tip {
            cross_section: CrossSection::Named(if round {
                NamedSection::Round
            } else {
                NamedSection::Flat
            }),
            length_profile: LengthProfile { along, points },
            fan_spread_deg,
        },
    })
}

pub(super) fn round_point() -> BrushParams {
    preset("round-point").unwrap_or_else(|| unreachable!("round-point is a preset"))
}

/// Unit disc (diameter 1) as a 48-gon.
pub(super) fn round_outline() -> Vec<[f64; 2]> {
    let n = 48;
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [0.5 * a.cos(), 0.5 * a.sin()]
        })
        .collect()
}

/// 1 x 0.3 stadium: straight long sides, half-disc ends, as a polygon.
pub(super) fn flat_outline() -> Vec<[f64; 2]> {
    let r = 0.15;
    let cx = 0.5 - r;
    let per_end = 16;
    let mut points = Vec::with_capacity(2 * (per_end + 1));
    for (centre, start) in [(cx, -std::f64::consts::FRAC_PI_2), (-cx, std::f64::consts::FRAC_PI_2)]
    {
        for i in 0..=per_end {
            let a = start + std::f64::consts::PI * i as f64 / per_end as f64;
            points.push([centre + r * a.cos(), r * a.sin()]);
        }
    }
    points
}
