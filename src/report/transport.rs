//! The `poresph transport` report: the network's transport run turned into
//! [`Breakthrough`]s (the ADE's, the walk's, or both), one serialisable document (JSON), its
//! Markdown page and its terminal summary.

use crate::breakthrough::{
    Breakthrough, BreakthroughError, BreakthroughInput, DispersionRelation, Injection, LengthScale,
};
use crate::report::breakthrough::markdown_table;
use crate::report::network::ImageSummary;
use poresph_network::grid::Axis;
use poresph_network::transport::{Boundary, NetworkTransport, Scheme};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// What ℓ of the network's Péclet number is.
pub const NETWORK_LENGTH_SCALE: &str =
    "mean distance between the centroids of the kept pores joined by a throat (the network's throat spacing)";

/// How each conduit's diffusive conductance is made.
pub const DIFFUSIVE_CONDUCTANCE: &str =
    "D_m A/L per conduit in series (pore body, neck cone, throat, neck, pore body: the formation factor's conduits)";

/// The network and its flow.
#[derive(Clone, Debug, Serialize)]
pub struct TransportNetwork {
    /// Pores and throats of the whole network.
    pub pores: usize,
    /// Throats.
    pub throats: usize,
    /// Pores of the percolating clusters.
    pub kept_pores: usize,
    /// Of those, the pores the tracer reaches (at D_m = 0, not the dead ends).
    pub reached_pores: usize,
    /// Pore volume of the kept pores (m³).
    pub kept_volume_m3: f64,
    /// Conductance model of the flow.
    pub conductance: String,
    /// [`DIFFUSIVE_CONDUCTANCE`].
    pub diffusive_conductance: &'static str,
    /// Pressure drop applied (Pa).
    pub dp_pa: f64,
    /// Permeability along the axis (m²), independent of the drop.
    pub permeability_m2: f64,
}

/// How the ADE ran.
#[derive(Clone, Debug, Serialize)]
pub struct AdeSummary {
    /// Conduit scheme.
    pub scheme: Scheme,
    /// Δt of the implicit Euler steps through the front (s).
    pub time_step_s: f64,
    /// Largest Δt the tail's steps grew to (s).
    pub largest_time_step_s: f64,
    /// Steps taken.
    pub steps: usize,
    /// Whether the run ended by completion (else at the pore-volume limit).
    pub complete: bool,
    /// Smallest and largest pore C/C₀ over the run (bounded by 0 and 1 by construction).
    pub c_range: [f64; 2],
    /// Tracer the run left (see `AdeCurve::remaining`): a step's mean arrival is short by
    /// this fraction of V/Q.
    pub remaining: f64,
}

/// How the walk ran.
#[derive(Clone, Debug, Serialize)]
pub struct WalkSummary {
    /// Particles released.
    pub particles: usize,
    /// Seed of the random streams.
    pub seed: u64,
    /// Particles that reached the outlet.
    pub arrived: usize,
    /// Particles that left through the inlet face.
    pub lost_inlet: usize,
    /// Particles given up (jump limit, or a pore with no way out).
    pub unfinished: usize,
    /// Mean jumps per particle.
    pub mean_jumps: f64,
    /// Sampling band of its curve: max |F_N − F| ≤ this with 99 % probability
    /// (Dvoretzky–Kiefer–Wolfowitz, √(ln(2/0.01)/(2N))).
    pub curve_band_99: f64,
    /// Its breakthrough when it is not the document's top level.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub analysis: Option<Breakthrough>,
}

/// The walk against the ADE, when both ran.
#[derive(Clone, Debug, Serialize)]
pub struct Agreement {
    /// t̄_walk / t̄_ade − 1.
    pub mean_arrival: f64,
    /// σ²_walk / σ²_ade − 1.
    pub variance: f64,
    /// D_L,walk / D_L,ade − 1 (`null` when either is undefined).
    pub dispersion: Option<f64>,
    /// Largest |C_walk − C_ade| over the common time grid.
    pub curve_max_difference: f64,
}

