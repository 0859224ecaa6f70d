//! The discrete curvature binormal kb = 2 (e0 x e1) / (|e0||e1| + e0.e1) at one interior vertex
//! and its derivatives with respect to the two edges.

use glam::{DMat3, DVec3};

/// Lower bound on `(|e0||e1| + e0.e1) / (|e0||e1|) = 1 + cos(turning angle)`: below it (an edge
/// folded back by more than about 179.2 degrees) the denominator is held constant, so kb and
/// its Jacobian stay finite.
pub const FOLD_GUARD: f64 = 1e-4;

/// kb and its Jacobians with respect to the incoming and outgoing edge.
#[derive(Debug, Clone, Copy)]
pub struct Curvature {
    pub kb: DVec3,
    pub d_e0: DMat3,
    pub d_e1: DMat3,
}

/// Matrix of the cross product: `skew(a) * v == a.cross(v)`.
#[inline]
fn skew(a: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, a.z, -a.y),
        DVec3::new(-a.z, 0.0, a.x),
        DVec3::new(a.y, -a.x, 0.0),
    )
}

/// `a b^T`.
#[inline]
pub(super) fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Curvature binormal of edges `e0` (into the vertex) and `e1` (out of it); `None` when an edge
/// has (numerically) zero length.
#[inline]
pub fn curvature(e0: DVec3, e1: DVec3) -> Option<Curvature> {
    curvature_of_edges(e0, e0.length(), e1, e1.length())
}

/// `curvature` with the edge lengths `l0 = |e0|`, `l1 = |e1|` already known.
#[inline]
pub fn curvature_of_edges(e0: DVec3, l0: f64, e1: DVec3, l1: f64) -> Option<Curvature> {
    let ll = l0 * l1;
    if ll.is_nan() || ll <= 1e-300 {
        return None;
    }
    let a = e0.cross(e1);
    let s = ll + e0.dot(e1);
    let guarded = s < FOLD_GUARD * ll;
    let s = if guarded { FOLD_GUARD * ll } else { s };
    let inv_s = 1.0 / s;
    let kb = a * (2.0 * inv_s);
    let mut d_e0 = skew(e1) * (-2.0 * inv_s);
    let mut d_e1 = skew(e0) * (2.0 * inv_s);
    if !guarded {
        // d s / d e0 = |e1| e0/|e0| + e1, d s / d e1 = |e0| e1/|e1| + e0.
        let ds0 = e0 * (l1 / l0) + e1;
        let ds1 = e1 * (l0 / l1) + e0;
        d_e0 -= outer(kb * inv_s, ds0);
        d_e1 -= outer(kb * inv_s, ds1);
    }
    Some(Curvature { kb, d_e0, d_e1 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kb_is_two_tan_half_angle_and_jacobian_matches_finite_differences() {
        let phi: f64 = 0.7;
        let e0 = DVec3::new(0.3, 0.0, 0.0);
        let e1 = DVec3::new(phi.cos(), phi.sin(), 0.0) * 0.5;
        let c = curvature(e0, e1).unwrap();
        assert!((c.kb.z - 2.0 * (phi / 2.0).tan()).abs() < 1e-12);
        let h = 1e-7;
        for k in 0..3 {
            let mut d = DVec3::ZERO;
            d[k] = h;
            let fd0 =
                (curvature(e0 + d, e1).unwrap().kb - curvature(e0 - d, e1).unwrap().kb) / (2.0 * h);
            let fd1 =
                (curvature(e0, e1 + d).unwrap().kb - curvature(e0, e1 - d).unwrap().kb) / (2.0 * h);
            assert!((fd0 - c.d_e0.col(k)).length() < 1e-6, "{fd0} vs {}", c.d_e0.col(k));
            assert!((fd1 - c.d_e1.col(k)).length() < 1e-6, "{fd1} vs {}", c.d_e1.col(k));
        }
    }

    #[test]
    fn folded_edge_stays_finite() {
        let c = curvature(DVec3::X, -DVec3::X).unwrap();
        assert!(c.kb.is_finite() && c.d_e0.is_finite() && c.d_e1.is_finite());
        assert!(curvature(DVec3::ZERO, DVec3::X).is_none());
    }
}
