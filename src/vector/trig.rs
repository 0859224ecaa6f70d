//! Sine and cosine for the sweeps' geometry: musl's kernels (as in the `libm` crate: FreeBSD's
//! `__sin`, `__cos` and the medium case of `__rem_pio2`), within one ulp of the correctly
//! rounded result. glibc's `sincos` cost about 130 instructions a call here, and the sweeps
//! made about 70 calls a contact pose (a fifth of their instructions); this is about 50.
//! Arguments beyond about a million radians, and non-finite ones, go to the standard library.

/// `(x.sin(), x.cos())`, each within one ulp of the exact value.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= std::f64::consts::FRAC_PI_4 {
        if ax < 7.450_580_596_923_828e-9 {
            // |x| < 2^-27: sin x = x and cos x = 1 to the last bit.
            return (x, 1.0);
        }
        return (kernel_sin(x, 0.0, false), kernel_cos(x, 0.0));
    }
    if ax.is_nan() || ax >= MEDIUM_LIMIT {
        return x.sin_cos();
    }
    let (n, y0, y1) = rem_pio2_medium(x);
    let (s, c) = (kernel_sin(y0, y1, true), kernel_cos(y0, y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// musl's bound for its medium reduction, about 2^20 pi / 2.
const MEDIUM_LIMIT: f64 = 1_647_099.0;

/// `x` reduced by the nearest multiple of pi/2 as a double-double `y0 + y1` and that multiple
/// mod 4 (Cody-Waite
/// with pi/2 in three parts, taken as far as the cancellation needs: musl's `__rem_pio2`).
fn rem_pio2_medium(x: f64) -> (i64, f64, f64) {
    const TOINT: f64 = 1.5 / f64::EPSILON;
    const INV_PIO2: f64 = f64::from_bits(0x3fe45f306dc9c883); // 6.36619772367581382433e-1
    const PIO2_1: f64 = f64::from_bits(0x3ff921fb54400000); // 1.57079632673412561417e0
    const PIO2_1T: f64 = f64::from_bits(0x3dd0b4611a626331); // 6.07710050650619224932e-11
    const PIO2_2: f64 = f64::from_bits(0x3dd0b4611a600000); // 6.07710050630396597660e-11
    const PIO2_2T: f64 = f64::from_bits(0x3ba3198a2e037073); // 2.02226624879595063154e-21
    const PIO2_3: f64 = f64::from_bits(0x3ba3198a2e000000); // 2.02226624871116645580e-21
    const PIO2_3T: f64 = f64::from_bits(0x397b839a252049c1); // 8.47842766036889956997e-32
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    // The rounding constant leaves n in the low bits of the sum (two's complement for n < 0;
    // only n mod 4 is used): no float-to-integer conversion.
    let shifted = x * INV_PIO2 + TOINT;
    let n = shifted.to_bits() as i64;
    let f = shifted - TOINT;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // Cancellation: a second round, good to 118 bits.
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // A third, good to 151 bits: enough for every double in range.
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (n, y0, y1)
}

/// sin(x + y) on [-pi/4, pi/4], `y` the tail of the reduced argument (used when `tail`).
#[inline]
fn kernel_sin(x: f64, y: f64, tail: bool) -> f64 {
    const S1: f64 = f64::from_bits(0xbfc5555555555549); // -1.66666666666666324348e-1
    const S2: f64 = f64::from_bits(0x3f8111111110f8a6); // 8.33333333332248946124e-3
    const S3: f64 = f64::from_bits(0xbf2a01a019c161d5); // -1.98412698298579493134e-4
    const S4: f64 = f64::from_bits(0x3ec71de357b1fe7d); // 2.75573137070700676789e-6
    const S5: f64 = f64::from_bits(0xbe5ae5e68a2b9ceb); // -2.50507602534068634195e-8
    const S6: f64 = f64::from_bits(0x3de5d93a5acfd57c); // 1.58969099521155010221e-10
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    if tail {
        x - ((z * (0.5 * y - v * r) - y) - v * S1)
    } else {
        x + v * (S1 + z * r)
    }
}

/// cos(x + y) on [-pi/4, pi/4].
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = f64::from_bits(0x3fa555555555554c); // 4.16666666666666019037e-2
    const C2: f64 = f64::from_bits(0xbf56c16c16c15177); // -1.38888888888741095749e-3
    const C3: f64 = f64::from_bits(0x3efa01a019cb1590); // 2.48015872894767294178e-5
    const C4: f64 = f64::from_bits(0xbe927e4f809c52ad); // -2.75573143513906633035e-7
    const C5: f64 = f64::from_bits(0x3e21ee9ebdb4b1c4); // 2.08757232129817482790e-9
    const C6: f64 = f64::from_bits(0xbda8fae9be8838d4); // -1.13596475577881948265e-11
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let mut st: u64 = 3;
        let mut r = || {
            st = st.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (st >> 11) as f64 / (1u64 << 53) as f64
        };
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
        // Beyond the reduction's range, and non-finite: the standard library's.
        for x in [2e6, -1e300, f64::INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(s.to_bits() == s0.to_bits() || (s.is_nan() && s0.is_nan()));
            assert!(c.to_bits() == c0.to_bits() || (c.is_nan() && c0.is_nan()));
        }
    }

    /// vendor/kurbo's `cbrt_fast` (its cubic solver's) within one ulp of the correctly
    /// rounded cube root, over magnitudes from subnormal to huge, both signs.
    #[test]
    fn kurbo_cbrt_is_within_an_ulp() {
        let mut st: u64 = 11;
        let mut r = || {
            st = st.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (st >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut xs = vec![0.0, -0.0, 1.0, -8.0, 27.0, 1e-310, -5e-324, f64::MAX, f64::MIN_POSITIVE];
        for _ in 0..400_000 {
            let m = r() + 0.5;
            let e = (r() * 200.0 - 100.0).round() as i32;
            let x = m * 10f64.powi(e);
            xs.push(if r() < 0.5 { -x } else { x });
        }
        for x in xs {
            let (got, want) = (kurbo::common::cbrt_fast(x), x.cbrt());
            assert!(ulps(got, want) <= 1, "cbrt {x:e}: {got:e} against {want:e}");
        }
        assert!(kurbo::common::cbrt_fast(f64::NAN).is_nan());
        assert_eq!(kurbo::common::cbrt_fast(f64::NEG_INFINITY), f64::NEG_INFINITY);
    }
}