/// The whole report. Its top level is the breakthrough of the first method run (the ADE,
/// or the walk alone), flattened: `peclet`, `mean_arrival_s`, `pore_volume_m3`,
/// `flow_rate_m3_s`, `dispersion_m2_s`, `breakthrough`, …
#[derive(Clone, Debug, Serialize)]
pub struct TransportReport {
    /// poresph version.
    pub version: String,
    /// Input image.
    pub image: ImageSummary,
    /// Flow axis.
    pub axis: Axis,
    /// Network and flow.
    pub network: TransportNetwork,
    /// Inlet face.
    pub inlet: Boundary,
    /// Outlet face.
    pub outlet: Boundary,
    /// `"ade"` or `"walk"`: whose breakthrough the top level is.
    pub method: &'static str,
    /// The top-level breakthrough.
    #[serde(flatten)]
    pub result: Breakthrough,
    /// The ADE's run, when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ade: Option<AdeSummary>,
    /// The walk's run, when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walk: Option<WalkSummary>,
    /// The walk against the ADE, when both ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub agreement: Option<Agreement>,
    /// Wall time per stage (s).
    pub timing_s: BTreeMap<String, f64>,
}

/// What the report needs besides the run.
pub struct TransportContext {
    /// Input image.
    pub image: ImageSummary,
    /// Flow axis.
    pub axis: Axis,
    /// Network pores and throats.
    pub network_size: (usize, usize),
    /// Flow conductance model name.
    pub conductance: String,
    /// Permeability along the axis (m²).
    pub permeability_m2: f64,
    /// Molecular diffusivity (m²/s).
    pub diffusivity_m2_s: f64,
    /// Injection.
    pub injection: Injection,
    /// Scheme and faces of the run.
    pub scheme: Scheme,
    /// Inlet face.
    pub inlet: Boundary,
    /// Outlet face.
    pub outlet: Boundary,
    /// Moment relation for D_L.
    pub relation: DispersionRelation,
    /// Seed of the walk.
    pub seed: u64,
    /// Stage timings so far (s).
    pub timing_s: BTreeMap<String, f64>,
}

/// The breakthrough of one network curve for (injection, D_m in m²/s, moment relation)
/// (`implicit_step_s` 0 for the walk).
pub fn network_breakthrough(
    run: &NetworkTransport,
    (injection, diffusivity_m2_s, relation): (Injection, f64, DispersionRelation),
    curve: Vec<[f64; 2]>,
    implicit_step_s: f64,
) -> Result<Breakthrough, BreakthroughError> {
    Breakthrough::analyse(BreakthroughInput {
        curve,
        injection,
        flow_rate_m3_s: run.flow_rate_m3_s,
        pore_volume_m3: run.reached_volume_m3,
        length_m: run.system.length_m,
        diffusivity_m2_s,
        length_scale: LengthScale { value_m: run.system.throat_spacing_m, definition: NETWORK_LENGTH_SCALE.into() },
        implicit_step_s,
        relation,
    })
}

impl TransportReport {
    /// The report of `run`.
    pub fn new(run: &NetworkTransport, ctx: TransportContext) -> Result<TransportReport, BreakthroughError> {
        let setup = (ctx.injection, ctx.diffusivity_m2_s, ctx.relation);
        let ade = match &run.ade {
            Some(a) => Some((a, network_breakthrough(run, setup, a.curve.clone(), a.time_step_s)?)),
            None => None,
        };
        let walk = match &run.walk {
            Some((w, curve)) => Some((w, network_breakthrough(run, setup, curve.clone(), 0.0)?)),
            None => None,
        };
        let agreement = match (&ade, &walk) {
            (Some((_, a)), Some((_, w))) => Some(Agreement {
                mean_arrival: w.mean_arrival_s / a.mean_arrival_s - 1.0,
                variance: w.variance_s2 / a.variance_s2 - 1.0,
                dispersion: a.dispersion_m2_s.zip(w.dispersion_m2_s).map(|(a, w)| w / a - 1.0),
                curve_max_difference: a
                    .breakthrough
                    .iter()
                    .zip(&w.breakthrough)
                    .map(|(x, y)| (x[1] - y[1]).abs())
                    .fold(0.0, f64::max),
            }),
            _ => None,
        };
        // The ADE's curve is the top level when it ran; the walk's is then kept in its summary.
        let (method, result, walk_analysis) = match (ade.as_ref(), walk.as_ref()) {
            (Some((_, a)), w) => ("ade", a.clone(), w.map(|w| w.1.clone())),
            (None, Some((_, w))) => ("walk", w.clone(), None),
            (None, None) => return Err(BreakthroughError::TooShort { samples: 0 }),
        };
        let mut timing_s = ctx.timing_s;
        for (k, v) in &run.timing_s {
            timing_s.insert(format!("transport_{k}"), *v);
        }
        Ok(TransportReport {
            version: env!("CARGO_PKG_VERSION").to_string(),
            image: ctx.image,
            axis: ctx.axis,
            network: TransportNetwork {
                pores: ctx.network_size.0,
                throats: ctx.network_size.1,
                kept_pores: run.system.pore_ids.len(),
                reached_pores: run.reached_pores,
                kept_volume_m3: run.kept_volume_m3,
                conductance: ctx.conductance,
                diffusive_conductance: DIFFUSIVE_CONDUCTANCE,
                dp_pa: run.system.dp_pa,
                permeability_m2: ctx.permeability_m2,
            },
            inlet: ctx.inlet,
            outlet: ctx.outlet,
            method,
            result,
            ade: ade.map(|(a, _)| AdeSummary {
                scheme: ctx.scheme,
                time_step_s: a.time_step_s,
                largest_time_step_s: a.largest_step_s,
                steps: a.steps,
                complete: a.complete,
                c_range: a.c_range,
                remaining: a.remaining,
            }),
            walk: walk.map(|(w, _)| WalkSummary {
                particles: w.particles,
                seed: ctx.seed,
                arrived: w.arrival_s.len(),
                lost_inlet: w.lost_inlet,
                unfinished: w.unfinished,
                mean_jumps: w.mean_jumps,
                curve_band_99: ((2.0f64 / 0.01).ln() / (2.0 * w.particles as f64)).sqrt(),
                analysis: walk_analysis,
            }),
            agreement,
            timing_s,
        })
    }

