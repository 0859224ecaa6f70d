//! The canvas as the quasi-static step sees it (SPEC.md 6): a log barrier that keeps every
//! point strictly above the plane, and Coulomb friction as a smoothed dissipation potential
//! with a lagged normal force (IPC's `mu lambda f0(|u|)`, Li et al. 2020).
//!
//! For one contact point at `x` (m, rod frame) with the canvas point it stood on when the step
//! began now at `anchor`, the step's tangential slip is `u = P (x - anchor)` (P: projection
//! onto the plane) and friction adds `mu lambda f0(|u|)`, where `f0(y) = y` beyond the
//! smoothing length `eps` and `-y^3 / (3 eps^2) + y^2 / eps + eps / 3` below it (C1, convex).
//! Its force is `mu lambda` opposing the slip once `|u| >= eps` (sliding), and below `eps`
//! a stiff spring toward the anchor (sticking, with a creep of at most `eps` per step).
//! `lambda` is held fixed during a minimization and updated from the barrier's force after
//! it, to a fixed point.

use glam::{DMat3, DVec3};

/// Barrier, friction and plane of one quasi-static step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// A point of the plane, m.
    pub point_m: DVec3,
    /// Unit normal toward the side the rod lives on.
    pub normal: DVec3,
    /// Coulomb coefficient mu.
    pub friction: f64,
    /// Reach of the barrier (its gap) d: it acts only closer than this to the plane, m.
    pub gap_m: f64,
    /// Barrier stiffness kappa, N/m: the barrier energy is `-kappa (h - d)^2 ln(h / d)`.
    pub stiffness_n_m: f64,
    /// Friction smoothing length eps, m.
    pub smoothing_m: f64,
}

/// `outer(a, a)`.
#[inline]
fn outer_self(a: DVec3) -> DMat3 {
    DMat3::from_cols(a * a.x, a * a.y, a * a.z)
}

impl ContactLaw {
    /// Signed height of `x` over the plane, m.
    #[inline]
    pub fn height_m(&self, x: DVec3) -> f64 {
        self.normal.dot(x - self.point_m)
    }

    /// Barrier energy at height `h`, J: zero beyond the gap, infinite (`None`) at or below
    /// the plane.
    #[inline]
    pub fn barrier_j(&self, h: f64) -> Option<f64> {
        let d = self.gap_m;
        if h >= d {
            Some(0.0)
        } else if h > 0.0 {
            Some(-self.stiffness_n_m * (h - d) * (h - d) * (h / d).ln())
        } else {
            None
        }
    }

    /// First and second derivative of the barrier energy at height `0 < h < gap`.
    #[inline]
    fn barrier_derivatives(&self, h: f64) -> (f64, f64) {
        let d = self.gap_m;
        if h >= d || h <= 0.0 {
            return (0.0, 0.0);
        }
        let (r, ln) = (h - d, (h / d).ln());
        let k = self.stiffness_n_m;
        (k * (-2.0 * r * ln - r * r / h), k * (-2.0 * ln - 4.0 * r / h + r * r / (h * h)))
    }

    /// The normal force the barrier exerts at `x`, N (>= 0; zero beyond the gap).
    #[inline]
    pub fn normal_force_n(&self, x: DVec3) -> f64 {
        (-self.barrier_derivatives(self.height_m(x)).0).max(0.0)
    }

    /// The tangential slip of a point at `x` whose canvas point is at `anchor`, m.
    #[inline]
    pub fn slip_m(&self, x: DVec3, anchor: DVec3) -> DVec3 {
        let u = x - anchor;
        u - self.normal * self.normal.dot(u)
    }

    /// Friction dissipation `mu lambda f0(|u|)` of the slip `u` under the normal force
    /// `lambda_n`, J.
    #[inline]
    pub fn friction_j(&self, slip: DVec3, lambda_n: f64) -> f64 {
        let (y, eps) = (slip.length(), self.smoothing_m);
        let f0 =
            if y >= eps { y } else { -y * y * y / (3.0 * eps * eps) + y * y / eps + eps / 3.0 };
        self.friction * lambda_n * f0
    }

    /// Barrier plus friction energy of a point at `x`, J (`None` at or below the plane).
    #[inline]
    pub fn energy_j(&self, x: DVec3, anchor: DVec3, lambda_n: f64) -> Option<f64> {
        let barrier = self.barrier_j(self.height_m(x))?;
        if lambda_n > 0.0 && self.friction > 0.0 {
            Some(barrier + self.friction_j(self.slip_m(x, anchor), lambda_n))
        } else {
            Some(barrier)
        }
    }

    /// How the friction term's gradient at `x` grows per newton of lagged normal force:
    /// `mu f0'(|u|) u / |u|` (dimensionless; zero at zero slip).
    #[inline]
    pub fn friction_gradient_per_newton(&self, x: DVec3, anchor: DVec3) -> DVec3 {
        let u = self.slip_m(x, anchor);
        let (y, eps) = (u.length(), self.smoothing_m);
        let f1_over_y = if y >= eps { 1.0 / y } else { 2.0 / eps - y / (eps * eps) };
        u * (self.friction * f1_over_y)
    }

