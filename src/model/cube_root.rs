//! The cube root of the contact-ellipse scale (Eq. 3.21), which runs in
//! every right-hand side.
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

#[cfg(test)]
mod tests {
    use super::*;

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