    /// The breakthroughs `(label, b)` of the report, top level first.
    pub fn curves(&self) -> Vec<(&'static str, &Breakthrough)> {
        let mut v = vec![(self.method, &self.result)];
        if let Some(b) = self.walk.as_ref().and_then(|w| w.analysis.as_ref()) {
            v.push(("walk", b));
        }
        v
    }

    /// Lines for the terminal.
    pub fn summary_text(&self) -> String {
        let mut s = String::new();
        let (im, n, r) = (&self.image, &self.network, &self.result);
        let _ = writeln!(
            s,
            "{}: {}x{}x{} voxels (z,y,x), voxel {:.4e} m, porosity {:.4}; transport along {}",
            im.path, im.dims[0], im.dims[1], im.dims[2], im.voxel_size_m, im.porosity, self.axis
        );
        let _ = writeln!(
            s,
            "network: {} pores ({} kept, {} reached by the tracer), pore volume reached {:.4e} m³ of {:.4e} m³ kept",
            n.pores, n.kept_pores, n.reached_pores, r.pore_volume_m3, n.kept_volume_m3
        );
        let _ = writeln!(
            s,
            "flow: dP = {:.4e} Pa, Q = {:.4e} m³/s, k = {:.4e} m², U = Q L/V = {:.4e} m/s, V/Q = {:.4e} s",
            n.dp_pa, r.flow_rate_m3_s, n.permeability_m2, r.velocity_m_s, r.expected_arrival_s
        );
        let _ = writeln!(
            s,
            "Pe = U l / D_m = {} with D_m = {:.4e} m²/s, l = {:.4e} m (throat spacing); {} injection",
            r.peclet.map_or_else(|| "infinite".to_string(), |p| format!("{p:.4}")),
            r.diffusivity_m2_s,
            r.length_scale.value_m,
            r.injection
        );
        for (label, b) in self.curves() {
            let how = match label {
                "ade" => self.ade.as_ref().map_or(String::new(), |a| {
                    format!(
                        "{} scheme, implicit Euler, dt = {:.3e} s, {} steps{}",
                        a.scheme.name(),
                        a.time_step_s,
                        a.steps,
                        if a.complete {
                            String::new()
                        } else {
                            format!(", stopped at the pore-volume limit with {:.1e} left", a.remaining)
                        }
                    )
                }),
                _ => self.walk.as_ref().map_or(String::new(), |w| {
                    format!("{} particles, {} arrived, {:.1} jumps each", w.particles, w.arrived, w.mean_jumps)
                }),
            };
            let _ = writeln!(
                s,
                "{label} ({how}): mean arrival {:.4e} s ({:+.3} % of V/Q), variance {:.4e} s², D_L = {} m²/s, D_L/D_m = {}, unrecovered {:.1e}",
                b.mean_arrival_s,
                100.0 * b.arrival_balance,
                b.variance_s2,
                b.dispersion_m2_s.map_or_else(|| "undefined".to_string(), |d| format!("{d:.4e}")),
                b.dispersion_over_diffusivity.map_or_else(|| "–".to_string(), |d| format!("{d:.4}")),
                b.unrecovered
            );
        }
        if let Some(a) = &self.agreement {
            let _ = writeln!(
                s,
                "walk vs ade: mean {:+.3} %, variance {:+.2} %, D_L {}, max curve difference {:.2e} (walk noise band {:.1e})",
                100.0 * a.mean_arrival,
                100.0 * a.variance,
                a.dispersion.map_or_else(|| "–".to_string(), |d| format!("{:+.2} %", 100.0 * d)),
                a.curve_max_difference,
                self.walk.as_ref().map_or(0.0, |w| w.curve_band_99)
            );
        }
        s
    }

