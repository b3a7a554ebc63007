//! Normal contact: the nonlinear Hertzian stiffness and the normal force
//! (docs/MODEL.md §5, Eq. 3.26–3.30, Table 3.3).

use super::geometry::Curvatures;

/// Table 3.3: |cos θ| against Γ/2 (the two halves of the printed table are
/// mirror images, so one column of |cos θ| serves both).
const GAMMA_HALF: [(f64, f64); 21] = [
    (0.0, 1.0),
    (0.1711, 0.9934),
    (0.3329, 0.9741),
    (0.4781, 0.9436),
    (0.6022, 0.9036),
    (0.7036, 0.8566),
    (0.7836, 0.8048),
    (0.8446, 0.7503),
    (0.8900, 0.6949),
    (0.9231, 0.6398),
    (0.9467, 0.5861),
    (0.9634, 0.5346),
    (0.9750, 0.4859),
    (0.9831, 0.4401),
    (0.9886, 0.3974),
    (0.9923, 0.3580),
    (0.9949, 0.3217),
    (0.9966, 0.2885),
    (0.9977, 0.2582),
    (0.9985, 0.2307),
    (0.9990, 0.2058),
];

/// Slope of Γ/2 over each of the 20 segments of Table 3.3.
const SLOPES: [f64; 20] = {
    let mut s = [0.0; 20];
    let mut i = 0;
    while i < 20 {
        let ((x0, y0), (x1, y1)) = (GAMMA_HALF[i], GAMMA_HALF[i + 1]);
        s[i] = (y1 - y0) / (x1 - x0);
        i += 1;
    }
    s
};

/// Cells of |cos θ| ∈ [0, 1) for finding a segment of [`GAMMA_HALF`]:
/// narrower than its narrowest segment, so a cell holds at most one knot.
const CELLS: usize = 2048;
const _: () = {
    let mut i = 0;
    while i + 1 < GAMMA_HALF.len() {
        assert!(GAMMA_HALF[i + 1].0 - GAMMA_HALF[i].0 > 1.0 / CELLS as f64);
        i += 1;
    }
};

/// The segment of [`GAMMA_HALF`] at each cell's lower edge (the last knot
/// at or below it, at most the last segment).
static SEGMENT_AT_CELL: [u8; CELLS] = {
    let mut cells = [0u8; CELLS];
    let mut c = 0;
    while c < CELLS {
        let x = c as f64 / CELLS as f64;
        let mut i = 0;
        while i + 1 < SLOPES.len() && GAMMA_HALF[i + 1].0 <= x {
            i += 1;
        }
        cells[c] = i as u8;
        c += 1;
    }
    cells
};

/// Γ/2 by linear interpolation in |cos θ|, clamped outside the table
/// (docs/MODEL.md §5). It runs in every right-hand side: the segment is the
/// cell's, or the next one if the cell holds a knot below x (a table read
/// and one comparison instead of a five-step search), and the slopes are
/// precomputed, so no division is left.
pub fn gamma_half(cos_theta: f64) -> f64 {
    let x = cos_theta.abs();
    let (first, last) = (GAMMA_HALF[0], GAMMA_HALF[GAMMA_HALF.len() - 1]);
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    // The last knot at or below x: segment i runs from knot i to i + 1.
    // x·CELLS is exact and below CELLS (x < 0.999 here); through u32, one
    // conversion (to u64 it takes x86-64 a dozen instructions).
    let mut i = usize::from(SEGMENT_AT_CELL[(x * CELLS as f64) as u32 as usize]);
    if i + 1 < SLOPES.len() && GAMMA_HALF[i + 1].0 <= x {
        i += 1;
    }
    let (x0, y0) = GAMMA_HALF[i];
    y0 + SLOPES[i] * (x - x0)
}

/// dΓ/2 / d cos θ at `cos_theta`: the slope of the segment it lies in
/// (one-sided at a knot, as [`gamma_half`] interpolates), zero where the
/// table is clamped.
pub fn gamma_half_rate(cos_theta: f64) -> f64 {
    let x = cos_theta.abs();
    if x <= GAMMA_HALF[0].0 || x >= GAMMA_HALF[GAMMA_HALF.len() - 1].0 {
        return 0.0;
    }
    let mut i = usize::from(SEGMENT_AT_CELL[(x * CELLS as f64) as u32 as usize]);
    if i + 1 < SLOPES.len() && GAMMA_HALF[i + 1].0 <= x {
        i += 1;
    }
    if cos_theta < 0.0 {
        -SLOPES[i]
    } else {
        SLOPES[i]
    }
}

