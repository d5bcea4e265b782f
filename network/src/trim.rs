//! Per-axis trimming: keep only the clusters of the pore graph that connect the inlet face to
//! the outlet face. Clusters touching neither face are *isolated*, those touching one face only
//! are *blind* (dead-end clusters); both carry no net flow and would make the system singular.

use crate::extract::{Face, Network};
use crate::grid::Axis;
use petgraph::unionfind::UnionFind;
use serde::Serialize;

/// What trimming removed along one axis.
#[derive(Clone, Debug, Serialize)]
pub struct TrimReport {
    /// Graph clusters (connected components of pores and throats) in the whole network.
    pub clusters: usize,
    /// Clusters that connect inlet to outlet.
    pub percolating_clusters: usize,
    /// Pores kept.
    pub pores_kept: usize,
    /// Pores removed in clusters touching neither face.
    pub isolated_pores: usize,
    /// Pores removed in clusters touching only one of the two faces.
    pub blind_pores: usize,
    /// Throats removed.
    pub throats_removed: usize,
    /// Fraction of the pore volume removed.
    pub volume_fraction_removed: f64,
}

/// Pores kept (`keep[p]`) and the report for flow along `axis`.
pub fn trim(net: &Network, axis: Axis) -> (Vec<bool>, TrimReport) {
    let n = net.pores.len();
    let mut uf = UnionFind::<u32>::new(n);
    for c in &net.throats.conns {
        uf.union(c[0], c[1]);
    }
    let labels = uf.into_labeling();
    let lo = Face { axis, high: false }.bit();
    let hi = Face { axis, high: true }.bit();
    // Per cluster root: touches inlet, touches outlet.
    let mut touch = vec![(false, false); n];
    let mut is_root = vec![false; n];
    for p in 0..n {
        let r = labels[p] as usize;
        is_root[r] = true;
        touch[r].0 |= net.pores.faces[p] & lo != 0;
        touch[r].1 |= net.pores.faces[p] & hi != 0;
    }
    let keep: Vec<bool> = (0..n).map(|p| touch[labels[p] as usize] == (true, true)).collect();
    let clusters = is_root.iter().filter(|&&b| b).count();
    let percolating_clusters = (0..n).filter(|&r| is_root[r] && touch[r] == (true, true)).count();
    let (mut isolated, mut blind, mut removed_vol, mut total_vol) = (0, 0, 0.0, 0.0);
    for p in 0..n {
        total_vol += net.pores.volume[p];
        if keep[p] {
            continue;
        }
        removed_vol += net.pores.volume[p];
        match touch[labels[p] as usize] {
            (false, false) => isolated += 1,
            _ => blind += 1,
        }
    }
    let throats_removed = net.throats.conns.iter().filter(|c| !keep[c[0] as usize]).count();
    let report = TrimReport {
        clusters,
        percolating_clusters,
        pores_kept: keep.iter().filter(|&&k| k).count(),
        isolated_pores: isolated,
        blind_pores: blind,
        throats_removed,
        volume_fraction_removed: if total_vol > 0.0 { removed_vol / total_vol } else { 0.0 },
    };
    (keep, report)
}
