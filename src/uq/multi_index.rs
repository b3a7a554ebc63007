//! Total-degree multi-indices of a polynomial-chaos basis.
//!
//! Graded order: all indices of total degree 0, then 1, … up to p; within one
//! degree, lexicographically descending (the first dimension's exponent
//! largest first). So index 0 is the constant term and indices 1..=n are the
//! linear terms of dimensions 0..n−1 in order — statistics and tests rely on
//! that layout.

/// S = (n + p)! / (n! p!), the number of multi-indices of total degree ≤ p in
/// n dimensions. Saturates at `usize::MAX` instead of overflowing.
pub fn basis_size(n: usize, p: usize) -> usize {
    // C(n + p, k) with k = min(n, p), built up as C(m, i) for i = 1..=k; each
    // partial product is itself a binomial coefficient, so the division is exact.
    let k = n.min(p);
    let m = n as u128 + p as u128;
    let mut c: u128 = 1;
    for i in 1..=k as u128 {
        c = match c.checked_mul(m - k as u128 + i) {
            Some(v) => v / i,
            None => return usize::MAX,
        };
        if c > usize::MAX as u128 {
            return usize::MAX;
        }
    }
    c as usize
}

/// All multi-indices α ∈ ℕ^n with |α| ≤ p in graded order (see module doc).
///
/// Allocates `basis_size(n, p)` vectors: check that size first when n and p
/// come from a user ([`crate::uq::basis::PceBasis::new`] does).
pub fn total_degree(n: usize, p: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::with_capacity(basis_size(n, p).min(1 << 20));
    let mut current = vec![0usize; n];
    for degree in 0..=p {
        if n == 0 {
            if degree == 0 {
                out.push(Vec::new());
            }
            continue;
        }
        push_compositions(degree, 0, &mut current, &mut out);
    }
    out
}

/// Every way to write `remaining` as exponents of dims `dim..`, first
/// dimension's exponent descending.
fn push_compositions(remaining: usize, dim: usize, current: &mut [usize], out: &mut Vec<Vec<usize>>) {
    if dim + 1 == current.len() {
        current[dim] = remaining;
        out.push(current.to_vec());
        return;
    }
    for e in (0..=remaining).rev() {
        current[dim] = e;
        push_compositions(remaining - e, dim + 1, current, out);
    }
    current[dim] = 0;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn sizes_of_the_papers_cases() {
        assert_eq!(basis_size(1, 4), 5);
        assert_eq!(basis_size(2, 4), 15);
        assert_eq!(basis_size(3, 4), 35);
        assert_eq!(basis_size(5, 0), 1);
        assert_eq!(basis_size(1, 0), 1);
        assert_eq!(basis_size(10, 10), 184_756);
        assert_eq!(basis_size(usize::MAX, 3), usize::MAX);
        for (n, p) in [(1, 4), (2, 4), (3, 4), (4, 3), (3, 12), (6, 2)] {
            assert_eq!(total_degree(n, p).len(), basis_size(n, p));
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn graded_unique_and_complete() {
        let idx = total_degree(3, 4);
        assert_eq!(idx[0], vec![0, 0, 0]);
        assert_eq!(idx[1], vec![1, 0, 0]);
        assert_eq!(idx[2], vec![0, 1, 0]);
        assert_eq!(idx[3], vec![0, 0, 1]);
        assert_eq!(idx[4], vec![2, 0, 0]);
        let degrees: Vec<usize> = idx.iter().map(|a| a.iter().sum()).collect();
        assert!(degrees.windows(2).all(|w| w[0] <= w[1]));
        let mut sorted = idx.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), idx.len());
        // Brute force: every α with |α| ≤ 4 appears.
        let mut count = 0;
        for a in 0..=4 {
            for b in 0..=4 - a {
                for c in 0..=4 - a - b {
                    assert!(idx.contains(&vec![a, b, c]));
                    count += 1;
                }
            }
        }
        assert_eq!(count, 35);
    }
}