/// K_H for wheel radius `r_w` and rail radius `r_r`; see [`stiffness`].
pub fn hertz_stiffness(e_prime: f64, r_w: f64, r_r: f64) -> f64 {
    stiffness(e_prime, &Curvatures::new(r_w, r_r))
}

/// K_H = (2E'√R_o / 3)·(Γ/2)^(−1/2), with the effective radius 1/R_o = ½(1/R_w + 1/R_r)
/// and cos θ = −(R_o/2)(1/R_w − 1/R_r).
///
/// **Decision (K_H exponent)**, docs/MODEL.md §5: the printed formula lost the
/// exponent of Γ/2; −1/2 reproduces the paper's 1.54484e11 N/m within 0.5 %.
pub fn stiffness(e_prime: f64, k: &Curvatures) -> f64 {
    let r_o = 2.0 * k.inv_sum;
    let cos_theta = -(k.wheel - k.rail) * k.inv_sum;
    (2.0 / 3.0) * e_prime * (r_o / gamma_half(cos_theta)).sqrt()
}

/// Hertz's force law F_n = K_H·h_o^{3/2}; zero once contact is lost (h_o ≤ 0).
pub fn normal_force(k_h: f64, h_o: f64) -> f64 {
    if h_o > 0.0 {
        k_h * h_o * h_o.sqrt()
    } else {
        0.0
    }
}

/// The approach that carries a static load: h_o = (F/K_H)^{2/3}.
pub fn static_approach(k_h: f64, load: f64) -> f64 {
    libm::pow(load / k_h, 2.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_stiffness_matches_the_paper() {
        // R_w = 0.46 m, R_r = 7.259 m, E' = 2.1e11 Pa: the paper reports 1.54484e11 N/m.
        let k = hertz_stiffness(2.1e11, 0.46, 1.0 / (2.0 * 0.068877));
        assert!((k - 1.550e11).abs() / 1.550e11 < 2e-3, "K_H = {k:e}");
        assert!((k - 1.54484e11).abs() / 1.54484e11 < 5e-3);
    }

    #[test]
    fn the_cell_lookup_finds_the_segment_a_search_finds() {
        let segment_by_search = |x: f64| (0..SLOPES.len()).rev().find(|&i| GAMMA_HALF[i].0 <= x).unwrap();
        let mut xs: Vec<f64> = (0..200_000).map(|k| k as f64 / 200_000.0 * 0.999).collect();
        for &(x, _) in &GAMMA_HALF[1..GAMMA_HALF.len() - 1] {
            xs.extend([
                f64::from_bits(x.to_bits() - 1),
                x,
                f64::from_bits(x.to_bits() + 1),
            ]);
        }
        for x in xs.into_iter().filter(|&x| x > 0.0 && x < 0.9990) {
            let i = segment_by_search(x);
            let (x0, y0) = GAMMA_HALF[i];
            assert_eq!(gamma_half(x), y0 + SLOPES[i] * (x - x0), "x = {x}");
        }
    }

    #[test]
    fn gamma_half_interpolates_and_clamps() {
        assert_eq!(gamma_half(0.0), 1.0);
        assert_eq!(gamma_half(-0.4781), 0.9436);
        assert!((gamma_half(0.5 * (0.8446 + 0.8900)) - 0.5 * (0.7503 + 0.6949)).abs() < 1e-12);
        assert_eq!(gamma_half(1.0), 0.2058);
        // Every knot exactly, and every midpoint, against the table itself.
        for w in GAMMA_HALF.windows(2) {
            let ((x0, y0), (x1, y1)) = (w[0], w[1]);
            assert_eq!(gamma_half(x0), y0);
            let mid = gamma_half(0.5 * (x0 + x1));
            assert!(
                (mid - 0.5 * (y0 + y1)).abs() < 1e-12,
                "between {x0} and {x1}: {mid}"
            );
        }
    }

    #[test]
    fn force_law_and_static_approach_are_inverse() {
        let k = 1.55e11;
        let h = static_approach(k, 800.0 * 9.81);
        assert!((normal_force(k, h) - 7848.0).abs() < 1e-8);
        assert_eq!(normal_force(k, -1e-6), 0.0);
        assert_eq!(normal_force(k, 0.0), 0.0);
    }
}
