//! A flux-weighted random walk of tracer particles through the network: the particle
//! picture of the same equations the implicit step solves ([`Transfers`]).
//!
//! The semi-discrete equations V_i dc_i/dt = Σ_j w_{j→i} c_j − Σ_j w_{i→j} c_i are, for the
//! tracer mass m_i = V_i c_i, the master equation of a continuous-time Markov chain that
//! leaves pore i after an exponential residence time of mean V_i / Σ_j w_{i→j} for the
//! transfer i → j with probability w_{i→j} / Σ_j w_{i→j}. At D_m = 0 this is the classic
//! flux-weighted walk: the residence time V_i / Q_i (pore volume over the flow through it),
//! the next conduit chosen in proportion to its outflow. Particles enter at the inlet pores
//! in proportion to the entry weights (the flow through each inlet contact, for an
//! advective inlet) and are counted when they cross the outlet face; one that crosses the
//! inlet face (a reservoir inlet's back-diffusion) is lost.
//!
//! So the walk and the ADE have the same residence-time distribution; they differ by the
//! ADE's time step (O(Δt), partly removed by the breakthrough analysis) and the walk's
//! sampling noise (the mean to about σ/√N). Where they disagree by more, one of them is
//! wrong. The walk is exact in time, and costs one jump per pore visit: at small Pe a
//! particle visits pores many times before it leaves ([`WalkParams::max_jumps`]).
//!
//! Deterministic: particle k draws from its own Xoshiro256++ stream, seeded by the seed and
//! k, so the result does not depend on the thread count.

use super::transfers::Transfers;
use crate::error::NetworkError;
use petgraph::csr::Csr;
use petgraph::visit::EdgeRef;
use petgraph::Directed;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

/// Walk settings.
#[derive(Clone, Copy, Debug)]
pub struct WalkParams {
    /// Particles. Default 100 000 (the mean to ~σ/300).
    pub particles: usize,
    /// Seed of the random streams. Default 23.
    pub seed: u64,
    /// Jumps after which a particle is given up (counted in [`Walk::unfinished`]).
    /// Default 1 000 000.
    pub max_jumps: u64,
}

impl Default for WalkParams {
    fn default() -> Self {
        WalkParams { particles: 100_000, seed: 23, max_jumps: 1_000_000 }
    }
}

/// Arrival times of the walkers.
#[derive(Clone, Debug)]
pub struct Walk {
    /// Arrival times at the outlet face (s), sorted.
    pub arrival_s: Vec<f64>,
    /// Particles released.
    pub particles: usize,
    /// Particles that left through the inlet face.
    pub lost_inlet: usize,
    /// Particles stopped at `max_jumps`, or in a pore with no way out.
    pub unfinished: usize,
    /// Mean jumps per particle.
    pub mean_jumps: f64,
    /// Σ entry weight / flow out: C/C₀ at the outlet is this times the fraction arrived
    /// (1 for an advective inlet).
    pub weight_per_particle: f64,
}

/// The transfers as a graph: pores and the two faces as nodes, transfer rates w / V (1/s) as
/// edge weights (petgraph's compressed sparse rows: a node's out-edges are contiguous);
/// parallel transfers between one ordered pair (two throats joining the same pores) are one
/// edge with the sum of their rates.
pub fn rate_graph(transfers: &Transfers, volume_m3: &[f64]) -> Csr<(), f64, Directed, u32> {
    let mut edges: Vec<(u32, u32, f64)> =
        transfers.transfers.iter().map(|t| (t.from, t.to, t.weight / volume_m3[t.from as usize])).collect();
    edges.sort_by_key(|e| (e.0, e.1));
    edges.dedup_by(|later, kept| {
        let same = (later.0, later.1) == (kept.0, kept.1);
        if same {
            kept.2 += later.2;
        }
        same
    });
    // Nodes up to the largest index an edge names: a face no transfer reaches is no node,
    // and nothing asks for its edges.
    Csr::from_sorted_edges(&edges).expect("edges sorted by (from, to) above")
}

