//! Polynomial chaos: Jacobi basis, designs, collocation fit, statistics, PDFs (SPEC.md section 12).
