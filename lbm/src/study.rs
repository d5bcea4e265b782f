//! A refinement study: the permeability of one image on several lattices, N lattice nodes per
//! voxel edge each (the same staircase solved N times finer, [`Grid::refined`]), and what the
//! levels give together: the observed order, the extrapolated k and the finest level's grid
//! convergence index ([`convergence::richardson`]). Where throats are one or two voxels wide
//! the solve on one node per voxel is not converged (on a Ketton crop it is +51 % above its
//! limit); this is how to tell.
//!
//! Each level runs [`permeability`] with the caller's parameters, the buffer kept at its
//! length in voxels (N × [`LbmParams::buffer`] lattice layers) and the flow field, when asked
//! for, kept for the finest level only. k of every level is given in voxel² of the image
//! (the lattice's k over N²), so the levels compare directly.

use crate::convergence::{self, Extrapolation, NotAsymptotic};
use crate::error::LbmError;
use crate::solver::{permeability, LbmParams, LbmResult, Progress};
use poresph_network::grid::{Axis, Grid};
use std::time::Instant;

/// One level of a study.
#[derive(Clone, Debug)]
pub struct Level {
    /// Lattice nodes per voxel edge, N.
    pub nodes_per_voxel: usize,
    /// Permeability in voxel² of the image: the lattice's k over N².
    pub k_voxel2: f64,
    /// The solve on the refined lattice (its `k_voxel2` is in lattice units).
    pub result: LbmResult,
    /// Wall time of the solve, lattice set-up included (s).
    pub time_s: f64,
}

/// The levels of one axis, coarsest first, and their extrapolation.
#[derive(Clone, Debug)]
pub struct AxisStudy {
    /// Flow axis.
    pub axis: Axis,
    /// Every level, N increasing.
    pub levels: Vec<Level>,
    /// From the three finest levels, or why there is none.
    pub extrapolation: Result<Extrapolation, StudyGap>,
}

/// Why the levels of a study give no extrapolation.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StudyGap {
    /// A level found no path from face to face (k = 0).
    #[error("no percolating path")]
    NotPercolating,
    /// A level met no convergence rule before its step limit.
    #[error("the solve on {nodes_per_voxel} nodes per voxel edge did not converge")]
    NotConverged {
        /// N of the first such level.
        nodes_per_voxel: usize,
    },
    /// The levels are not in the asymptotic range (or fewer than three).
    #[error(transparent)]
    NotAsymptotic(#[from] NotAsymptotic),
}

/// What a study reports as it runs.
#[derive(Clone, Copy, Debug)]
pub enum StudyEvent<'a> {
    /// A solve starts (the lattice is being built).
    Start {
        /// Flow axis.
        axis: Axis,
        /// N of the level.
        nodes_per_voxel: usize,
    },
    /// A convergence check of the running solve (`progress.k_voxel2` in lattice units).
    Check {
        /// Flow axis.
        axis: Axis,
        /// N of the level.
        nodes_per_voxel: usize,
        /// The solver's report.
        progress: Progress,
    },
    /// A solve finished.
    Done {
        /// Flow axis.
        axis: Axis,
        /// The level it gave.
        level: &'a Level,
    },
}

/// The extrapolation of levels `(N, k, converged)`, N strictly increasing, k in any one unit:
/// refused when a level has k ≤ 0 or did not converge, else [`convergence::richardson`].
pub fn extrapolate(levels: &[(usize, f64, bool)]) -> Result<Extrapolation, StudyGap> {
    if levels.iter().any(|&(_, k, _)| k <= 0.0) {
        return Err(StudyGap::NotPercolating);
    }
    if let Some(&(n, _, _)) = levels.iter().find(|l| !l.2) {
        return Err(StudyGap::NotConverged { nodes_per_voxel: n });
    }
    let points: Vec<(usize, f64)> = levels.iter().map(|&(n, k, _)| (n, k)).collect();
    Ok(convergence::richardson(&points)?)
}

/// The parameters of the level on `n` nodes per voxel edge of a study whose finest level is
/// `finest`: the buffer `n` times as many lattice layers (the same length in voxels), the flow
/// field asked for on the finest level only.
pub fn level_params(params: &LbmParams, n: usize, finest: usize) -> LbmParams {
    LbmParams { buffer: params.buffer * n, field: params.field && n == finest, ..params.clone() }
}

