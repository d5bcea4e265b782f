//! The network flow system: pressures p at pores with throat conductances g_ij and reservoir
//! conductances to the inlet (p = ΔP) and outlet (p = 0):
//!
//!   Σ_j g_ij (p_i − p_j) + g_in,i (p_i − ΔP) + g_out,i p_i = 0.
//!
//! The matrix is the weighted graph Laplacian plus diag(g_in + g_out): symmetric, and positive
//! definite when every connected cluster touches a reservoir (trimming guarantees it).
//!
//! Conditioning: conductances in SI span 1e-25…1e-12 m³/(Pa·s) on real rocks and 1e-12…1
//! relative within one network. The system is scaled symmetrically, Â = D^{-1/2} A D^{-1/2}
//! (unit diagonal), solved, unscaled, and the flux balance |Q_in − Q_out|/Q_in is checked.
//!
//! Solvers: faer sparse Cholesky (AMD ordering, supernodal/simplicial chosen by faer) up to
//! [`SolveParams::direct_max`] unknowns; above it, or if the factorisation fails, Jacobi-PCG
//! with a rayon SpMV (faer's rayon CG is slower, rust-deps.md).

use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::Side;
use rayon::prelude::*;

/// Solver settings.
#[derive(Clone, Copy, Debug)]
pub struct SolveParams {
    /// Largest system solved by Cholesky (unknowns). Default 300 000.
    pub direct_max: usize,
    /// Relative residual of the iterative fallback. Default 1e-12.
    pub cg_tol: f64,
    /// Iteration cap of the fallback. Default 100 000.
    pub cg_max_iter: usize,
}

impl Default for SolveParams {
    fn default() -> Self {
        SolveParams { direct_max: 300_000, cg_tol: 1e-12, cg_max_iter: 100_000 }
    }
}

/// Which linear solver produced a [`FlowSolution`]. Serialised as its text,
/// `cholesky` or `jacobi-pcg (N iterations)`.
#[derive(Clone, Debug, PartialEq)]
pub enum SolveMethod {
    /// No solve was needed (no percolating pore).
    None,
    /// Sparse Cholesky of the scaled system (faer).
    Cholesky,
    /// Jacobi-preconditioned CG.
    JacobiPcg {
        /// Iterations to the tolerance.
        iterations: usize,
        /// Why the Cholesky, tried first, failed (faer's message), if it was tried.
        cholesky_failed: Option<String>,
    },
}

impl std::fmt::Display for SolveMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveMethod::None => f.write_str("none"),
            SolveMethod::Cholesky => f.write_str("cholesky"),
            SolveMethod::JacobiPcg { iterations, cholesky_failed: None } => {
                write!(f, "jacobi-pcg ({iterations} iterations)")
            }
            SolveMethod::JacobiPcg { iterations, cholesky_failed: Some(e) } => {
                write!(f, "jacobi-pcg ({iterations} iterations; cholesky failed: {e})")
            }
        }
    }
}

