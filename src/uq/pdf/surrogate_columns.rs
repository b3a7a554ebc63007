//! The surrogate as a source of PDF columns: its values at the sample
//! points, a chunk of times at a time, from a cached basis matrix (or one
//! block of it), and what that pass holds in memory (`working_values`).

use super::*;

/// The values the surrogate's PDF pass holds at once besides its result:
/// the cached basis matrix (or one block of it), the samples' ζ, and per
/// worker one time chunk and the pooled range's two tails (1 % of the pooled
/// values, kept by each), so that a study can count them before it starts
/// (`study::memory`).
pub fn working_values(samples: usize, basis_size: usize, dims: usize, t_len: usize, workers: usize) -> usize {
    let n = samples.max(1);
    let phi = if n * basis_size <= PHI_CACHE_ENTRIES {
        n * basis_size
    } else {
        SAMPLE_BLOCK * basis_size
    };
    let tails = POOL_VALUES.min(n * t_len) / 100 + 2;
    phi + n * dims + workers * (surrogate_chunk_values(n, basis_size) + tails)
}

/// Values per chunk of the surrogate's histogram pass. Without the cached
/// basis every chunk re-evaluates it; chunks eight times larger amortise
/// that over more times.
pub(super) fn surrogate_chunk_values(n: usize, s: usize) -> usize {
    if n * s <= PHI_CACHE_ENTRIES {
        CHUNK_VALUES
    } else {
        CHUNK_VALUES * 8
    }
}

pub(super) struct Surrogate<'a> {
    basis: &'a PceBasis,
    coef: &'a DMatrix<f64>,
    n: usize,
    /// ζ of all samples, sample-major (N × n_dims).
    zeta: Vec<f64>,
    /// Ψ(ζ_i) as rows (N × S), when small enough to keep.
    pub(super) phi: Option<DMatrix<f64>>,
    /// With one input: `phi`'s rows in ascending ζ, for whole columns. The
    /// histogram and the quantiles do not depend on the order of the
    /// samples, and in this order the surrogate's values often come out
    /// sorted (a polynomial in ζ turns at most p − 1 times, and a
    /// monotone response's not at all), which `column_stats` then reads
    /// off without counting.
    pub(super) phi_by_zeta: Option<DMatrix<f64>>,
}

/// Without a cached basis matrix: one block of its rows, refilled per chunk.
pub(super) struct BlockScratch<'a> {
    block: DMatrix<f64>,
    evaluator: BasisEvaluator<'a>,
    row: Vec<f64>,
}

impl<'a> Surrogate<'a> {
    /// `by_zeta`: also keep the basis rows in ascending ζ (one input only),
    /// for a histogram pass.
    pub(super) fn new(basis: &'a PceBasis, coef: &'a DMatrix<f64>, opts: &PdfOptions, by_zeta: bool) -> Self {
        let (d, s, n) = (basis.n_dims(), basis.size(), opts.samples);
        let zeta = match basis.dims() {
            [dim] if opts.grid => midpoint_grid(dim, n),
            dims => {
                let mut rng = Pcg64::seed_from_u64(opts.seed);
                let mut zeta = vec![0.0; n * d];
                for z in zeta.chunks_exact_mut(d) {
                    random_zeta(&mut rng, dims, z);
                }
                zeta
            }
        };
        let mut src = Surrogate {
            basis,
            coef,
            n,
            zeta,
            phi: None,
            phi_by_zeta: None,
        };
        if surrogate_chunk_values(n, s) == CHUNK_VALUES {
            let mut phi = DMatrix::zeros(n, s);
            let mut scratch = src.block_scratch(0);
            src.fill_basis_rows(0, n, &mut phi, &mut scratch);
            if d == 1 && by_zeta {
                let mut order: Vec<usize> = (0..n).collect();
                order.sort_by(|&i, &j| src.zeta[i].total_cmp(&src.zeta[j]));
                src.phi_by_zeta = Some(phi.select_rows(order.iter()));
            }
            src.phi = Some(phi);
        }
        src
    }

    fn block_scratch(&self, rows: usize) -> BlockScratch<'a> {
        BlockScratch {
            block: DMatrix::zeros(rows, self.basis.size()),
            evaluator: self.basis.evaluator(),
            row: vec![0.0; self.basis.size()],
        }
    }

    /// Basis rows first..first+count into rows 0..count of m.
    fn fill_basis_rows(
        &self,
        first: usize,
        count: usize,
        m: &mut DMatrix<f64>,
        scratch: &mut BlockScratch<'a>,
    ) {
        let d = self.basis.n_dims();
        for r in 0..count {
            let i = first + r;
            scratch
                .evaluator
                .eval(&self.zeta[i * d..(i + 1) * d], &mut scratch.row);
            for (j, v) in scratch.row.iter().enumerate() {
                m[(r, j)] = *v;
            }
        }
    }
}

impl<'a> ColumnSource for Surrogate<'a> {
    type Scratch = Option<BlockScratch<'a>>;

    fn scratch(&self) -> Self::Scratch {
        self.phi.is_none().then(|| self.block_scratch(SAMPLE_BLOCK))
    }

    fn n_samples(&self) -> usize {
        self.n
    }

    fn n_times(&self) -> usize {
        self.coef.ncols()
    }

    fn chunk_values(&self) -> usize {
        surrogate_chunk_values(self.n, self.basis.size())
    }

    fn fill(&self, t0: usize, tc: usize, rows: usize, out: &mut [f64], scratch: &mut Self::Scratch) {
        let c = self.coef.columns(t0, tc);
        let mut out = DMatrixViewMut::from_slice(out, rows, tc);
        // whole columns in ζ order when there is one; a prefix (the pooled
        // range's subset) always in draw order, the i.i.d. order
        let phi = match &self.phi_by_zeta {
            Some(sorted) if rows == self.n => Some(sorted),
            _ => self.phi.as_ref(),
        };
        match (phi, scratch) {
            (Some(phi), _) => out.gemm(1.0, &phi.rows(0, rows), &c, 0.0),
            (None, Some(s)) => {
                let mut block = std::mem::take(&mut s.block);
                for first in (0..rows).step_by(SAMPLE_BLOCK) {
                    let nb = SAMPLE_BLOCK.min(rows - first);
                    self.fill_basis_rows(first, nb, &mut block, s);
                    out.rows_mut(first, nb).gemm(1.0, &block.rows(0, nb), &c, 0.0);
                }
                s.block = block;
            }
            (None, None) => unreachable!("scratch() gives a block whenever phi is not cached"),
        }
    }
}