/// Solves `mask` along each of `axes` on each of `levels` (N strictly increasing, 1 ≤ N ≤ 8),
/// coarsest level first; each refined lattice is built once for all axes. `on_event` sees every
/// start, convergence check and finished solve. One level gives a study without an
/// extrapolation ([`NotAsymptotic::TooFewLevels`]).
pub fn refinement_study(
    mask: &Grid<bool>,
    axes: &[Axis],
    levels: &[usize],
    params: &LbmParams,
    on_event: &mut dyn FnMut(StudyEvent),
) -> Result<Vec<AxisStudy>, LbmError> {
    if levels.is_empty() || levels.iter().any(|&n| !(1..=8).contains(&n)) || levels.windows(2).any(|w| w[1] <= w[0]) {
        return Err(LbmError::InvalidRefinement { levels: levels.to_vec() });
    }
    let finest = *levels.last().expect("levels checked non-empty");
    let mut studies: Vec<AxisStudy> = axes
        .iter()
        .map(|&axis| AxisStudy { axis, levels: Vec::new(), extrapolation: Err(NotAsymptotic::TooFewLevels.into()) })
        .collect();
    for &n in levels {
        let refined = match n {
            1 => None,
            _ => Some(mask.refined(n).ok_or(LbmError::RefinedTooLarge { nodes_per_voxel: n, dims: mask.dims() })?),
        };
        let lattice = refined.as_ref().unwrap_or(mask);
        let level_params = level_params(params, n, finest);
        for study in studies.iter_mut() {
            let axis = study.axis;
            on_event(StudyEvent::Start { axis, nodes_per_voxel: n });
            let t = Instant::now();
            let result = permeability(lattice, axis, &level_params, &mut |progress| {
                on_event(StudyEvent::Check { axis, nodes_per_voxel: n, progress })
            })?;
            let level = Level {
                nodes_per_voxel: n,
                k_voxel2: result.k_voxel2 / (n * n) as f64,
                result,
                time_s: t.elapsed().as_secs_f64(),
            };
            on_event(StudyEvent::Done { axis, level: &level });
            study.levels.push(level);
        }
    }
    for study in studies.iter_mut() {
        let points: Vec<(usize, f64, bool)> =
            study.levels.iter().map(|l| (l.nodes_per_voxel, l.k_voxel2, l.result.converged)).collect();
        study.extrapolation = extrapolate(&points);
    }
    Ok(studies)
}

#[cfg(test)]
mod tests {
    use super::*;
    use poresph_network::grid::Dims;

    /// A periodic square duct 2 voxels wide: k on two nodes per voxel edge is the lattice's k
    /// over 4 and lies below the one-node k (the node average overestimates a channel few
    /// nodes wide, `lbm_cli.rs` measures the whole study); two levels give no extrapolation.
    #[test]
    fn levels_are_in_image_voxels_and_two_give_no_extrapolation() {
        let d = Dims::new(4, 4, 4).unwrap();
        let mask = Grid::from_fn(d, |z, y, _| (1..3).contains(&z) && (1..3).contains(&y));
        let params = LbmParams { buffer: 0, ..LbmParams::default() };
        let mut done = 0;
        let studies = refinement_study(&mask, &[Axis::X], &[1, 2], &params, &mut |e| {
            done += matches!(e, StudyEvent::Done { .. }) as usize;
        })
        .unwrap();
        let s = &studies[0];
        assert_eq!(done, 2);
        let [one, two] = [&s.levels[0], &s.levels[1]];
        assert_eq!(two.k_voxel2, two.result.k_voxel2 / 4.0);
        assert!(two.k_voxel2 < one.k_voxel2 && two.k_voxel2 > 0.9 * one.k_voxel2, "{} {}", one.k_voxel2, two.k_voxel2);
        assert_eq!(s.extrapolation, Err(StudyGap::NotAsymptotic(NotAsymptotic::TooFewLevels)));
    }

    #[test]
    fn bad_levels_and_gaps_are_said() {
        let d = Dims::new(4, 4, 4).unwrap();
        let mask = Grid::from_fn(d, |z, y, _| (1..3).contains(&z) && (1..3).contains(&y));
        for levels in [vec![], vec![2, 1], vec![0, 1], vec![1, 9]] {
            let err = refinement_study(&mask, &[Axis::X], &levels, &LbmParams::default(), &mut |_| ()).unwrap_err();
            assert!(matches!(err, LbmError::InvalidRefinement { .. }), "{levels:?}: {err}");
        }
        assert_eq!(extrapolate(&[(1, 0.0, true), (2, 1.0, true), (3, 1.0, true)]), Err(StudyGap::NotPercolating));
        assert_eq!(
            extrapolate(&[(1, 3.0, true), (2, 2.0, false), (3, 1.5, true)]),
            Err(StudyGap::NotConverged { nodes_per_voxel: 2 })
        );
        assert_eq!(extrapolate(&[(1, 3.0, true)]), Err(StudyGap::NotAsymptotic(NotAsymptotic::TooFewLevels)));
    }
}
