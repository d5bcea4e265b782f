//! One call from a pore mask to a network, timing each stage:
//! labels → distance transform → watershed (its regions then split along the face-connected
//! components, [`face_split`](crate::face_split)) → extraction → the layer resistances, when
//! asked (the solid phase's distance map they need is computed beside the watershed's
//! one-thread flood).

use crate::conductance::{series_conductances, ConductanceModel};
use crate::distance_transform::distance_transform;
use crate::error::NetworkError;
use crate::extract::{add_layer_resistances, extract_with, Network, SectionWorkspaces, SolidDistance};
use crate::face_split::split_face_disconnected;
use crate::grid::Grid;
use crate::labeling::{label, Connectivity};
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
    // Only the count is kept: the watershed needs no labels (see its step 5), and a label
    // grid alive beside its filters would be the pipeline's largest buffer.
    let components = label(mask, Connectivity::TwentySix).count;
    timing_s.labels = lap();
    let dt = distance_transform(mask);
    timing_s.distance_transform = lap();
    let (regions, solid) =
        watershed_beside(mask, &dt, params, || (layers == LayerResistances::Add).then(|| SolidDistance::of(mask)));
    let regions = split_face_disconnected(regions, mask, &dt);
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
