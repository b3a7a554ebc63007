//! The cube root of the contact-ellipse scale (Eq. 3.21), which runs in
//! every right-hand side: [`cube_root`], by a table and a short series, and
//! [`cbrt`], FreeBSD's, for the doubles the table does not cover.
//!
//! Written by hand rather than taken from `libm::cbrt`: since libm 0.2.12
//! that is CORE-MATH's correctly rounded cube root, built on `fma`, which
//! neither wasm nor baseline x86-64 has as an instruction, so libm emulates
//! it in integer arithmetic. In the browser that emulation was 15 % of a
//! simulation (`node --cpu-prof`, the 70-run preset). This is the classic
//! FreeBSD/musl `cbrt` (error < 0.667 ulp) that libm shipped before: only
//! IEEE 754 additions, multiplications and divisions, so it gives the same
//! bits natively and in wasm, which the model's determinism needs.

/// (1023 − 1023/3 − 0.03306235651)·2²⁰: the exponent bias trick that gives
/// cbrt to about 5 bits from the high word of x.
const B1: u32 = 715_094_163;
/// The same for subnormal x after scaling by 2⁵⁴ (so 54/3 less).
const B2: u32 = 696_219_795;
/// |1/cbrt(r) − P(r)| < 2^−23.5 on the range the first guess leaves
/// (FreeBSD's bit patterns: 1.8759518…, −1.8849797…, 1.6214297…,
/// −0.7583979…, 0.1459961…).
const P0: f64 = f64::from_bits(0x3ffe_03e6_0f61_e692);
const P1: f64 = f64::from_bits(0xbffe_28e0_92f0_2420);
const P2: f64 = f64::from_bits(0x3ff9_f160_4a49_d6c2);
const P3: f64 = f64::from_bits(0xbfe8_44cb_bee7_51d9);
const P4: f64 = f64::from_bits(0x3fc2_b000_d4e4_edd7);

/// ∛x for every double (NaN and ±∞ return themselves, ±0 too), within
/// 0.667 ulp.
pub fn cbrt(x: f64) -> f64 {
    let bits = x.to_bits();
    let sign = ((bits >> 32) as u32) & 0x8000_0000;
    let high = ((bits >> 32) as u32) & 0x7fff_ffff;
    if high >= 0x7ff0_0000 {
        return x + x; // NaN, ±∞
    }
    // Rough cube root to 5 bits from the exponent (and top mantissa bits).
    let mut t = if high < 0x0010_0000 {
        if bits << 1 == 0 {
            return x; // ±0
        }
        let scaled = x * f64::from_bits(0x4350_0000_0000_0000); // x·2⁵⁴
        let h = ((scaled.to_bits() >> 32) as u32) & 0x7fff_ffff;
        f64::from_bits(u64::from(sign | (h / 3 + B2)) << 32)
    } else {
        f64::from_bits(u64::from(sign | (high / 3 + B1)) << 32)
    };
    // To 23 bits: cbrt(x) = t·cbrt(x/t³) ≈ t·P(t³/x).
    let r = (t * t) * (t / x);
    t *= (P0 + r * (P1 + r * P2)) + ((r * r) * r) * (P3 + r * P4);
    // Round t away from zero to 23 bits, so t·t below is exact.
    t = f64::from_bits((t.to_bits() + 0x8000_0000) & 0xffff_ffff_c000_0000);
    // One Newton step to 53 bits.
    let s = t * t;
    let r = x / s;
    let w = t + t;
    let r = (r - t) / (w + r);
    t + t * r
}

/// Bits of the mantissa that pick [`cube_root`]'s table column.
const COLUMN_BITS: u32 = 8;
const COLUMNS: usize = 1 << COLUMN_BITS;
const MANTISSA: u64 = (1 << 52) - 1;
const ONE: u64 = 1023 << 52;

/// a^(1/3) for a ∈ [1, 8), by bisection on [1, 2] down to adjacent
/// doubles, then the nearer of the two (within about an ulp: the cube's
/// two roundings shrink threefold in the root). Evaluated by the compiler.
const fn root3(a: f64) -> f64 {
    let (mut lo, mut hi) = (1.0f64, 2.0f64);
    let mut k = 0;
    while k < 64 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if mid * mid * mid < a {
            lo = mid;
        } else {
            hi = mid;
        }
        k += 1;
    }
    if a - lo * lo * lo <= hi * hi * hi - a {
        lo
    } else {
        hi
    }
}

/// (2^r·(1 + j/256))^(1/3) at index 256·r + j, for r = 0..3, j = 0..256.
static TABLE: [f64; 3 * COLUMNS] = {
    let mut t = [0.0; 3 * COLUMNS];
    let mut i = 0;
    while i < t.len() {
        let (r, j) = (i / COLUMNS, i % COLUMNS);
        t[i] = root3((1u64 << r) as f64 * (1.0 + j as f64 / COLUMNS as f64));
        i += 1;
    }
    t
};

/// 1/m₀ for each column.
static INV_M0: [f64; COLUMNS] = {
    let mut inv = [0.0; COLUMNS];
    let mut j = 0;
    while j < COLUMNS {
        inv[j] = 1.0 / (1.0 + j as f64 / COLUMNS as f64);
        j += 1;
    }
    inv
};

/// Binomial coefficients C(1/3, k) for k = 1..=5.
const SERIES: [f64; 5] = {
    let mut c = [0.0; 5];
    let mut prev = 1.0;
    let mut k = 1;
    while k <= 5 {
        prev = prev * (1.0 / 3.0 - (k - 1) as f64) / k as f64;
        c[k - 1] = prev;
        k += 1;
    }
    c
};

