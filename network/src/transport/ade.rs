//! Transient advection–diffusion between pores, implicit (backward) Euler in time:
//!
//!   (V/Δt + T) c^{n+1} = (V/Δt) c^n + e c̄_in^n,
//!
//! with T the transfer matrix ([`Transfers`]: T_ii = Σ w out of i, T_ji = −w for a transfer
//! i → j), e the inlet entry weights and c̄_in^n the inlet C/C₀ averaged over the step, so a
//! pulse shorter than a step still injects exactly Q C₀ τ_p. V/Δt + T is an M-matrix (its
//! off-diagonal entries ≤ 0, columns diagonally dominant, rows too by continuity of the
//! flow), so every step keeps 0 ≤ c ≤ max(c, c̄_in): no negative concentration and no
//! overshoot at any Pe or Δt. It is assembled once with sprs, factorised once by faer's
//! sparse LU and solved every step.
//!
//! Time error: for any linear system the backward-Euler step response is the exact one seen
//! through a geometric delay (its z-transform is the Laplace transform at s = (1 − z⁻¹)/Δt),
//! so sampled at t_n = n Δt its residence-time distribution has the trapezoid mean Δt/2 late
//! and exactly t̄ Δt more variance, up to O(Δt²); the breakthrough analysis removes both
//! (`implicit_step_s` of the poresph crate's `BreakthroughInput`).

use super::system::TransportSystem;
use super::transfers::Transfers;
use super::{Reach, TransportParams};
use crate::error::NetworkError;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Lu;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};

/// The implicit step of one system at a fixed Δt.
pub struct ImplicitEuler {
    lu: Lu<usize, f64>,
    /// V_i / Δt (m³/s).
    storage: Vec<f64>,
    entry: Vec<(u32, f64)>,
    /// `(pore, w)` of the transfers to the outlet face.
    exits: Vec<(u32, f64)>,
    c: Vec<f64>,
    rhs: faer::Mat<f64>,
    dt: f64,
}

impl ImplicitEuler {
    /// Assembles and factorises V/Δt + T for `transfers` of `sys`, starting from c = 0.
    pub fn new(sys: &TransportSystem, transfers: &Transfers, dt: f64) -> Result<ImplicitEuler, NetworkError> {
        Self::resume(sys, transfers, dt, vec![0.0; sys.pores()])
    }

    /// As [`ImplicitEuler::new`], starting from the pore concentrations `c`.
    pub fn resume(
        sys: &TransportSystem,
        transfers: &Transfers,
        dt: f64,
        c: Vec<f64>,
    ) -> Result<ImplicitEuler, NetworkError> {
        let n = sys.pores();
        if !(dt.is_finite() && dt > 0.0) {
            return Err(NetworkError::InvalidParameter { name: "time step (s)", must: "positive", value: dt });
        }
        if let Some(&v) = sys.volume_m3.iter().find(|&&v| !(v.is_finite() && v > 0.0)) {
            return Err(NetworkError::InvalidParameter { name: "pore volume (m³)", must: "positive", value: v });
        }
        let storage: Vec<f64> = sys.volume_m3.iter().map(|v| v / dt).collect();
        let mut m = sprs::TriMat::with_capacity((n, n), n + 2 * transfers.transfers.len());
        for (i, &s) in storage.iter().enumerate() {
            m.add_triplet(i, i, s);
        }
        let mut exits = Vec::new();
        for t in &transfers.transfers {
            let (i, j) = (t.from as usize, t.to as usize);
            m.add_triplet(i, i, t.weight);
            if j < n {
                m.add_triplet(j, i, -t.weight);
            } else if t.to == transfers.outlet() {
                exits.push((t.from, t.weight));
            }
        }
        // sprs sums duplicates and sorts the row indices of each column, as faer requires.
        let csc: sprs::CsMat<f64> = m.to_csc();
        let indptr = csc.indptr();
        let lu = {
            let symbolic = SymbolicSparseColMatRef::new_checked(n, n, indptr.raw_storage(), None, csc.indices());
            SparseColMatRef::new(symbolic, csc.data())
                .sp_lu()
                .map_err(|e| NetworkError::SparseLu { message: format!("{e:?}") })?
        };
        Ok(ImplicitEuler { lu, storage, entry: transfers.entry.clone(), exits, c, rhs: faer::Mat::zeros(n, 1), dt })
    }

    /// Δt (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Advances one step with the inlet C/C₀ averaged over it.
    pub fn step(&mut self, c_inlet: f64) {
        for (i, (s, c)) in self.storage.iter().zip(&self.c).enumerate() {
            self.rhs[(i, 0)] = s * c;
        }
        for &(i, w) in &self.entry {
            self.rhs[(i as usize, 0)] += w * c_inlet;
        }
        self.lu.solve_in_place(self.rhs.as_mut());
        for (i, c) in self.c.iter_mut().enumerate() {
            *c = self.rhs[(i, 0)];
        }
    }

    /// Pore concentrations C/C₀.
    pub fn concentration(&self) -> &[f64] {
        &self.c
    }