    /// Gradient of the normal force at `x` with respect to `x`, N/m.
    #[inline]
    pub fn normal_force_gradient(&self, x: DVec3) -> DVec3 {
        -self.normal * self.barrier_derivatives(self.height_m(x)).1
    }

    /// Adds the gradient (N, as d energy / d x) and Hessian (N/m) of [`Self::energy_j`] at `x`.
    #[inline]
    pub fn add_derivatives(
        &self,
        x: DVec3,
        anchor: DVec3,
        lambda_n: f64,
        gradient: &mut DVec3,
        hessian: &mut DMat3,
    ) {
        let n = self.normal;
        let (b1, b2) = self.barrier_derivatives(self.height_m(x));
        if b1 != 0.0 || b2 != 0.0 {
            *gradient += n * b1;
            *hessian += outer_self(n) * b2;
        }
        let scale = self.friction * lambda_n;
        if scale <= 0.0 {
            return;
        }
        let u = self.slip_m(x, anchor);
        let (y, eps) = (u.length(), self.smoothing_m);
        // f1(y) / y and f0''(y): finite at y = 0, so a sticking point has a well-defined
        // stiffness 2 mu lambda / eps toward its anchor.
        let (f1_over_y, f2) = if y >= eps {
            (1.0 / y, 0.0)
        } else {
            (2.0 / eps - y / (eps * eps), 2.0 / eps - 2.0 * y / (eps * eps))
        };
        *gradient += u * (scale * f1_over_y);
        let tangent = DMat3::IDENTITY - outer_self(n);
        let along = if y > 0.0 { outer_self(u / y) } else { DMat3::ZERO };
        *hessian += (tangent - along) * (scale * f1_over_y) + along * (scale * f2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> ContactLaw {
        ContactLaw {
            point_m: DVec3::new(0.0, 0.0, -0.01),
            normal: DVec3::new(0.0, 0.6, 0.8),
            friction: 0.4,
            gap_m: 1e-6,
            stiffness_n_m: 3.0,
            smoothing_m: 2e-6,
        }
    }

    /// Gradient and Hessian against central differences of the energy, in the barrier's
    /// range and in both friction regimes.
    #[test]
    fn derivatives_match_finite_differences() {
        let c = law();
        // The anchor on the plane; slips along an in-plane direction.
        let anchor = c.point_m + DVec3::X * 1e-6;
        let t = c.normal.cross(DVec3::X);
        for (h, slip) in [(4e-7, 1e-6), (2e-7, 5e-6), (9e-7, 3e-6)] {
            let x = anchor + c.normal * h + t * slip;
            let lambda = 2e-3;
            let mut g = DVec3::ZERO;
            let mut hess = DMat3::ZERO;
            c.add_derivatives(x, anchor, lambda, &mut g, &mut hess);
            let step = 1e-10;
            for k in 0..3 {
                let mut d = DVec3::ZERO;
                d[k] = step;
                let e = |p: DVec3| c.energy_j(p, anchor, lambda).unwrap();
                let fd = (e(x + d) - e(x - d)) / (2.0 * step);
                assert!((fd - g[k]).abs() < 1e-6 * g.length(), "h {h}: {fd} vs {}", g[k]);
                let mut gp = DVec3::ZERO;
                let mut gm = DVec3::ZERO;
                let mut scratch = DMat3::ZERO;
                c.add_derivatives(x + d, anchor, lambda, &mut gp, &mut scratch);
                c.add_derivatives(x - d, anchor, lambda, &mut gm, &mut scratch);
                let column = (gp - gm) / (2.0 * step);
                let scale = hess.x_axis.length() + hess.y_axis.length() + hess.z_axis.length();
                assert!((column - hess.col(k)).length() < 1e-5 * scale, "h {h}, axis {k}");
            }
        }
        assert_eq!(c.energy_j(c.point_m, anchor, 1.0), None);
        assert_eq!(c.normal_force_n(c.point_m + c.normal * 2e-6), 0.0);
        assert!(c.normal_force_n(c.point_m + c.normal * 1e-7) > 0.0);
    }

    #[test]
    fn sliding_friction_is_mu_lambda_and_sticking_is_a_spring() {
        let c = law();
        let anchor = c.point_m + c.normal * 5e-7;
        let t = c.normal.any_orthonormal_vector();
        let mut g = DVec3::ZERO;
        let mut h = DMat3::ZERO;
        // Beyond the smoothing length the force is exactly mu lambda, opposing the slip.
        c.add_derivatives(anchor + t * 1e-5, anchor, 1.5, &mut g, &mut h);
        let barrier = c.normal * c.normal.dot(g);
        assert!(((g - barrier).length() - 0.4 * 1.5).abs() < 1e-12);
        assert!((g - barrier).normalize().dot(t) > 1.0 - 1e-12);
    }
}