impl serde::Serialize for SolveMethod {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Why a flow solve failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveFailure {
    /// A pore with no conductance to any pore or reservoir (a zero row).
    #[error("pore {pore} has no conductance to anything (diagonal {diagonal})")]
    Unconnected {
        /// Pore index in the solved system.
        pore: usize,
        /// Its diagonal entry (≤ 0 or NaN).
        diagonal: f64,
    },
    /// The pressures came out NaN or infinite.
    #[error("non-finite pressures")]
    NonFinite,
    /// CG met a direction of non-positive curvature.
    #[error("matrix not positive definite (CG breakdown)")]
    Breakdown,
    /// CG ran out of iterations.
    #[error("CG did not reach relative residual {tolerance} in {iterations} iterations")]
    NotConverged {
        /// Relative residual asked for.
        tolerance: f64,
        /// Iterations run.
        iterations: usize,
    },
    /// Inflow and outflow disagree beyond round-off: the solve is wrong.
    #[error("flux balance {balance:.3e} exceeds {limit:e}")]
    FluxBalance {
        /// |Q_in − Q_out| / Q.
        balance: f64,
        /// The largest accepted.
        limit: f64,
    },
}

/// A solved flow problem.
#[derive(Clone, Debug)]
pub struct FlowSolution {
    /// Pore pressures (units of ΔP).
    pub pressure: Vec<f64>,
    /// Total flow from dissipation, Q = (Σ g Δp²)/ΔP over every conduit including the
    /// reservoir ones. Each term is positive and the dominant (most resistive) terms carry
    /// large, accurate Δp, so this stays accurate when conductances span many decades, where
    /// the inlet sum Σ g_in (ΔP − p) cancels catastrophically.
    pub q: f64,
    /// Flow into the network from the inlet reservoir.
    pub q_in: f64,
    /// Flow out into the outlet reservoir.
    pub q_out: f64,
    /// |Q_in − Q_out| / Q.
    pub flux_balance: f64,
    /// The solver that produced it.
    pub method: SolveMethod,
}

/// Solves the system for `n` pores; `edges` are `(i, j, g_ij)`, `g_in`/`g_out` per pore (0 if
/// not a boundary pore), inlet pressure `dp`.
pub fn solve_flow(
    n: usize,
    edges: &[(u32, u32, f64)],
    g_in: &[f64],
    g_out: &[f64],
    dp: f64,
    params: &SolveParams,
) -> Result<FlowSolution, SolveFailure> {
    let extra: Vec<f64> = (0..n).map(|i| g_in[i] + g_out[i]).collect();
    let rhs: Vec<f64> = (0..n).map(|i| g_in[i] * dp).collect();
    let (pressure, method) = solve_graph(n, edges, &extra, &rhs, params)?;
    let q_in: f64 = (0..n).map(|i| g_in[i] * (dp - pressure[i])).sum();
    let q_out: f64 = (0..n).map(|i| g_out[i] * pressure[i]).sum();
    if !(q_in.is_finite() && q_out.is_finite()) || pressure.iter().any(|p| !p.is_finite()) {
        return Err(SolveFailure::NonFinite);
    }
    let mut work: f64 = edges.iter().map(|&(i, j, g)| g * (pressure[i as usize] - pressure[j as usize]).powi(2)).sum();
    work += (0..n).map(|i| g_in[i] * (dp - pressure[i]).powi(2) + g_out[i] * pressure[i].powi(2)).sum::<f64>();
    let q = work / dp;
    let flux_balance = if q > 0.0 { (q_in - q_out).abs() / q } else { f64::INFINITY };
    Ok(FlowSolution { pressure, q, q_in, q_out, flux_balance, method })
}

/// Solves (L + diag(`extra`)) x = `rhs` for the weighted graph Laplacian L of `edges` (i, j,
/// g_ij > 0) on `n` nodes: symmetric, positive definite when every connected cluster has some
/// `extra` > 0. Scaled to a unit diagonal, then Cholesky up to [`SolveParams::direct_max`]
/// unknowns (Jacobi-PCG above it or if the factorisation fails). Returns x and the method used.
pub fn solve_graph(
    n: usize,
    edges: &[(u32, u32, f64)],
    extra: &[f64],
    rhs: &[f64],
    params: &SolveParams,
) -> Result<(Vec<f64>, SolveMethod), SolveFailure> {
    let mut diag = extra.to_vec();
    for &(i, j, g) in edges {
        diag[i as usize] += g;
        diag[j as usize] += g;
    }
    if let Some(i) = diag.iter().position(|&d| d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)) {
        return Err(SolveFailure::Unconnected { pore: i, diagonal: diag[i] });
    }
    let s: Vec<f64> = diag.iter().map(|d| 1.0 / d.sqrt()).collect();
    let rhs: Vec<f64> = (0..n).map(|i| s[i] * rhs[i]).collect();
    let off: Vec<(usize, usize, f64)> =
        edges.iter().map(|&(i, j, g)| (i as usize, j as usize, -g * s[i as usize] * s[j as usize])).collect();
    let (y, method) = if n <= params.direct_max {
        match cholesky(n, &off, &rhs) {
            Ok(y) => (y, SolveMethod::Cholesky),
            Err(e) => {
                let (y, iterations) = pcg(n, &off, &rhs, params)?;
                (y, SolveMethod::JacobiPcg { iterations, cholesky_failed: Some(e) })
            }
        }
    } else {
        let (y, iterations) = pcg(n, &off, &rhs, params)?;
        (y, SolveMethod::JacobiPcg { iterations, cholesky_failed: None })
    };
    Ok((y.iter().zip(&s).map(|(y, s)| y * s).collect(), method))
}

