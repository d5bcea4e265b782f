//! The resolution advisor: how many particles span the throats that carry the flow at K
//! particles per voxel edge, and which K would resolve them.
//!
//! A throat of inscribed radius r (voxels, the distance map's value: voxel centre to the
//! nearest solid voxel centre) is 2r − 1 voxels wide between the solid voxel faces, so
//! (2r − 1) K particles across. The SPH tests resolve a channel to 1 % with 20 particles across
//! (sph/tests/poiseuille.rs) and to a few % with 8; below 8 the throat's flow is not resolved.
//! The advisor warns when throats with fewer than [`MIN_ACROSS`] particles carry more than
//! [`MAX_UNRESOLVED_SHARE`] of the flow (the network's throat flows, Σ|Q| over throats).

use serde::Serialize;

/// Particles across a throat below which its flow counts as unresolved.
pub const MIN_ACROSS: f64 = 8.0;
/// Largest share of the flow that may run through unresolved throats without a warning.
pub const MAX_UNRESOLVED_SHARE: f64 = 0.10;
/// Largest K the advisor proposes.
const MAX_K: usize = 16;

/// The advisor's verdict at one resolution.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Advice {
    /// Particles per voxel edge of the run.
    pub per_voxel: usize,
    /// Share of the throat flow through throats with fewer than 8 particles across.
    pub unresolved_flow_share: f64,
    /// Flow-weighted median of the particles across the throats.
    pub median_particles_across: f64,
    /// Whether the share exceeds 10 %.
    pub warn: bool,
    /// The smallest K that brings the share to 10 % or below (None: above 16).
    pub suggested_per_voxel: Option<usize>,
    /// Particles (fluid + wall) the suggested K would need, scaled as K³ from this run's.
    pub suggested_particles: Option<u64>,
    /// Estimated wall time at the suggested K (s), from this run's particle-steps per second
    /// and steps growing as K² (the viscous step shrinks as Δx²); None before a run.
    pub suggested_wall_s: Option<f64>,
}

/// Share of the flow in throats with fewer than 8 particles across at `k` per voxel, from
/// `throats` = (inscribed radius in voxels, flow share).
fn unresolved_share(throats: &[(f64, f64)], k: usize) -> f64 {
    throats.iter().filter(|(r, _)| across(*r, k) < MIN_ACROSS).map(|(_, s)| s).sum()
}

fn across(r: f64, k: usize) -> f64 {
    (2.0 * r - 1.0).max(1.0) * k as f64
}

/// Advice for a run at `k` particles per voxel edge with `particles` particles; `cost` is this
/// run's (steps, particle-steps per second) once it has run.
pub fn advise(throats: &[(f64, f64)], k: usize, particles: u64, cost: Option<(u64, f64)>) -> Advice {
    let share = unresolved_share(throats, k);
    let mut sorted: Vec<(f64, f64)> = throats.iter().map(|&(r, s)| (across(r, k), s)).collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut acc = 0.0;
    let median = sorted.iter().find(|(_, s)| {
        acc += s;
        acc >= 0.5
    });
    let suggested = (k..=MAX_K).find(|&kk| unresolved_share(throats, kk) <= MAX_UNRESOLVED_SHARE);
    let ratio = |kk: usize| kk as f64 / k as f64;
    let suggested_particles = suggested.map(|kk| (particles as f64 * ratio(kk).powi(3)).round() as u64);
    let suggested_wall_s = suggested.zip(cost).map(|(kk, (steps, rate))| {
        let p = particles as f64 * ratio(kk).powi(3);
        p * steps as f64 * ratio(kk).powi(2) / rate.max(1.0)
    });
    Advice {
        per_voxel: k,
        unresolved_flow_share: share,
        median_particles_across: median.map_or(0.0, |m| m.0),
        warn: share > MAX_UNRESOLVED_SHARE,
        suggested_per_voxel: suggested,
        suggested_particles,
        suggested_wall_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warns_on_thin_throats_that_carry_flow_and_finds_the_k_that_resolves_them() {
        // 60 % of the flow in throats 3 voxels wide (r = 2), 40 % in one voxel wide (r = 1).
        let throats = [(2.0, 0.6), (1.0, 0.4)];
        let a = advise(&throats, 2, 1000, Some((100, 1e6)));
        assert!(a.warn);
        assert!((a.unresolved_flow_share - 1.0).abs() < 1e-12, "both below 8 across at K = 2");
        assert_eq!(a.median_particles_across, 6.0);
        // K = 3: 9 across the wide ones, 3 across the thin: 40 % unresolved; K = 8 resolves all.
        assert_eq!(a.suggested_per_voxel, Some(8));
        assert_eq!(a.suggested_particles, Some(64_000));
        assert!((a.suggested_wall_s.unwrap() - 64_000.0 * 1600.0 / 1e6).abs() < 1e-9);
        let ok = advise(&[(5.0, 0.95), (1.0, 0.05)], 1, 10, None);
        assert!(!ok.warn && ok.suggested_per_voxel == Some(1) && ok.suggested_wall_s.is_none());
    }
}
