//! Kalker's linear creep coefficients C11, C22, C23, C33 (docs/MODEL.md §7,
//! the paper's Table 3.4, Kalker's standard table).

/// C11, C22, C23, C33 at one contact.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KalkerCoefficients {
    pub c11: f64,
    pub c22: f64,
    pub c23: f64,
    pub c33: f64,
}

/// One row of Kalker's table: for each coefficient its values at
/// ν = 0, 0.25, 0.5.
type Row = [[f64; 3]; 4];

/// Rows g = a/b = 0.1, 0.2, …, 1.0 (the a ≤ b half).
// Kalker's 3.14 is a table value, not an approximation of π.
#[allow(clippy::approx_constant)]
const A_OVER_B: [Row; 10] = [
    [
        [2.51, 3.31, 4.85],
        [2.51, 2.52, 2.53],
        [0.334, 0.473, 0.731],
        [6.42, 8.28, 11.7],
    ],
    [
        [2.59, 3.37, 4.81],
        [2.59, 2.63, 2.66],
        [0.483, 0.603, 0.809],
        [3.46, 4.27, 5.66],
    ],
    [
        [2.68, 3.44, 4.80],
        [2.68, 2.75, 2.81],
        [0.607, 0.715, 0.889],
        [2.49, 2.96, 3.72],
    ],
    [
        [2.78, 3.53, 4.82],
        [2.78, 2.88, 2.98],
        [0.720, 0.823, 0.977],
        [2.02, 2.32, 2.77],
    ],
    [
        [2.88, 3.62, 4.83],
        [2.88, 3.01, 3.14],
        [0.827, 0.929, 1.07],
        [1.74, 1.93, 2.22],
    ],
    [
        [2.98, 3.72, 4.91],
        [2.98, 3.14, 3.31],
        [0.930, 1.03, 1.18],
        [1.56, 1.68, 1.86],
    ],
    [
        [3.09, 3.81, 4.97],
        [3.09, 3.28, 3.48],
        [1.03, 1.14, 1.29],
        [1.43, 1.50, 1.60],
    ],
    [
        [3.19, 3.91, 5.05],
        [3.19, 3.41, 3.65],
        [1.13, 1.25, 1.40],
        [1.34, 1.37, 1.42],
    ],
    [
        [3.29, 4.01, 5.12],
        [3.29, 3.54, 3.82],
        [1.23, 1.36, 1.51],
        [1.27, 1.27, 1.27],
    ],
    [
        [3.40, 4.12, 5.20],
        [3.40, 3.67, 3.98],
        [1.33, 1.47, 1.63],
        [1.21, 1.19, 1.16],
    ],
];

/// Rows g = b/a = 0.1, 0.2, …, 1.0 (the b < a half).
#[allow(clippy::approx_constant)]
const B_OVER_A: [Row; 10] = [
    [
        [10.7, 11.7, 12.9],
        [10.7, 12.8, 16.0],
        [12.2, 14.6, 18.0],
        [0.795, 0.526, 0.228],
    ],
    [
        [6.96, 7.78, 8.82],
        [6.96, 8.14, 9.79],
        [5.72, 6.63, 7.89],
        [0.828, 0.601, 0.341],
    ],
    [
        [5.57, 6.34, 7.34],
        [5.57, 6.40, 7.51],
        [3.79, 4.32, 5.01],
        [0.868, 0.674, 0.446],
    ],
    [
        [4.84, 5.57, 6.57],
        [4.84, 5.48, 6.31],
        [2.88, 3.24, 3.70],
        [0.912, 0.747, 0.549],
    ],
    [
        [4.37, 5.10, 6.11],
        [4.37, 4.90, 5.56],
        [2.35, 2.62, 2.96],
        [0.958, 0.819, 0.650],
    ],
    [
        [4.06, 4.78, 5.80],
        [4.06, 4.50, 5.04],
        [2.01, 2.23, 2.50],
        [1.01, 0.892, 0.751],
    ],
    [
        [3.82, 4.54, 5.58],
        [3.82, 4.21, 4.67],
        [1.76, 1.95, 2.18],
        [1.05, 0.965, 0.852],
    ],
    [
        [3.65, 4.36, 5.42],
        [3.65, 3.99, 4.39],
        [1.58, 1.75, 1.94],
        [1.10, 1.04, 0.954],
    ],
    [
        [3.51, 4.22, 5.30],
        [3.51, 3.81, 4.16],
        [1.44, 1.59, 1.77],
        [1.16, 1.11, 1.06],
    ],
    [
        [3.40, 4.12, 5.20],
        [3.40, 3.67, 3.98],
        [1.33, 1.47, 1.63],
        [1.21, 1.19, 1.16],
    ],
];

/// Kalker's table already interpolated to one Poisson ratio, so the
/// per-step lookup only interpolates in g. ν is fixed for a run.
#[derive(Debug, Clone, PartialEq)]
pub struct KalkerTable {
    a_over_b: [KalkerCoefficients; 10],
    b_over_a: [KalkerCoefficients; 10],
}

fn at_poisson(row: &Row, nu: f64) -> KalkerCoefficients {
    // Columns at ν = 0, 0.25, 0.5; linear between the two that bracket ν.
    let (i, w) = if nu <= 0.25 {
        (0, nu / 0.25)
    } else {
        (1, (nu - 0.25) / 0.25)
    };
    let lerp = |c: &[f64; 3]| c[i] + (c[i + 1] - c[i]) * w;
    KalkerCoefficients {
        c11: lerp(&row[0]),
        c22: lerp(&row[1]),
        c23: lerp(&row[2]),
        c33: lerp(&row[3]),
    }
}

