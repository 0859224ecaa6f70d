//! Sine, cosine and atan2 for the sweeps' geometry: the `libm` crate's (musl's), which
//! vendor/kurbo's curve fit and cubic solver use too (kurbo's `libm` feature), and whose
//! accuracy the tests here check against the standard library's: within one ulp (sine,
//! cosine) and two (atan2). glibc's cost about 130 and 145 instructions a call on the sweeps
//! (about 50 and 20 calls a contact pose); libm's are cheaper. Why not hand-inlined kernels:
//! they saved another 6 % of the sweeps' instructions, not worth owning 230 lines of
//! someone else's numerics.

pub use libm::{atan2, sincos as sin_cos};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brush::SplitMix64;

    /// Distance in ulps between two doubles of one sign (or both tiny).
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |v: f64| {
            let bits = v.to_bits() as i64;
            if bits < 0 {
                i64::MIN - bits
            } else {
                bits
            }
        };
        key(a).abs_diff(key(b))
    }

    /// Random arguments over the ranges the sweeps use (normal angles, ellipse parameters of
    /// arcs of several turns) and beyond, near multiples of pi/4 and pi/2 (where the reduction
    /// cancels): within one ulp of the standard library's (correctly rounded) results.
    #[test]
    fn sin_cos_is_within_an_ulp_of_the_standard_library() {
        let mut rng = SplitMix64::new(3);
        let mut r = || rng.next_f64();
        let mut xs: Vec<f64> = vec![0.0, -0.0, 1e-300, -1e-9, 7.45e-9, 1e-8];
        for k in -64..=64 {
            let q = k as f64 * std::f64::consts::FRAC_PI_4;
            xs.extend([q, q.next_up(), q.next_down(), q + 1e-12, q - 3e-9]);
        }
        for case in 0..400_000 {
            let scale = [1.0, 8.0, 40.0, 1e3, 1e6][case % 5];
            xs.push((r() - 0.5) * 2.0 * scale);
        }
        for x in xs {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(ulps(s, s0) <= 1, "sin {x:e}: {s:e} against {s0:e}");
            assert!(ulps(c, c0) <= 1, "cos {x:e}: {c:e} against {c0:e}");
        }
        // Beyond the medium reduction's range (libm's large one), and non-finite (NaN).
        for x in [2e6, -1e300, 1e22] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                ulps(s, s0) <= 1 && ulps(c, c0) <= 1,
                "{x:e}: {s:e} {c:e} against {s0:e} {c0:e}"
            );
        }
        for x in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
    }

    /// libm's cube root (vendor/kurbo's cubic solver's) within one ulp of the standard
    /// library's correctly rounded one, over magnitudes from subnormal to huge, both signs.
    #[test]
    fn libm_cbrt_is_within_an_ulp() {
        let mut rng = SplitMix64::new(11);
        let mut r = || rng.next_f64();
        let mut xs = vec![0.0, -0.0, 1.0, -8.0, 27.0, 1e-310, -5e-324, f64::MAX, f64::MIN_POSITIVE];
        for _ in 0..400_000 {
            let m = r() + 0.5;
            let e = (r() * 200.0 - 100.0).round() as i32;
            let x = m * 10f64.powi(e);
            xs.push(if r() < 0.5 { -x } else { x });
        }
        for x in xs {
            let (got, want) = (libm::cbrt(x), x.cbrt());
            assert!(ulps(got, want) <= 1, "cbrt {x:e}: {got:e} against {want:e}");
        }
        assert!(libm::cbrt(f64::NAN).is_nan());
        assert_eq!(libm::cbrt(f64::NEG_INFINITY), f64::NEG_INFINITY);
    }

    /// Random directions, both signs, ratios from tiny to huge and near the reduction's
    /// thresholds: within two ulps of the standard library's `atan2`.
    #[test]
    fn atan2_is_within_two_ulps_of_the_standard_library() {
        let mut rng = SplitMix64::new(17);
        let mut r = || rng.next_f64();
        let mut pairs = vec![(0.0, 1.0), (-0.0, -1.0), (1.0, 0.0), (0.0, 0.0), (1e-300, 1e300)];
        pairs.extend([(f64::INFINITY, 1.0), (1.0, f64::NEG_INFINITY), (f64::NAN, 1.0)]);
        for &t in &[0.4375, 0.6875, 1.1875, 2.4375, 1.0, 0.5, 1.5] {
            for v in [t, f64::next_up(t), f64::next_down(t)] {
                pairs.extend([(v, 1.0), (-v, 1.0), (v, -1.0), (-v, -1.0)]);
            }
        }
        for case in 0..400_000 {
            let angle = (r() - 0.5) * 2.0 * std::f64::consts::PI;
            let len = 10f64.powi((r() * 20.0 - 10.0) as i32);
            let (y, x) = if case % 10 == 0 {
                ((r() - 0.5) * 1e-12, r() - 0.5)
            } else {
                (len * angle.sin(), len * angle.cos())
            };
            pairs.push((y, x));
        }
        for (y, x) in pairs {
            let (got, want) = (atan2(y, x), y.atan2(x));
            if want.is_nan() {
                assert!(got.is_nan());
            } else {
                assert!(ulps(got, want) <= 2, "atan2({y:e}, {x:e}): {got:e} against {want:e}");
            }
        }
    }
}
