//! One axis of a comparison: the network, then each requested direct model on the same image
//! and boundary conditions, the best reference ([`reference::best`]), every model's error
//! against it, and the caveats that hold for the axis (a reference not shown converged, a
//! direct model too coarse for the throats that carry the flow, [`crate::hybrid::advisor`]);
//! with a solute, the breakthrough of the network and SPH ([`super::solute`]).

use super::lbm_run::lbm_run;
use super::network_run::network_run;
use super::reference::{best, Candidate, ReferenceSource};
use super::solute::{solute_on_axis, SoluteCompareError, SoluteParams, SoluteProgress};
use super::sph_run::sph_run;
use super::Model;
use crate::hybrid::advisor::advise;
use crate::hybrid::{ImageRunError, ImageRunParams, Progress};
use crate::report::compare::{CompareAxis, ModelsOnAxis};
use poresph_lbm::{LbmError, LbmParams};
use poresph_network::conductance::ConductanceModel;
use poresph_network::direct_check::ConduitCheck;
use poresph_network::error::NetworkError;
use poresph_network::grid::{Axis, Grid};

/// What to run on each axis.
#[derive(Clone, Debug)]
pub struct ComparisonParams {
    /// The models, sorted, without repeats (the network is always solved: it is the other
    /// models' throat check and caveats; it is reported only when listed).
    pub models: Vec<Model>,
    /// The network's conduit model.
    pub conductance: ConductanceModel,
    /// SPH particles per voxel edge K, strictly increasing (three or more: extrapolation).
    pub sph_per_voxel: Vec<usize>,
    /// SPH settings (axis and K are set per run; its viscosity is the network's too).
    pub sph: ImageRunParams,
    /// Lattice nodes per voxel edge N, strictly increasing (three or more: extrapolation).
    pub refine: Vec<usize>,
    /// Lattice Boltzmann settings (τ, tolerance, step limit; the boundary is the comparison's).
    pub lbm: LbmParams,
    /// The solute's breakthrough through the network and (when SPH is among the models) SPH at
    /// its first K; `None`: no solute.
    pub solute: Option<SoluteParams>,
}

/// What a comparison reports as it runs.
pub enum ComparisonEvent<'a> {
    /// The network solve starts.
    Network,
    /// SPH at K particles per voxel edge.
    Sph {
        /// K.
        per_voxel: usize,
        /// The run's report.
        progress: Progress<'a>,
    },
    /// The solute's SPH run (its flow, then its stage).
    Solute {
        /// The run's report.
        progress: SoluteProgress<'a>,
    },
    /// A convergence check of the lattice Boltzmann solve on N nodes per voxel edge.
    Lbm {
        /// N.
        nodes_per_voxel: usize,
        /// Time steps done.
        step: usize,
        /// Current k (m²).
        m2: f64,
        /// Relative change of k since the previous check.
        change: f64,
    },
}

/// A direct model's conduit-by-conduit check of the network on one axis.
#[derive(Clone, Debug)]
pub struct ThroatTable {
    /// Flow axis.
    pub axis: Axis,
    /// The direct model.
    pub model: Model,
    /// Throats, then face contacts.
    pub conduits: Vec<ConduitCheck>,
    /// The direct model's k (m²).
    pub k_direct_m2: f64,
}

/// One axis compared.
#[derive(Clone, Debug)]
pub struct AxisComparison {
    /// The report entry.
    pub axis: CompareAxis,
    /// Caveats (the network's validity caveats first, then the axis's own).
    pub caveats: Vec<String>,
    /// Each direct model's throat table.
    pub tables: Vec<ThroatTable>,
}

/// Why an axis could not be compared.
#[derive(Debug, thiserror::Error)]
pub enum ComparisonError {
    /// The network's extraction or solve failed.
    #[error("network along {axis}")]
    Network {
        /// Flow axis.
        axis: Axis,
        /// What failed.
        #[source]
        source: NetworkError,
    },
    /// An SPH run failed.
    #[error("SPH along {axis}")]
    Sph {
        /// Flow axis.
        axis: Axis,
        /// What failed.
        #[source]
        source: ImageRunError,
    },
    /// The solute's breakthrough failed.
    #[error("solute along {axis}")]
    Solute {
        /// Flow axis.
        axis: Axis,
        /// What failed.
        #[source]
        source: SoluteCompareError,
    },
    /// The lattice Boltzmann solve failed.
    #[error("lattice Boltzmann along {axis}")]
    Lbm {
        /// Flow axis.
        axis: Axis,
        /// What failed.
        #[source]
        source: LbmError,
    },
}