    /// Markdown page; `plot` is the file name of the breakthrough PNG next to it.
    pub fn markdown(&self, plot: Option<&str>) -> String {
        let mut s = String::new();
        let (im, n) = (&self.image, &self.network);
        let _ = writeln!(s, "# Solute transport through the pore network: {}\n", im.path);
        let _ = writeln!(s, "| quantity | value |\n|---|---|");
        let _ = writeln!(s, "| dims (z, y, x) | {} × {} × {} voxels |", im.dims[0], im.dims[1], im.dims[2]);
        let _ = writeln!(s, "| voxel size | {:.4e} m |", im.voxel_size_m);
        let _ = writeln!(s, "| porosity | {:.4} |", im.porosity);
        let _ = writeln!(s, "| flow axis | {} |", self.axis);
        let _ = writeln!(s, "| pores: all / kept / reached | {} / {} / {} |", n.pores, n.kept_pores, n.reached_pores);
        let _ = writeln!(s, "| conductance model (flow) | `{}` |", n.conductance);
        let _ = writeln!(s, "| diffusive conductance | {} |", n.diffusive_conductance);
        let _ = writeln!(s, "| pressure drop | {:.4e} Pa |", n.dp_pa);
        let _ = writeln!(s, "| permeability | {:.4e} m² |", n.permeability_m2);
        let _ = writeln!(s, "| inlet / outlet faces | {:?} / {:?} |\n", self.inlet, self.outlet);
        let _ = writeln!(s, "## Breakthrough\n");
        s.push_str(&markdown_table(&self.curves()));
        if let Some(a) = &self.ade {
            let _ = writeln!(
                s,
                "\nADE: {} scheme, implicit Euler, Δt = {:.4e} s through the front, up to {:.4e} s in the tail, {} steps, {} ({:.1e} of the tracer left), pore C/C0 within [{:.3e}, {:.6}].",
                a.scheme.name(),
                a.time_step_s,
                a.largest_time_step_s,
                a.steps,
                if a.complete { "complete" } else { "stopped at the pore-volume limit" },
                a.remaining,
                a.c_range[0],
                a.c_range[1]
            );
        }
        if let Some(w) = &self.walk {
            let _ = writeln!(
                s,
                "\nWalk: {} particles (seed {}), {} arrived, {} lost at the inlet, {} unfinished, {:.1} jumps each; curve noise band (99 %) {:.2e}.",
                w.particles, w.seed, w.arrived, w.lost_inlet, w.unfinished, w.mean_jumps, w.curve_band_99
            );
        }
        if let Some(a) = &self.agreement {
            let _ = writeln!(
                s,
                "\nWalk against ADE: t̄ {:+.3} %, σ² {:+.2} %, D_L {}, largest curve difference {:.2e}.",
                100.0 * a.mean_arrival,
                100.0 * a.variance,
                a.dispersion.map_or_else(|| "–".to_string(), |d| format!("{:+.2} %", 100.0 * d)),
                a.curve_max_difference
            );
        }
        if let Some(p) = plot {
            let _ = writeln!(s, "\n![breakthrough]({p})\n");
        }
        let _ = writeln!(s, "\n## Timing\n\n| stage | wall time (s) |\n|---|---|");
        for (k, v) in &self.timing_s {
            let _ = writeln!(s, "| {k} | {v:.3} |");
        }
        s
    }
}