/// Releases `params.particles` walkers on `transfers` (of a system with pore volumes
/// `volume_m3`) and records when they reach the outlet face.
pub fn walk(
    transfers: &Transfers,
    volume_m3: &[f64],
    outflow_m3_s: f64,
    params: &WalkParams,
) -> Result<Walk, NetworkError> {
    let entry_total = transfers.entry_weight();
    if entry_total.is_nan() || entry_total <= 0.0 {
        return Err(NetworkError::NoInflow);
    }
    if outflow_m3_s.is_nan() || outflow_m3_s <= 0.0 {
        return Err(NetworkError::NoOutflow { outflow_m3_s });
    }
    if params.particles == 0 {
        return Err(NetworkError::InvalidParameter { name: "particles", must: "at least 1", value: 0.0 });
    }
    let g = rate_graph(transfers, volume_m3);
    let nodes = g.node_count() as u32;
    let total_rate: Vec<f64> = (0..transfers.pores as u32)
        .map(|i| if i < nodes { g.edges(i).map(|e| *e.weight()).sum() } else { 0.0 })
        .collect();
    let mut entry_cdf = Vec::with_capacity(transfers.entry.len());
    let mut acc = 0.0;
    for &(p, w) in &transfers.entry {
        acc += w;
        entry_cdf.push((acc / entry_total, p));
    }
    let (outlet, inlet) = (transfers.outlet(), transfers.inlet());
    // Outcome per particle: Ok(arrival time) or Err(true = lost at the inlet, false = unfinished),
    // with its jump count.
    let outcomes: Vec<(Result<f64, bool>, u64)> = (0..params.particles)
        .into_par_iter()
        .with_min_len(256)
        .map(|k| {
            let mut rng =
                Xoshiro256PlusPlus::seed_from_u64(params.seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let u: f64 = rng.random();
            let mut at = entry_cdf.iter().find(|e| e.0 >= u).map_or(entry_cdf[entry_cdf.len() - 1].1, |e| e.1);
            let (mut t, mut jumps) = (0.0, 0u64);
            loop {
                if at == outlet {
                    return (Ok(t), jumps);
                }
                if at == inlet {
                    return (Err(true), jumps);
                }
                let r = total_rate[at as usize];
                if r <= 0.0 || jumps >= params.max_jumps {
                    return (Err(false), jumps);
                }
                // Exponential residence time; 1 − u ∈ (0, 1] keeps the logarithm finite.
                let u: f64 = rng.random();
                t += -(1.0 - u).ln() / r;
                let pick = rng.random::<f64>() * r;
                let mut sum = 0.0;
                let mut next = None;
                for e in g.edges(at) {
                    sum += *e.weight();
                    next = Some(e.target());
                    if sum > pick {
                        break;
                    }
                }
                at = next.unwrap_or(at);
                jumps += 1;
            }
        })
        .collect();
    let mut arrival_s: Vec<f64> = outcomes.iter().filter_map(|o| o.0.ok()).collect();
    arrival_s.sort_by(f64::total_cmp);
    let lost_inlet = outcomes.iter().filter(|o| o.0 == Err(true)).count();
    let unfinished = outcomes.iter().filter(|o| o.0 == Err(false)).count();
    let mean_jumps = outcomes.iter().map(|o| o.1 as f64).sum::<f64>() / params.particles as f64;
    Ok(Walk {
        arrival_s,
        particles: params.particles,
        lost_inlet,
        unfinished,
        mean_jumps,
        weight_per_particle: entry_total / outflow_m3_s,
    })
}

impl Walk {
    /// The outlet C/C₀ at `times_s` (increasing) for a step injection (`pulse_s` None: the
    /// fraction arrived by t, times [`Walk::weight_per_particle`]) or a pulse of `pulse_s`
    /// seconds (F(t) − F(t − τ_p), the step response through the box).
    pub fn curve(&self, times_s: &[f64], pulse_s: Option<f64>) -> Vec<[f64; 2]> {
        let n = self.particles as f64;
        let f = |t: f64| self.arrival_s.partition_point(|&a| a <= t) as f64 / n * self.weight_per_particle;
        times_s
            .iter()
            .map(|&t| {
                let c = match pulse_s {
                    None => f(t),
                    Some(tp) => f(t) - if t > tp { f(t - tp) } else { 0.0 },
                };
                [t, c]
            })
            .collect()
    }
}
