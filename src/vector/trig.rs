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

/// `y.atan2(x)` within two ulps: fdlibm's (musl's) `atan` on `|y / x|`, with the standard
/// library's answer for zeros, non-finite numbers and ratios beyond 2^+-60. glibc's `atan2`
/// cost about 145 instructions a call here; this is about 60.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    const PI_LO: f64 = f64::from_bits(0x3ca1a62633145c07); // 1.2246467991473531772e-16
    let (ax, ay) = (x.abs(), y.abs());
    if !(ax > 0.0 && ay > 0.0 && ax < f64::INFINITY && ay < f64::INFINITY) {
        return y.atan2(x);
    }
    let t = ay / ax;
    if !(t > 8.673_617_379_884_035e-19 && t < 1.152_921_504_606_847e18) {
        return y.atan2(x);
    }
    let z = atan_positive(t);
    match (x < 0.0, y < 0.0) {
        (false, false) => z,
        (false, true) => -z,
        (true, false) => std::f64::consts::PI - (z - PI_LO),
        (true, true) => (z - PI_LO) - std::f64::consts::PI,
    }
}

/// atan(t) for finite t > 0: reduced by atan(0.5), atan(1), atan(1.5) or atan(inf) (as a
/// double-double), then an odd polynomial of degree 23.
#[inline]
fn atan_positive(t: f64) -> f64 {
    const ATAN_HI: [f64; 4] = [
        f64::from_bits(0x3fddac670561bb4f), // 4.63647609000806093515e-1
        f64::from_bits(0x3fe921fb54442d18), // 7.85398163397448278999e-1
        f64::from_bits(0x3fef730bd281f69b), // 9.82793723247329054082e-1
        f64::from_bits(0x3ff921fb54442d18), // 1.57079632679489655800e0
    ];
    const ATAN_LO: [f64; 4] = [
        f64::from_bits(0x3c7a2b7f222f65e2), // 2.26987774529616870924e-17
        f64::from_bits(0x3c81a62633145c07), // 3.06161699786838301793e-17
        f64::from_bits(0x3c7007887af0cbbd), // 1.39033110312309984516e-17
        f64::from_bits(0x3c91a62633145c07), // 6.12323399573676603587e-17
    ];
    const AT: [f64; 11] = [
        f64::from_bits(0x3fd555555555550d), // 3.33333333333329318027e-1
        f64::from_bits(0xbfc999999998ebc4), // -1.99999999998764832476e-1
        f64::from_bits(0x3fc24924920083ff), // 1.42857142725034663711e-1
        f64::from_bits(0xbfbc71c6fe231671), // -1.11111104054623557880e-1
        f64::from_bits(0x3fb745cdc54c206e), // 9.09088713343650656196e-2
        f64::from_bits(0xbfb3b0f2af749a6d), // -7.69187620504482999495e-2
        f64::from_bits(0x3fb10d66a0d03d51), // 6.66107313738753120669e-2
        f64::from_bits(0xbfadde2d52defd9a), // -5.83357013379057348645e-2
        f64::from_bits(0x3fa97b4b24760deb), // 4.97687799461593236017e-2
        f64::from_bits(0xbfa2b4442c6a6c2f), // -3.65315727442169155270e-2
        f64::from_bits(0x3f90ad3ae322da11), // 1.62858201153657823623e-2
    ];
    let (id, x) = if t < 0.4375 {
        (None, t)
    } else if t < 0.6875 {
        (Some(0), (2.0 * t - 1.0) / (2.0 + t))
    } else if t < 1.1875 {
        (Some(1), (t - 1.0) / (t + 1.0))
    } else if t < 2.4375 {
        (Some(2), (t - 1.5) / (1.0 + 1.5 * t))
    } else {
        (Some(3), -1.0 / t)
    };
    let z = x * x;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    match id {
        None => x - x * (s1 + s2),
        Some(i) => ATAN_HI[i] - ((x * (s1 + s2) - ATAN_LO[i]) - x),
    }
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

    /// Random directions, both signs, ratios from tiny to huge and near the reduction's
    /// thresholds: within two ulps of the standard library's `atan2`.
    #[test]
    fn atan2_is_within_two_ulps_of_the_standard_library() {
        let mut st: u64 = 17;
        let mut r = || {
            st = st.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (st >> 11) as f64 / (1u64 << 53) as f64
        };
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