/// ∛x within 2 ulp, without a division: with x = ±2^e·m, m ∈ [1, 2),
/// and m = m₀(1 + u) where m₀ = 1 + j/256 holds the top eight bits of m,
///
///   ∛x = ±2^⌊e/3⌋ · (2^(e mod 3)·m₀)^(1/3) · (1 + u)^(1/3),
///
/// the middle factor from a table the compiler computes and the last from
/// its binomial series in 0 ≤ u < 1/256, whose terms beyond u⁵ are below
/// 10⁻¹⁶ (summed by Estrin's scheme, which shortens the chain of dependent
/// operations). [`cbrt`]'s three divisions were a fifth of the contact's
/// time (`perf annotate`); this is the same bits natively and in wasm as
/// well (IEEE additions and multiplications, table reads). Zero, subnormal,
/// infinite and NaN x take [`cbrt`].
pub fn cube_root(x: f64) -> f64 {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 || biased == 0x7ff {
        return cbrt(x);
    }
    let e = biased - 1023;
    let j = ((bits & MANTISSA) >> (52 - COLUMN_BITS)) as usize;
    let m = f64::from_bits((bits & MANTISSA) | ONE);
    let m0 = f64::from_bits((bits & MANTISSA & !((1 << (52 - COLUMN_BITS)) - 1)) | ONE);
    // m − m₀ is exact (the low mantissa bits); u ∈ [0, 1/256)
    let u = (m - m0) * INV_M0[j];
    let [c1, c2, c3, c4, c5] = SERIES;
    let u2 = u * u;
    let tail = u * ((c1 + u * c2) + u2 * ((c3 + u * c4) + u2 * c5));
    let q = e.div_euclid(3);
    let r = (e - 3 * q) as usize;
    // ±2^q, exact: q ∈ [−341, 341] for a normal x
    let scale = f64::from_bits((((q + 1023) as u64) << 52) | (bits & (1 << 63)));
    scale * (TABLE[r * COLUMNS + j] * (1.0 + tail))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_root_is_within_two_ulp_of_the_correctly_rounded_one() {
        // libm's cbrt is CORE-MATH's, correctly rounded: an independent truth.
        let mut worst = 0;
        let mut x = 1e-300;
        while x < 1e300 {
            for v in [x, -x, x * 1.234_567, x * 1.999_999] {
                worst = worst.max(ulps(cube_root(v), libm::cbrt(v)));
            }
            x *= 1.013;
        }
        // The model's own range (about 4.4e-8 m³), and every column edge.
        for k in 0..200_000 {
            let v = 1e-9 + k as f64 * 5e-13;
            worst = worst.max(ulps(cube_root(v), libm::cbrt(v)));
        }
        for e in [-40, -3, -1, 0, 1, 2, 3, 40] {
            for j in 0..=COLUMNS {
                let x = libm::ldexp(1.0 + j as f64 / COLUMNS as f64, e);
                for b in [x.to_bits() - 1, x.to_bits(), x.to_bits() + 1] {
                    let v = f64::from_bits(b);
                    worst = worst.max(ulps(cube_root(v), libm::cbrt(v)));
                }
            }
        }
        assert!(worst <= 2, "worst error {worst} ulp");
    }

    #[test]
    fn the_table_root_takes_cbrt_where_the_table_does_not_reach() {
        for x in [0.0, -0.0, 5e-324, -3e-310, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(cube_root(x).to_bits(), cbrt(x).to_bits(), "x = {x:e}");
        }
        assert!(cube_root(f64::NAN).is_nan());
        assert_eq!(cube_root(8.0), 2.0);
        assert_eq!(cube_root(-0.125), -0.5);
    }

    /// Distance in ulps between two finite doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn within_one_ulp_of_the_correctly_rounded_cube_root() {
        // Log-spaced over the normal range, both signs.
        let mut worst = 0;
        let mut x = 1e-300;
        while x < 1e300 {
            for v in [x, -x, x * 1.234_567] {
                worst = worst.max(ulps(cbrt(v), libm::cbrt(v)));
            }
            x *= 1.013;
        }
        // The model's own range: 3πF(K1+K2)/(4K3) is about 4.4e-8 m³.
        for k in 0..100_000 {
            let v = 1e-9 + k as f64 * 1e-12;
            worst = worst.max(ulps(cbrt(v), libm::cbrt(v)));
        }
        assert!(worst <= 1, "worst error {worst} ulp");
    }

    #[test]
    fn exact_on_perfect_cubes() {
        for k in 1..=1000 {
            let r = k as f64;
            assert_eq!(cbrt(r * r * r), r, "cbrt({})", r * r * r);
            assert_eq!(cbrt(-(r * r * r) / 8.0), -r / 2.0);
        }
    }

    #[test]
    fn special_values() {
        assert_eq!(cbrt(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(cbrt(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(cbrt(f64::INFINITY), f64::INFINITY);
        assert_eq!(cbrt(f64::NEG_INFINITY), f64::NEG_INFINITY);
        assert!(cbrt(f64::NAN).is_nan());
        // Subnormals: 2^−1074 = (2^−358)³.
        assert_eq!(cbrt(f64::from_bits(1)), 2f64.powi(-358));
        let tiny = 3e-310;
        assert!(ulps(cbrt(tiny), libm::cbrt(tiny)) <= 1);
    }
}