/// Scaled matrix (unit diagonal, off-diagonal `off`, both triangles implied) by Cholesky.
fn cholesky(n: usize, off: &[(usize, usize, f64)], rhs: &[f64]) -> Result<Vec<f64>, String> {
    let mut trip: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(n + off.len());
    trip.extend((0..n).map(|i| Triplet::new(i, i, 1.0)));
    // Lower triangle only (row > col); faer reads the side it is told to.
    trip.extend(off.iter().map(|&(i, j, v)| Triplet::new(i.max(j), i.min(j), v)));
    let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &trip).map_err(|e| format!("{e:?}"))?;
    let llt = a.sp_cholesky(Side::Lower).map_err(|e| format!("{e:?}"))?;
    let mut b = faer::Mat::<f64>::from_fn(n, 1, |i, _| rhs[i]);
    llt.solve_in_place(b.as_mut());
    Ok((0..n).map(|i| b[(i, 0)]).collect())
}

/// Jacobi-PCG on the scaled system (the scaling is the Jacobi preconditioner). Returns the
/// solution and the iteration count.
fn pcg(
    n: usize,
    off: &[(usize, usize, f64)],
    rhs: &[f64],
    params: &SolveParams,
) -> Result<(Vec<f64>, usize), SolveFailure> {
    // CSR of the symmetric off-diagonal part.
    let mut deg = vec![0usize; n + 1];
    for &(i, j, _) in off {
        deg[i + 1] += 1;
        deg[j + 1] += 1;
    }
    for i in 0..n {
        deg[i + 1] += deg[i];
    }
    let mut col = vec![0usize; deg[n]];
    let mut val = vec![0.0; deg[n]];
    let mut fill = deg.clone();
    for &(i, j, v) in off {
        col[fill[i]] = j;
        val[fill[i]] = v;
        fill[i] += 1;
        col[fill[j]] = i;
        val[fill[j]] = v;
        fill[j] += 1;
    }
    let spmv = |x: &[f64], y: &mut [f64]| {
        y.par_iter_mut().enumerate().with_min_len(4096).for_each(|(i, yi)| {
            let mut s = x[i];
            for k in deg[i]..deg[i + 1] {
                s += val[k] * x[col[k]];
            }
            *yi = s;
        });
    };
    let dot = |a: &[f64], b: &[f64]| -> f64 { a.par_iter().zip(b).with_min_len(4096).map(|(x, y)| x * y).sum() };
    let mut x = vec![0.0; n];
    let mut r = rhs.to_vec();
    let mut p = r.clone();
    let mut ap = vec![0.0; n];
    let mut rr = dot(&r, &r);
    let bnorm = rr.sqrt();
    if bnorm == 0.0 {
        return Ok((x, 0));
    }
    for it in 1..=params.cg_max_iter {
        spmv(&p, &mut ap);
        let pap = dot(&p, &ap);
        if pap <= 0.0 {
            return Err(SolveFailure::Breakdown);
        }
        let alpha = rr / pap;
        x.par_iter_mut().zip(&p).for_each(|(x, p)| *x += alpha * p);
        r.par_iter_mut().zip(&ap).for_each(|(r, a)| *r -= alpha * a);
        let rr_new = dot(&r, &r);
        if rr_new.sqrt() <= params.cg_tol * bnorm {
            return Ok((x, it));
        }
        let beta = rr_new / rr;
        rr = rr_new;
        p.par_iter_mut().zip(&r).for_each(|(p, r)| *p = r + beta * *p);
    }
    Err(SolveFailure::NotConverged { tolerance: params.cg_tol, iterations: params.cg_max_iter })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain of n pores with conductances spanning 1e-12…1: series conductance is exact.
    fn chain(n: usize, decades: f64, params: &SolveParams) -> (FlowSolution, f64) {
        let g: Vec<f64> = (0..=n).map(|k| 10f64.powf(-decades * ((k * 7) % (n + 1)) as f64 / n as f64)).collect();
        let edges: Vec<(u32, u32, f64)> = (0..n - 1).map(|k| (k as u32, k as u32 + 1, g[k + 1])).collect();
        let mut gin = vec![0.0; n];
        let mut gout = vec![0.0; n];
        gin[0] = g[0];
        gout[n - 1] = g[n];
        let exact = 1.0 / g.iter().map(|g| 1.0 / g).sum::<f64>();
        (solve_flow(n, &edges, &gin, &gout, 1.0, params).unwrap(), exact)
    }

    #[test]
    fn conductances_spanning_twelve_decades_solve_exactly() {
        // Series chain: Q = 1/Σ(1/g). With scaling, Cholesky pressures are at round-off and the
        // dissipation flux is exact to ~1e-7 (measured 3e-8: round-off of the few large Δp); the
        // inlet/outlet sums cancel (p₀ = 1 − O(1e-12), so 1 − p₀ keeps only ~1e-16/1e-12 of its
        // digits) and their balance is only ~1e-4 here (measured 1.6e-4; asserted < 1e-3):
        // that is why Q comes from dissipation.
        let (sol, exact) = chain(50, 12.0, &SolveParams::default());
        assert!((sol.q / exact - 1.0).abs() < 1e-6, "{} vs {exact}", sol.q);
        assert!(sol.flux_balance < 1e-3);
        // The iterative fallback is for huge, moderately conditioned networks: on this chain the
        // scaled matrix has κ ~ 10^decades and a residual of 1e-12 bounds the error by ~κ·1e-12
        // (12 decades measured: 1.6 % off). Six decades must be exact to 1e-5.
        let (sol, exact) = chain(50, 6.0, &SolveParams { direct_max: 0, ..Default::default() });
        assert!(matches!(sol.method, SolveMethod::JacobiPcg { .. }), "{}", sol.method);
        assert!((sol.q / exact - 1.0).abs() < 1e-5, "{} vs {exact}", sol.q);
    }

    #[test]
    fn cholesky_and_pcg_agree_on_a_lattice() {
        let m = 12;
        let id = |i: usize, j: usize| (i * m + j) as u32;
        let mut edges = Vec::new();
        for i in 0..m {
            for j in 0..m {
                let w = 1.0 + ((i * 31 + j * 17) % 7) as f64;
                if j + 1 < m {
                    edges.push((id(i, j), id(i, j + 1), w));
                }
                if i + 1 < m {
                    edges.push((id(i, j), id(i + 1, j), w * 1e-3));
                }
            }
        }
        let n = m * m;
        let gin: Vec<f64> = (0..n).map(|k| if k % m == 0 { 2.0 } else { 0.0 }).collect();
        let gout: Vec<f64> = (0..n).map(|k| if k % m == m - 1 { 2.0 } else { 0.0 }).collect();
        let a = solve_flow(n, &edges, &gin, &gout, 1.0, &SolveParams::default()).unwrap();
        let b = solve_flow(n, &edges, &gin, &gout, 1.0, &SolveParams { direct_max: 0, ..Default::default() }).unwrap();
        for (x, y) in a.pressure.iter().zip(&b.pressure) {
            assert!((x - y).abs() < 1e-9);
        }
    }

    #[test]
    fn isolated_pore_is_an_error_not_a_panic() {
        let r = solve_flow(2, &[], &[1.0, 0.0], &[0.0, 0.0], 1.0, &SolveParams::default());
        assert!(r.is_err());
    }
}