    /// The pore concentrations, giving the stepper up (to resume at another Δt).
    pub fn into_concentration(self) -> Vec<f64> {
        self.c
    }

    /// Solute flux out through the outlet face, Σ w c (m³/s × C/C₀).
    pub fn outlet_flux(&self) -> f64 {
        self.exits.iter().map(|&(i, w)| w * self.c[i as usize]).sum()
    }
}

/// The ADE's outlet curve.
#[derive(Clone, Debug)]
pub struct AdeCurve {
    /// `[t_s, c_over_c0]` from `[0, 0]`, every step.
    pub curve: Vec<[f64; 2]>,
    /// Δt of the steps up to the tail (s), (V/Q) / steps per pore volume.
    pub time_step_s: f64,
    /// Largest Δt the tail grew to (s).
    pub largest_step_s: f64,
    /// Steps taken.
    pub steps: usize,
    /// Whether the tracer left in (pulse) or still missing from (step) the reachable pores
    /// fell below `completion` before `max_pore_volumes`.
    pub complete: bool,
    /// Smallest and largest pore C/C₀ over the run.
    pub c_range: [f64; 2],
    /// What the run left, over the whole: tracer still to enter the reachable pores (step,
    /// over their volume) or still inside them (pulse, over the injected amount). For a step
    /// the curve's mean arrival time is short by exactly this fraction of V/Q.
    pub remaining: f64,
}

/// Steps between two doublings of Δt in the tail.
const STEPS_BETWEEN_GROWTH: usize = 20;

/// Runs the ADE on `sys` with its `transfers` from c = 0, a step injection
/// (`params.pulse_s` None) or a pulse, until complete (`params.completion`, over the pores in
/// `reach`) or `params.max_pore_volumes`. The outlet C/C₀ is the outlet solute flux over the
/// flow out; Δt = (V/Q) / `params.steps_per_pore_volume` with V the reached volume.
///
/// The tail: dead ends that only diffusion reaches empty (or fill) on their own time T,
/// which at high Pe is thousands of V/Q. Once the injection is over, two pore volumes have
/// passed, and what is left decays per step by less than 1/(2 · steps per pore volume) of
/// itself (Δt < T / (2 · steps per pore volume)), Δt doubles (the LU is refactorised), at
/// most every 20 steps: the tail keeps about as many steps per e-folding as the front had per
/// pore volume, so its share of the moments carries the same relative time error
/// (the analysis removes the front step's bias; the tail's is of order 1/steps per pore
/// volume of its own share).
pub fn ade_breakthrough(
    sys: &TransportSystem,
    transfers: &Transfers,
    reach: &Reach,
    params: &TransportParams,
) -> Result<AdeCurve, NetworkError> {
    let q = sys.outflow_m3_s();
    if q.is_nan() || q <= 0.0 {
        return Err(NetworkError::NoOutflow { outflow_m3_s: q });
    }
    let steps_per_pv = params.steps_per_pore_volume.max(1) as f64;
    let tau = reach.volume_m3 / sys.inflow_m3_s();
    let dt0 = tau / steps_per_pv;
    let mut dt = dt0;
    let mut stepper = ImplicitEuler::new(sys, transfers, dt)?;
    let t_max = params.max_pore_volumes * tau;
    let (end, final_c, scale) = match params.pulse_s {
        None => (0.0, 1.0, reach.volume_m3),
        Some(tp) => (tp, 0.0, sys.inflow_m3_s() * tp),
    };
    let grow_after = end.max(2.0 * tau);
    let mut curve = vec![[0.0, 0.0]];
    let mut c_range = [0.0f64, 0.0f64];
    let (mut t, mut steps, mut complete, mut since_growth) = (0.0, 0, false, 0);
    let mut left_before: Option<f64> = None;
    let mut remaining = 1.0;
    while t < t_max {
        let t1 = t + dt;
        let c_in = match params.pulse_s {
            None => 1.0,
            Some(tp) => ((tp.min(t1) - t) / dt).clamp(0.0, 1.0),
        };
        stepper.step(c_in);
        (t, steps, since_growth) = (t1, steps + 1, since_growth + 1);
        let c = stepper.concentration();
        for &x in c {
            c_range = [c_range[0].min(x), c_range[1].max(x)];
        }
        curve.push([t, stepper.outlet_flux() / q]);
        if t < end {
            continue;
        }
        let left: f64 = reach.pores.iter().map(|&i| sys.volume_m3[i as usize] * (c[i as usize] - final_c).abs()).sum();
        remaining = left / scale;
        if left <= params.completion * scale {
            complete = true;
            break;
        }
        let slow = left_before.is_some_and(|b| b > left && (b - left) / left * steps_per_pv < 0.5);
        left_before = Some(left);
        if t >= grow_after && slow && since_growth >= STEPS_BETWEEN_GROWTH {
            dt *= 2.0;
            since_growth = 0;
            stepper = ImplicitEuler::resume(sys, transfers, dt, stepper.into_concentration())?;
        }
    }
    Ok(AdeCurve { curve, time_step_s: dt0, largest_step_s: dt, steps, complete, c_range, remaining })
}