fn lerp_rows(p: &KalkerCoefficients, q: &KalkerCoefficients, w: f64) -> KalkerCoefficients {
    KalkerCoefficients {
        c11: p.c11 + (q.c11 - p.c11) * w,
        c22: p.c22 + (q.c22 - p.c22) * w,
        c23: p.c23 + (q.c23 - p.c23) * w,
        c33: p.c33 + (q.c33 - p.c33) * w,
    }
}

/// Linear in g between the rows g = 0.1 … 1.0. **Decision**, docs/MODEL.md §7: for
/// g < 0.1 clamp to the 0.1 row.
fn in_half(rows: &[KalkerCoefficients; 10], g: f64) -> KalkerCoefficients {
    // 0 … 9 over the rows; x ≥ 0, so the cast (towards zero) is the floor,
    // without a libm call; through u32, one conversion (to u64 it takes
    // x86-64 a dozen instructions).
    let x = (g.clamp(0.1, 1.0) - 0.1) * 10.0;
    let i = (x as u32 as usize).min(8);
    lerp_rows(&rows[i], &rows[i + 1], x - i as f64)
}

/// The coefficients' rate along g of [`in_half`]'s interpolant for a
/// rate `dg` of g: the row segment's slope (one-sided at a row), zero
/// where g is clamped.
fn rate_in_half(rows: &[KalkerCoefficients; 10], g: f64, dg: f64) -> KalkerCoefficients {
    if !(g > 0.1 && g < 1.0) {
        return KalkerCoefficients::default();
    }
    let x = (g - 0.1) * 10.0;
    let i = (x as u32 as usize).min(8);
    let (p, q) = (&rows[i], &rows[i + 1]);
    let w = 10.0 * dg;
    KalkerCoefficients {
        c11: (q.c11 - p.c11) * w,
        c22: (q.c22 - p.c22) * w,
        c23: (q.c23 - p.c23) * w,
        c33: (q.c33 - p.c33) * w,
    }
}

impl KalkerTable {
    /// The table at Poisson ratio ν ∈ [0, 0.5].
    pub fn for_poisson(nu: f64) -> Self {
        KalkerTable {
            a_over_b: A_OVER_B.map(|r| at_poisson(&r, nu)),
            b_over_a: B_OVER_A.map(|r| at_poisson(&r, nu)),
        }
    }

    /// The rates of [`lookup`](Self::lookup)'s coefficients when the
    /// semi-axes move at rates `da`, `db` (for the Jacobian).
    pub fn rate(&self, a: f64, b: f64, da: f64, db: f64) -> KalkerCoefficients {
        if a <= 0.0 || b <= 0.0 {
            return KalkerCoefficients::default();
        }
        if a <= b {
            let g = a / b;
            rate_in_half(&self.a_over_b, g, g * (da / a - db / b))
        } else {
            let g = b / a;
            rate_in_half(&self.b_over_a, g, g * (db / b - da / a))
        }
    }

    /// Coefficients for semi-axes a (longitudinal) and b (lateral): the a/b
    /// half when a ≤ b, else the b/a half; all zero without contact.
    pub fn lookup(&self, a: f64, b: f64) -> KalkerCoefficients {
        if a <= 0.0 || b <= 0.0 {
            return KalkerCoefficients::default();
        }
        if a <= b {
            in_half(&self.a_over_b, a / b)
        } else {
            in_half(&self.b_over_a, b / a)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(x: f64, y: f64) -> bool {
        (x - y).abs() < 1e-12
    }

    #[test]
    fn table_points_are_reproduced() {
        let t = KalkerTable::for_poisson(0.25);
        let c = t.lookup(0.3, 1.0);
        assert!(close(c.c11, 3.44) && close(c.c22, 2.75) && close(c.c23, 0.715) && close(c.c33, 2.96));
        let c = t.lookup(1.0, 0.2); // b/a = 0.2
        assert!(close(c.c11, 7.78) && close(c.c22, 8.14) && close(c.c23, 6.63) && close(c.c33, 0.601));
        let t = KalkerTable::for_poisson(0.5);
        let c = t.lookup(1.0, 1.0);
        assert!(close(c.c11, 5.20) && close(c.c33, 1.16));
        let t = KalkerTable::for_poisson(0.0);
        assert!(close(t.lookup(0.9, 1.0).c23, 1.23));
    }

    #[test]
    fn interpolates_linearly_in_g_and_in_nu() {
        // Midway between g = 0.1 and 0.2 at ν = 0.25.
        let c = KalkerTable::for_poisson(0.25).lookup(0.15, 1.0);
        assert!(close(c.c11, 0.5 * (3.31 + 3.37)));
        // ν = 0.3 lies a fifth of the way from 0.25 to 0.5.
        let c = KalkerTable::for_poisson(0.3).lookup(0.5, 1.0);
        assert!(close(c.c11, 3.62 + 0.2 * (4.83 - 3.62)));
        assert!(close(c.c33, 1.93 + 0.2 * (2.22 - 1.93)));
    }

    #[test]
    fn both_halves_meet_at_a_circle_and_clamp_below_g_0_1() {
        let t = KalkerTable::for_poisson(0.3);
        let (at, near) = (t.lookup(1.0, 1.0), t.lookup(1.0, 1.0 - 1e-9));
        for (x, y) in [
            (at.c11, near.c11),
            (at.c22, near.c22),
            (at.c23, near.c23),
            (at.c33, near.c33),
        ] {
            assert!((x - y).abs() < 1e-6, "continuous across a = b: {x} vs {y}");
        }
        assert_eq!(t.lookup(0.01, 1.0), t.lookup(0.1, 1.0));
        assert_eq!(t.lookup(1.0, 0.05), t.lookup(1.0, 0.1));
        assert_eq!(t.lookup(0.0, 1.0), KalkerCoefficients::default());
    }
}
