//! The solver's policy in one place: which eigen-solver a problem of a given size takes, when a
//! sweep follows its modes instead of solving each speed afresh, and when a speed's work is
//! shared among the cores (theory manual §5.6 and §5.7). Each bound was chosen by measurement on
//! the shipped models (`cargo bench --bench analyses`, `docs/benchmarks.md`); the solvers read
//! [`SolverParams::DEFAULT`].

/// The eigen-solver policy (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverParams {
    /// Models of at most this many coordinates take the dense solver even when only their
    /// lowest modes are asked for (it costs about a millisecond there, and is the reference).
    pub dense_up_to: usize,
    /// The most reduced coordinates of a model whose every eigenvalue is asked for (the dense
    /// solver: its state matrix of 2n states and work arrays take about 50 n² bytes, 1.8 GB at
    /// 6000). The lowest modes of a larger model come from the sparse solver
    /// ([`super::sparse`]), which has no such limit.
    pub max_dense_coordinates: usize,
    /// State matrices of up to this many rows take whirl's own QR iteration
    /// ([`super::hqr`], after faer's Hessenberg reduction) when only eigenvalues are asked for:
    /// it works on the active block only, where faer's unblocked evd computes the whole Schur
    /// form. The bound is the largest state matrix this was checked on (a 250-element shaft);
    /// larger ones keep faer's solver.
    pub hqr_up_to: usize,
    /// Models of up to this many coordinates whose shift-invert Arnoldi run
    /// ([`super::sparse`]) fails go to the dense solver rather than through the restarted
    /// method: the case is an accumulation of roots inside the wanted set — rotating (internal)
    /// damping β puts a root near −1/β + iΩ for every shaft mode far above 1/β rad/s — which no
    /// Krylov space of that size resolves, so the restarts would only be spent before the dense
    /// solver took over anyway.
    pub arnoldi_up_to: usize,
    /// The largest `kl (kl + ku)` (the band LU's multiply–adds per coordinate at most,
    /// [`super::band::Band`]) of a model whose sweeps follow their modes: up to it a followed
    /// speed costs less than a fresh partial solve. The bound takes in the shipped models' bands
    /// — one shaft (bandwidth 7, cost 98), the single-disk rotor (bandwidth 15 after reordering,
    /// cost 450) and the two-disk rotor (bandwidth 23, cost 1058).
    pub follow_band_cost: usize,
    /// The fewest speeds of a sweep that follows its modes (a shorter one, like the three speeds
    /// of a quick look, solves each afresh in parallel).
    pub follow_from_speeds: usize,
    /// The band LU cost ([`super::band::Band::factor_cost`], multiply–adds) from which the mode
    /// following shares a speed's clusters among the cores: from there a factorization
    /// outweighs the cost of starting a thread several times over.
    pub parallel_from: usize,
}

impl SolverParams {
    /// The policy the solvers use.
    pub const DEFAULT: SolverParams = SolverParams {
        dense_up_to: 80,
        max_dense_coordinates: 6000,
        hqr_up_to: 2008,
        arnoldi_up_to: 600,
        follow_band_cost: 1100,
        follow_from_speeds: 8,
        parallel_from: 50_000,
    };
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams::DEFAULT
    }
}
