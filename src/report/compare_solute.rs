//! The solute part of a `poresph compare` report (`axes.<axis>.solute`): the network's and
//! SPH's breakthrough at one Péclet number side by side (moments, D_L, run times), as text,
//! Markdown and one PNG of both curves against pore volumes.

use crate::breakthrough::Breakthrough;
use crate::report::breakthrough::{breakthrough_png, markdown_table, TimeAxis};
use crate::report::plots::PlotError;
use poresph_network::grid::Axis;
use poresph_sph::{Scatter, SteadyCriterion};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// One model's breakthrough in a comparison.
#[derive(Clone, Debug, Serialize)]
pub struct SoluteModel {
    /// Breakthrough, moments, D_L and Pe (flat: `peclet`, `mean_arrival_s`, `pore_volume_m3`,
    /// `flow_rate_m3_s`, `dispersion_m2_s`, `breakthrough`, …), in the model's own seconds.
    #[serde(flatten)]
    pub breakthrough: Breakthrough,
    /// Wall time of the model's solute run, its flow included for SPH (s).
    pub wall_s: f64,
    /// SPH: the flow run before the stage (`None` for the network).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flow: Option<SphFlowRun>,
}

/// How SPH's flow run before the solute stage ended.
#[derive(Clone, Debug, Serialize)]
pub struct SphFlowRun {
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub t_final_s: f64,
    /// Wall time of its time loop (s).
    pub wall_s: f64,
    /// Which steady test ended it (`None`: the step limit).
    pub steady_by: Option<SteadyCriterion>,
    /// The drift test's last look at ū: scatter, standard error, drift (fractions of ū).
    pub steady_scatter: Option<Scatter>,
    /// Steps of the solute stage after it.
    pub stage_steps: u64,
}

/// The solute on one axis (JSON `axes.<axis>.solute`).
#[derive(Clone, Debug, Serialize)]
pub struct SoluteOnAxis {
    /// Pe = U ℓ / D_m of both runs.
    pub peclet: f64,
    /// ℓ (m): the network's throat spacing.
    pub length_scale_m: f64,
    /// The network (exponential-scheme ADE, step injection, flux inlet).
    pub network: SoluteModel,
    /// SPH (a similar flow at its own Reynolds number and D_m = ū ℓ / Pe), when run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sph: Option<SoluteModel>,
}

impl SoluteOnAxis {
    /// (label, breakthrough) of the models present.
    pub fn curves(&self) -> Vec<(&'static str, &Breakthrough)> {
        let mut c = vec![("network", &self.network.breakthrough)];
        if let Some(s) = &self.sph {
            c.push(("SPH", &s.breakthrough));
        }
        c
    }

    fn models(&self) -> Vec<(&'static str, &SoluteModel)> {
        std::iter::once(("network", &self.network)).chain(self.sph.as_ref().map(|s| ("SPH", s))).collect()
    }

    /// The text summary's lines for `axis`.
    pub fn summary_text(&self, axis: Axis) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "solute along {axis}: Pe = {:.4} (ℓ = {:.4e} m, throat spacing)",
            self.peclet, self.length_scale_m
        );
        for (label, m) in self.models() {
            let b = &m.breakthrough;
            let _ = writeln!(
                s,
                "  {label:<8} t̄ = {:.4e} s = {:.4} V/Q ({:+.3} %), σ²/(V/Q)² = {:.4e}, D_L/D_m = {}, D_m = {:.3e} m²/s, {:.2} s",
                b.mean_arrival_s,
                b.mean_arrival_s / b.expected_arrival_s,
                100.0 * b.arrival_balance,
                b.variance_s2 / b.expected_arrival_s.powi(2),
                b.dispersion_over_diffusivity.map_or_else(|| "–".into(), |d| format!("{d:.4}")),
                b.diffusivity_m2_s,
                m.wall_s
            );
            if let Some(f) = &m.flow {
                let ended =
                    f.steady_by.map_or_else(|| "not steady: step limit reached".into(), |c| format!("steady: {c}"));
                let scatter = f.steady_scatter.map_or_else(String::new, |c| {
                    format!(
                        ", ū scatter {:.2} %, its mean ±{:.2} %, drift {:+.2} %",
                        100.0 * c.sample_scatter,
                        100.0 * c.mean_standard_error,
                        100.0 * c.drift
                    )
                });
                let _ = writeln!(
                    s,
                    "           flow run {} steps ({ended}{scatter}, {:.1} s), then {} stage steps",
                    f.steps, f.wall_s, f.stage_steps
                );
            }
        }
        s
    }

    /// The Markdown section for `axis`, with `plot` (a PNG file name next to the page).
    pub fn markdown(&self, axis: Axis, plot: Option<&str>) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "\n## Solute breakthrough along {axis}, Pe = {:.4}\n", self.peclet);
        let _ = writeln!(
            s,
            "Both models at the same Pe = U ℓ / D_m (ℓ = {:.4e} m); SPH is a similar flow at its own speed and D_m, so compare the dimensionless rows.\n",
            self.length_scale_m
        );
        s.push_str(&markdown_table(&self.curves()));
        let _ = writeln!(s, "\n| model | σ² / (V/Q)² | wall time (s) |\n|---|---|---|");
        for (label, m) in self.models() {
            let b = &m.breakthrough;
            let _ = writeln!(s, "| {label} | {:.4e} | {:.2} |", b.variance_s2 / b.expected_arrival_s.powi(2), m.wall_s);
        }
        if let Some(p) = plot {
            let _ = writeln!(s, "\n![breakthrough against pore volumes, {axis}]({p})");
        }
        s
    }

    /// Both curves against pore volumes on one PNG.
    pub fn png(&self, axis: Axis, path: &Path) -> Result<(), PlotError> {
        let title = format!("Breakthrough at the {axis}+ face, Pe = {:.3}", self.peclet);
        breakthrough_png(path, &title, &self.curves(), TimeAxis::PoreVolumes)
    }
}
