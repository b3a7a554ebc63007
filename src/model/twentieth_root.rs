//! x^(1/20): the one fractional power of the contact ellipse's Hertz
//! coefficients (Table 3.2 needs θ^0.2 and θ^1.35, both built from θ^0.05),
//! which runs in every right-hand side.
//!
//! Written by hand rather than as libm's `exp(0.05·log θ)`: those two
//! general calls were a large share of a simulation in wasm
//! (docs/integrator.md, "Figures behind the code's choices"). A fixed
//! exponent needs neither general routine: with x = 2^e·m, m ∈ [1, 2), and
//! m = m₀(1 + u) where m₀ = 1 + j/64 holds the top six bits of m,
//!
//!   x^(1/20) = 2^⌊e/20⌋ · (2^(e mod 20)·m₀)^(1/20) · (1 + u)^(1/20),
//!
//! the middle factor from a table of 20 × 64 values that the compiler
//! computes (bisection on w²⁰, within an ulp), and the last from its
//! binomial series in 0 ≤ u < 1/64, whose terms beyond u⁸ are below
//! 10⁻¹⁸. Only IEEE 754 additions, multiplications and table reads: the
//! same bits natively and in wasm, which the model's determinism needs.
//! Within 2 ulp of the exact root (tested against libm's `pow`, itself
//! within 1 ulp, for the double 0.05 = 1/20 + 2.8·10⁻¹⁸).

/// Bits of m that pick the table column (m₀ = 1 + j/64).
const COLUMN_BITS: u32 = 6;
const COLUMNS: usize = 1 << COLUMN_BITS;
const MANTISSA: u64 = (1 << 52) - 1;
const ONE: u64 = 1023 << 52;

/// w²⁰ by squaring (five roundings: within 3 ulp).
const fn pow20(w: f64) -> f64 {
    let w2 = w * w;
    let w4 = w2 * w2;
    let w16 = (w4 * w4) * (w4 * w4);
    w16 * w4
}

/// a^(1/20) for a ∈ [1, 2²⁰), by bisection on [1, 2] down to adjacent
/// doubles, then the nearer of the two: within about an ulp (the 3 ulp of
/// pow20 shrink twenty-fold in the root). Evaluated by the compiler.
const fn root20(a: f64) -> f64 {
    let (mut lo, mut hi) = (1.0f64, 2.0f64);
    let mut k = 0;
    while k < 64 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if pow20(mid) < a {
            lo = mid;
        } else {
            hi = mid;
        }
        k += 1;
    }
    let (dl, dh) = (a - pow20(lo), pow20(hi) - a);
    if dl <= dh {
        lo
    } else {
        hi
    }
}

/// (2^r·(1 + j/64))^(1/20) at index 64·r + j, for r = 0..20, j = 0..64.
static TABLE: [f64; 20 * COLUMNS] = {
    let mut t = [0.0; 20 * COLUMNS];
    let mut i = 0;
    while i < t.len() {
        let (r, j) = (i / COLUMNS, i % COLUMNS);
        t[i] = root20((1u64 << r) as f64 * (1.0 + j as f64 / COLUMNS as f64));
        i += 1;
    }
    t
};

/// 1/m₀ for each column.
const INV_M0: [f64; COLUMNS] = {
    let mut inv = [0.0; COLUMNS];
    let mut j = 0;
    while j < COLUMNS {
        inv[j] = 1.0 / (1.0 + j as f64 / COLUMNS as f64);
        j += 1;
    }
    inv
};

/// Binomial coefficients C(1/20, k) for k = 1..=8.
const SERIES: [f64; 8] = {
    let mut c = [0.0; 8];
    let mut prev = 1.0;
    let mut k = 1;
    while k <= 8 {
        prev = prev * (0.05 - (k - 1) as f64) / k as f64;
        c[k - 1] = prev;
        k += 1;
    }
    c
};