/// Compares the models of `params` on `pore` (voxel edge `h`, m) along `axis`; `analytic` is
/// the sample's exact k (m²) and its formula, where it has one. A non-percolating axis is an
/// entry with its reason and no models.
pub fn compare_axis(
    pore: &Grid<bool>,
    h: f64,
    axis: Axis,
    params: &ComparisonParams,
    analytic: Option<&(f64, String)>,
    on_event: &mut (dyn FnMut(ComparisonEvent) + Send),
) -> Result<AxisComparison, ComparisonError> {
    let models = &params.models;
    on_event(ComparisonEvent::Network);
    let (net_result, network) = network_run(pore, h, axis, params.sph.viscosity, params.conductance.clone())
        .map_err(|source| ComparisonError::Network { axis, source })?;
    if !network.result.percolating {
        let reason = network.result.reason;
        let entry =
            CompareAxis { percolating: false, reason, reference: None, models: ModelsOnAxis::default(), solute: None };
        return Ok(AxisComparison { axis: entry, caveats: Vec::new(), tables: Vec::new() });
    }
    let mut caveats = poresph_network::validity::caveats(pore.fraction_true(), &network.network.throats.area);
    let mut tables = Vec::new();
    let mut on_axis = ModelsOnAxis::default();
    if models.contains(&Model::Network) {
        on_axis.network = Some(net_result);
    }
    if models.contains(&Model::Sph) {
        let (mut r, check) = sph_run(pore, h, axis, &params.sph_per_voxel, &params.sph, &mut |per_voxel, progress| {
            on_event(ComparisonEvent::Sph { per_voxel, progress })
        })
        .map_err(|source| ComparisonError::Sph { axis, source })?;
        if let Some(c) = &check {
            tables.push(ThroatTable { axis, model: Model::Sph, conduits: c.conduits.clone(), k_direct_m2: r.m2 });
        }
        r.throats = check;
        on_axis.sph = Some(r);
    }
    if models.contains(&Model::Lbm) {
        let (mut r, check, history) =
            lbm_run(pore, h, axis, &params.refine, &params.lbm, Some(&network), &mut |n, step, m2, change| {
                on_event(ComparisonEvent::Lbm { nodes_per_voxel: n, step, m2, change })
            })
            .map_err(|source| ComparisonError::Lbm { axis, source })?;
        if let Some(c) = &check {
            tables.push(ThroatTable { axis, model: Model::Lbm, conduits: c.conduits.clone(), k_direct_m2: r.m2 });
        }
        r.throats = check;
        r.history = history;
        on_axis.lbm = Some(r);
    }
    let reference = best(candidates(&on_axis, analytic));
    if let Some(r) = &reference {
        on_axis.present_mut().for_each(|m| m.score(r.m2));
        if matches!(r.source, ReferenceSource::LbmFinest | ReferenceSource::SphFinest) {
            caveats.push(format!(
                "{axis}: the reference is the finest direct solve, not shown converged; run three or more resolutions (--refine 1,2,3 or --sph-per-voxel 1,2,3) for an extrapolated reference"
            ));
        }
    }
    // Is the finest direct solve fine enough for the throats that carry the flow?
    let throats = network.flowing_conduits();
    for (m, n) in [(Model::Lbm, params.refine.last()), (Model::Sph, params.sph_per_voxel.last())] {
        let Some(&n) = n.filter(|_| models.contains(&m)) else { continue };
        let a = advise(&throats, n, 0, None);
        if a.warn {
            caveats.push(format!(
                "{axis}: {:.0} % of the network's flow runs through throats fewer than 8 {} across at {} = {n}; {m} is not resolved there{}",
                a.unresolved_flow_share * 100.0,
                if m == Model::Lbm { "lattice nodes" } else { "particles" },
                if m == Model::Lbm { "N" } else { "K" },
                a.suggested_per_voxel.map(|k| format!(" (resolution {k} would be)")).unwrap_or_default()
            ));
        }
    }
    let solute = match &params.solute {
        Some(sp) => {
            let sph = models
                .contains(&Model::Sph)
                .then(|| ImageRunParams { per_voxel: params.sph_per_voxel[0], ..params.sph.clone() });
            let mut progress = |p: SoluteProgress| on_event(ComparisonEvent::Solute { progress: p });
            Some(
                solute_on_axis(pore, (h, params.sph.viscosity), axis, &network, sph.as_ref(), sp, &mut progress)
                    .map_err(|source| ComparisonError::Solute { axis, source })?,
            )
        }
        None => None,
    };
    let entry = CompareAxis { percolating: true, reason: None, reference, models: on_axis, solute };
    Ok(AxisComparison { axis: entry, caveats, tables })
}

/// Reference candidates of one axis: the analytic value, and each direct model's extrapolated
/// and finest (converged) k.
fn candidates(models: &ModelsOnAxis, analytic: Option<&(f64, String)>) -> Vec<Candidate> {
    let mut c = Vec::new();
    if let Some((m2, formula)) = analytic {
        c.push(Candidate { m2: *m2, source: ReferenceSource::Analytic, detail: formula.clone(), uncertainty: None });
    }
    for (r, extrapolated, finest, name) in [
        (&models.lbm, ReferenceSource::LbmExtrapolated, ReferenceSource::LbmFinest, "N"),
        (&models.sph, ReferenceSource::SphExtrapolated, ReferenceSource::SphFinest, "K"),
    ] {
        let Some(r) = r else { continue };
        let list = r.levels.iter().map(|l| l.resolution.to_string()).collect::<Vec<_>>().join(", ");
        if let Some(e) = &r.extrapolated {
            c.push(Candidate {
                m2: e.m2,
                source: extrapolated,
                detail: format!("{name} = {list}, order {:.2}", e.order),
                uncertainty: Some(e.gci),
            });
        }
        if let Some(l) = r.levels.last().filter(|l| l.converged) {
            c.push(Candidate {
                m2: l.m2,
                source: finest,
                detail: format!("{name} = {}", l.resolution),
                uncertainty: None,
            });
        }
    }
    c
}
