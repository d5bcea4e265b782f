//! One call from a pore mask to a network, timing each stage:
//! labels → distance transform → watershed (its regions then split along the face-connected
//! components, [`face_split`](crate::face_split)) → extraction → the layer resistances, when
//! asked. Beside the watershed's one-thread flood run the parts of later stages that need the
//! mask only: the face-connected components of the split and the solid phase's distance map
//! the layer resistances need.

use crate::conductance::{series_conductances, ConductanceModel};
use crate::distance_transform::distance_transform;
use crate::error::NetworkError;
use crate::extract::{add_layer_resistances, extract_with, Network, SectionWorkspaces, SolidDistance};
use crate::face_split::split_face_disconnected;
use crate::grid::Grid;
use crate::labeling::{label_runs, Connectivity};
use crate::watershed::{watershed_beside, Regions, WatershedParams};
use serde::Serialize;
use std::time::Instant;

/// Whether the pipeline fills the network's layer resistances ([`add_layer_resistances`]),
/// which the layer conductance models need ([`ConductanceModel::needs_layer_resistances`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayerResistances {
    /// Leave them empty.
    Skip,
    /// Fill them (the stage `layer_resistances`).
    Add,
}

impl LayerResistances {
    /// What `model` needs: [`LayerResistances::Add`] for the layer models.
    pub fn needed_by(model: &ConductanceModel) -> Self {
        if model.needs_layer_resistances() {
            LayerResistances::Add
        } else {
            LayerResistances::Skip
        }
    }
}

/// Wall time of each stage of [`extract_network`] (s), in pipeline order. Serialised with
/// the stage names as keys.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageTimings {
    /// 26-connected labeling of the pore phase.
    pub labels: f64,
    /// Euclidean distance transform.
    pub distance_transform: f64,
    /// Watershed and face split.
    pub watershed: f64,
    /// Pores, throats and face contacts with their sections.
    pub extract: f64,
    /// The layer-resistance stage, when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layer_resistances: Option<f64>,
}

impl<'a> IntoIterator for &'a StageTimings {
    type Item = (&'static str, &'a f64);
    type IntoIter = std::vec::IntoIter<(&'static str, &'a f64)>;

    /// The stages that ran as `(name, seconds)`, in pipeline order.
    fn into_iter(self) -> Self::IntoIter {
        let mut v = vec![
            ("labels", &self.labels),
            ("distance_transform", &self.distance_transform),
            ("watershed", &self.watershed),
            ("extract", &self.extract),
        ];
        v.extend(self.layer_resistances.as_ref().map(|t| ("layer_resistances", t)));
        v.into_iter()
    }
}

/// The network of a pore mask with what the stages saw.
#[derive(Clone, Debug)]
pub struct Extraction {
    /// The pore network.
    pub network: Network,
    /// 26-connected pore components of the image.
    pub components: u32,
    /// Wall time per stage.
    pub timing_s: StageTimings,
}

/// Extracts the network of `mask` (`true` = pore), with its layer resistances if `layers`
/// says so. Err if the image has no pore voxel.
pub fn extract_network(
    mask: &Grid<bool>,
    params: &WatershedParams,
    layers: LayerResistances,
) -> Result<Extraction, NetworkError> {
    extract_network_and_regions(mask, params, layers).map(|(extraction, _)| extraction)
}

/// [`extract_network`], also returning the watershed regions (pore `p` is region `p + 1`),
/// for checks that map voxels to pores.
pub fn extract_network_and_regions(
    mask: &Grid<bool>,
    params: &WatershedParams,
    layers: LayerResistances,
) -> Result<(Extraction, Regions), NetworkError> {
    if mask.count_true() == 0 {
        return Err(NetworkError::AllSolid);
    }
    let mut timing_s = StageTimings::default();
    let mut t = Instant::now();
    let mut lap = || {
        let s = t.elapsed().as_secs_f64();
        t = Instant::now();
        s
    };
    // Only the count is kept, from the runs: the watershed needs no labels (see its step 5),
    // and a label grid would be written only to be dropped.
    let components = label_runs(mask, Connectivity::TwentySix).count;
    timing_s.labels = lap();
    let dt = distance_transform(mask);
    timing_s.distance_transform = lap();
    let (regions, (faces, solid)) = watershed_beside(mask, &dt, params, || {
        let faces = label_runs(mask, Connectivity::Six);
        (faces, (layers == LayerResistances::Add).then(|| SolidDistance::of(mask)))
    });
    let regions = split_face_disconnected(regions, &faces, &dt);
    drop(faces);
    timing_s.watershed = lap();
    // One set of section-solve workspaces for the extraction and the layer stage: their
    // sections repeat each other's leaf problems.
    let ws = SectionWorkspaces::new();
    let mut network = extract_with(mask, &dt, &regions, &ws);
    timing_s.extract = lap();
    if let Some(solid) = solid {
        drop(dt);
        let series = series_conductances(&network);
        add_layer_resistances(&mut network, mask, &regions, &solid, &series, &ws);
        timing_s.layer_resistances = Some(lap());
    }
    Ok((Extraction { network, components, timing_s }, regions))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Dims;

    #[test]
    fn the_network_does_not_depend_on_the_thread_count() {
        // Overlapping pseudo-random spheres in a non-cubic box: several pores, throats and face
        // contacts, so that the work beside the flood (the face-connected components, the solid
        // distance map) and the parallel stages all run; one thread against two and three.
        let d = Dims::new(26, 30, 34).unwrap();
        let mut state = 2024u64;
        let mut rnd = |n: usize| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 33) as usize) % n
        };
        let spheres: Vec<[f64; 4]> =
            (0..30).map(|_| [rnd(26) as f64, rnd(30) as f64, rnd(34) as f64, 2.5 + rnd(30) as f64 / 10.0]).collect();
        let mask = Grid::from_fn(d, |z, y, x| {
            spheres.iter().any(|s| {
                (z as f64 - s[0]).powi(2) + (y as f64 - s[1]).powi(2) + (x as f64 - s[2]).powi(2) < s[3] * s[3]
            })
        });
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let (e, regions) = pool
                .install(|| extract_network_and_regions(&mask, &WatershedParams::default(), LayerResistances::Add))
                .unwrap();
            (format!("{:?} {:?}", e.network, e.components), regions.grid.as_slice().to_vec())
        };
        let one = run(1);
        assert!(one.0.len() > 1000 && one.1.iter().any(|&r| r > 3), "a network of several pores");
        for threads in [2, 3] {
            let other = run(threads);
            assert!(one.0 == other.0, "the network at {threads} threads differs from one thread's");
            assert_eq!(one.1, other.1, "regions at {threads} threads");
        }
    }
}