/// x^(1/20). Zero, subnormal, negative, infinite and NaN x take libm's
/// route (exp(log x / 20)), which the right-hand side never needs.
pub fn twentieth_root(x: f64) -> f64 {
    let bits = x.to_bits();
    // the biased exponent, with the sign bit above it: 1..=2046 is a
    // positive normal double
    let biased = (bits >> 52) as i32;
    if !(1..=2046).contains(&biased) {
        return libm::exp(0.05 * libm::log(x));
    }
    let e = biased - 1023;
    let j = ((bits & MANTISSA) >> (52 - COLUMN_BITS)) as usize;
    let m = f64::from_bits((bits & MANTISSA) | ONE);
    let m0 = f64::from_bits((bits & MANTISSA & !((1 << (52 - COLUMN_BITS)) - 1)) | ONE);
    // m − m₀ is exact (the low mantissa bits); u ∈ [0, 1/64)
    let u = (m - m0) * INV_M0[j];
    let [c1, c2, c3, c4, c5, c6, c7, c8] = SERIES;
    let tail = u * (c1 + u * (c2 + u * (c3 + u * (c4 + u * (c5 + u * (c6 + u * (c7 + u * c8)))))));
    let q = e.div_euclid(20);
    let r = (e - 20 * q) as usize;
    // 2^q, exact: q ∈ [−52, 51] for a normal x
    let scale = f64::from_bits(((q + 1023) as u64) << 52);
    scale * (TABLE[r * COLUMNS + j] * (1.0 + tail))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reproducible uniforms in [0, 1) (Knuth's 64-bit LCG).
    fn uniforms(n: usize, mut x: u64) -> impl Iterator<Item = f64> {
        (0..n).map(move |_| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        })
    }

    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn close_to_the_exact_root() {
        // The double 0.05 is 1/20 + δ: pow(x, 0.05) is x^(1/20)·x^δ, which
        // is more than an ulp off once |ln x| is in the hundreds, so the
        // reference takes x^δ ≈ 1 + δ·ln x back out.
        const DELTA: f64 = 2.7755575615628914e-18;
        let exact = |x: f64| {
            let p = libm::pow(x, 0.05);
            p - p * (DELTA * libm::log(x))
        };
        let check = |x: f64| {
            let d = ulps(twentieth_root(x), exact(x));
            assert!(d <= 2, "x = {x:e}: {d} ulp");
        };
        // the right-hand side's θ (0.49–0.65 in the paper's cases), its whole
        // range (0, π/2], and doubles far beyond it
        for u in uniforms(200_000, 5) {
            check(0.4 + 0.3 * u);
            check(1e-9 + std::f64::consts::FRAC_PI_2 * u);
        }
        for u in uniforms(200_000, 6) {
            check(libm::exp(1400.0 * (u - 0.5)));
        }
        // every column edge and its neighbours, in several binades
        for e in [-60, -1, 0, 1, 19, 20, 21] {
            for j in 0..=COLUMNS {
                let x = libm::ldexp(1.0 + j as f64 / COLUMNS as f64, e);
                for b in [x.to_bits() - 1, x.to_bits(), x.to_bits() + 1] {
                    check(f64::from_bits(b));
                }
            }
        }
    }

    #[test]
    fn the_table_is_within_an_ulp() {
        for (i, &v) in TABLE.iter().enumerate() {
            let a = (1u64 << (i / COLUMNS)) as f64 * (1.0 + (i % COLUMNS) as f64 / COLUMNS as f64);
            let p = libm::pow(a, 0.05);
            let exact = p - p * (2.7755575615628914e-18 * libm::log(a));
            assert!(ulps(v, exact) <= 1, "entry {i}: {v} against {exact}");
        }
    }

    #[test]
    fn exact_where_the_power_is() {
        assert_eq!(twentieth_root(1.0), 1.0);
        assert_eq!(twentieth_root(1048576.0), 2.0); // 2^20
        assert_eq!(twentieth_root(libm::ldexp(1.0, -40)), 0.25);
    }

    #[test]
    fn outside_the_normal_range_it_is_libm() {
        for x in [0.0, -0.0, 5e-324, 1e-310, -1.0, f64::INFINITY, f64::NAN] {
            let (a, b) = (twentieth_root(x), libm::exp(0.05 * libm::log(x)));
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "x = {x:e}"
            );
        }
    }
}
