//! max and min as a compare and a select, for the hot loops.
//!
//! `f64::max`/`min` return the other operand when one is NaN (IEEE
//! maxNum), which wasm's `f64.max`/`min` do not, so in wasm each is a call
//! to libm's `fmax`/`fmin`: a few per cent of a run where they sit in the
//! right-hand side and the step controller. For operands that are not NaN
//! these give the same values (of two equal zeros, either; both callers
//! take square roots or scales of them, where the sign of zero is lost).

/// The larger of a and b; b if either is NaN.
#[inline(always)]
pub fn larger(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// The smaller of a and b; b if either is NaN.
#[inline(always)]
pub fn smaller(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agree_with_max_and_min_on_numbers() {
        let xs = [
            -f64::INFINITY,
            -1e300,
            -1.5,
            -0.0,
            0.0,
            1e-310,
            2.0,
            7.0,
            f64::INFINITY,
        ];
        for &a in &xs {
            for &b in &xs {
                assert_eq!(larger(a, b), a.max(b), "{a} {b}");
                assert_eq!(smaller(a, b), a.min(b), "{a} {b}");
            }
        }
        // NaN goes through from b, so a NaN argument is not silently dropped there
        assert!(larger(1.0, f64::NAN).is_nan() && smaller(1.0, f64::NAN).is_nan());
    }
}
