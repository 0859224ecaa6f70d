//! Synthetic contact poses of a round brush pressed on the canvas, for benchmarks and tests
//! that must not depend on the physics (the paper's table 1 settings).
//!
//! Bristles are spread over the brush disc on a Vogel (sunflower) spiral, which fills a disc
//! evenly and deterministically. Coverage-preserving sizing (paper 4.1): `n` bristles of
//! diameter `d` cover about the disc's area when `n d^2 = D^2`, so
//! `d = thickness * D / sqrt(n)`. A pressed bristle lies on the paper over a contact length
//! of `CONTACT_LENGTH * D`, trailing behind the brush: its ellipse has half axes
//! `(d / 2 + CONTACT_LENGTH * D / 2, d / 2)` along the drag direction, with a deterministic
//! splay of up to +-0.25 rad.

use crate::stroke::{BristleContacts, ContactPose, StrokeContacts};

/// Contact length of a pressed bristle as a share of the brush diameter.
pub const CONTACT_LENGTH: f64 = 0.15;

/// A round brush for synthetic stamps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoundBrush {
    pub diameter_mm: f64,
    pub bristles: u32,
    /// Relative bristle thickness, 0..1 (1 covers the disc).
    pub thickness: f64,
}

impl RoundBrush {
    /// Bristle diameter, mm (coverage-preserving sizing, see the module notes).
    pub fn bristle_diameter_mm(&self) -> f64 {
        self.thickness * self.diameter_mm / (self.bristles.max(1) as f64).sqrt()
    }

    /// Contact ellipse of every bristle with the brush centred at `center_mm`, dragged along
    /// `drag_rad`, at stamp `stamp` and time `t_s`.
    pub fn poses(
        &self,
        center_mm: [f64; 2],
        drag_rad: f64,
        stamp: u32,
        t_s: f64,
    ) -> Vec<ContactPose> {
        let d = self.bristle_diameter_mm();
        let contact = CONTACT_LENGTH * self.diameter_mm;
        let a = 0.5 * d + 0.5 * contact;
        let b = 0.5 * d;
        // Centres stay inside the disc less the half contact length.
        let reach = (0.5 * self.diameter_mm - 0.5 * contact).max(0.0);
        let n = self.bristles.max(1);
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|i| {
                let r = reach * ((i as f64 + 0.5) / n as f64).sqrt();
                let phi = i as f64 * golden;
                let splay = 0.25 * (phi * 7.0).sin();
                ContactPose {
                    t_s,
                    stamp,
                    center_mm: [center_mm[0] + r * phi.cos(), center_mm[1] + r * phi.sin()],
                    radii_mm: [a, b],
                    angle_rad: drag_rad + splay,
                }
            })
            .collect()
    }

    /// A straight stroke from `from_mm` to `to_mm` with stamps every `spacing_mm`, every
    /// bristle in contact throughout (one run per bristle).
    pub fn straight_stroke(
        &self,
        from_mm: [f64; 2],
        to_mm: [f64; 2],
        spacing_mm: f64,
    ) -> StrokeContacts {
        let (dx, dy) = (to_mm[0] - from_mm[0], to_mm[1] - from_mm[1]);
        let length = (dx * dx + dy * dy).sqrt();
        let steps = (length / spacing_mm.max(1e-6)).ceil().max(1.0) as u32;
        let drag = dy.atan2(dx);
        let d = self.bristle_diameter_mm();
        let mut bristles: Vec<BristleContacts> = (0..self.bristles.max(1))
            .map(|id| BristleContacts { id, diameter_mm: d, runs: vec![Vec::new()] })
            .collect();
        for k in 0..=steps {
            let f = k as f64 / steps as f64;
            let c = [from_mm[0] + f * dx, from_mm[1] + f * dy];
            for (b, pose) in bristles.iter_mut().zip(self.poses(c, drag, k, f)) {
                b.runs[0].push(pose);
            }
        }
        StrokeContacts { bristles, stamp_count: steps + 1 }
    }
}
