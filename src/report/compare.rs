//! The report of `poresph compare`: any subset of the pore network, SPH and the lattice
//! Boltzmann solve on one image and one set of boundary conditions, per axis — k, wall and CPU
//! time, size and steps of every resolution, each model's convergence in its resolution, the
//! error of each against the best reference available, and the throat-by-throat check of the
//! network by each direct model — as JSON, text and Markdown with PNG plots and CSV tables.

use super::extrapolated::Extrapolated;
use crate::comparison::reference::Reference;
use crate::comparison::Model;
use crate::hybrid::scene::Boundary;
use crate::hybrid::throat_check::ThroatCheck;
use crate::report::plots::{log_log_png, ratio_log_log_png, Series};
use poresph_lbm::study::extrapolate;
use poresph_network::direct_check::{Conduit, ConduitCheck, SizeClass};
use poresph_network::error::NoFlowPath;
use poresph_network::grid::Axis;
use poresph_network::permeability::millidarcy;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// What a model's size counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SizeUnit {
    /// Network pores.
    Pores,
    /// Fluid and wall particles.
    Particles,
    /// Fluid lattice nodes.
    FluidNodes,
}

impl std::fmt::Display for SizeUnit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SizeUnit::Pores => "pores",
            SizeUnit::Particles => "particles",
            SizeUnit::FluidNodes => "fluid nodes",
        })
    }
}

/// One resolution of one model.
#[derive(Clone, Debug, Serialize)]
pub struct Level {
    /// Particles per voxel edge (SPH), lattice nodes per voxel edge (lattice Boltzmann), 1 for
    /// the network.
    pub resolution: usize,
    /// k (m²).
    pub m2: f64,
    /// k (mD).
    #[serde(rename = "mD")]
    pub md: f64,
    /// Wall time (s).
    pub wall_s: f64,
    /// Process CPU time (s), where the platform reports it.
    pub cpu_s: Option<f64>,
    /// Pores, particles or fluid nodes ([`ModelResult::size_unit`]).
    pub size: u64,
    /// Time steps (0 for the network).
    pub steps: u64,
    /// Whether the run met its convergence (steady-state) rule.
    pub converged: bool,
    /// k / k_reference − 1.
    pub error: Option<f64>,
}

impl Level {
    /// A level before its error is known.
    pub fn new(
        resolution: usize,
        m2: f64,
        wall_s: f64,
        cpu_s: Option<f64>,
        size: u64,
        steps: u64,
        converged: bool,
    ) -> Self {
        Level { resolution, m2, md: millidarcy(m2), wall_s, cpu_s, size, steps, converged, error: None }
    }
}

/// One model on one axis.
#[derive(Clone, Debug, Serialize)]
pub struct ModelResult {
    /// The finest level's k (m²).
    pub m2: f64,
    /// The finest level's k (mD).
    #[serde(rename = "mD")]
    pub md: f64,
    /// Wall time of all levels (s).
    pub wall_s: f64,
    /// CPU time of all levels (s).
    pub cpu_s: Option<f64>,
    /// The finest level's error against the reference.
    pub error: Option<f64>,
    /// What `levels[].size` counts.
    pub size_unit: SizeUnit,
    /// Every resolution run, coarsest first.
    pub levels: Vec<Level>,
    /// The extrapolation in resolution, from three or more levels.
    pub extrapolated: Option<Extrapolated>,
    /// Why there is none, with three or more levels.
    pub why_not: Option<String>,
    /// The direct model's check of the network, throat by throat (finest level).
    pub throats: Option<ThroatCheck>,
    /// The lattice Boltzmann solve's k at every convergence check of its finest level.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub history: Vec<HistoryPoint>,
}

/// The direct solve's estimate at one convergence check.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct HistoryPoint {
    /// Wall time since the level's solve began (s).
    pub time_s: f64,
    /// Time steps done.
    pub steps: usize,
    /// k estimate (m²).
    pub m2: f64,
}

impl ModelResult {
    /// The result of `levels` (coarsest first, at least one).
    pub fn from_levels(size_unit: SizeUnit, levels: Vec<Level>) -> Self {
        let last = levels.last().expect("a model result has a level");
        let cpu: Option<f64> = levels.iter().map(|l| l.cpu_s).sum();
        let (mut extrapolated, mut why_not) = (None, None);
        if levels.len() >= 3 {
            let points: Vec<(usize, f64, bool)> = levels.iter().map(|l| (l.resolution, l.m2, l.converged)).collect();
            match extrapolate(&points) {
                Ok(e) => extrapolated = Some(Extrapolated::from(&e)),
                Err(gap) => why_not = Some(gap.to_string()),
            }
        }
        ModelResult {
            m2: last.m2,
            md: last.md,
            wall_s: levels.iter().map(|l| l.wall_s).sum(),
            cpu_s: cpu,
            error: None,
            size_unit,
            levels,
            extrapolated,
            why_not,
            throats: None,
            history: Vec::new(),
        }
    }

    /// Sets every level's error and the model's against `reference` (m²).
    pub fn score(&mut self, reference: f64) {
        for l in &mut self.levels {
            l.error = Some(l.m2 / reference - 1.0);
        }
        self.error = Some(self.m2 / reference - 1.0);
    }
}

/// The models run on one axis (JSON `models.network`, `models.sph`, `models.lbm`).
#[derive(Clone, Debug, Default, Serialize)]
pub struct ModelsOnAxis {
    /// The pore network.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub network: Option<ModelResult>,
    /// SPH.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sph: Option<ModelResult>,
    /// The lattice Boltzmann solve.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lbm: Option<ModelResult>,
}

impl ModelsOnAxis {
    /// (model, result) of the models present, in the order network, SPH, lattice Boltzmann.
    pub fn present(&self) -> Vec<(Model, &ModelResult)> {
        [(Model::Network, &self.network), (Model::Sph, &self.sph), (Model::Lbm, &self.lbm)]
            .into_iter()
            .filter_map(|(m, r)| r.as_ref().map(|r| (m, r)))
            .collect()
    }

    /// Mutable access to the present models.
    pub fn present_mut(&mut self) -> impl Iterator<Item = &mut ModelResult> {
        [&mut self.network, &mut self.sph, &mut self.lbm].into_iter().flatten()
    }
}

/// One axis.
#[derive(Clone, Debug, Serialize)]
pub struct CompareAxis {
    /// Whether a pore path joins the two faces (the network's, face-connected).
    pub percolating: bool,
    /// Why not, when not.
    pub reason: Option<NoFlowPath>,
    /// The best reference available.
    pub reference: Option<Reference>,
    /// The models run.
    pub models: ModelsOnAxis,
    /// The solute's breakthrough (`--solute`), when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solute: Option<crate::report::compare_solute::SoluteOnAxis>,
}

/// The image compared.
#[derive(Clone, Debug, Serialize)]
pub struct CompareImage {
    /// Input file.
    pub path: String,
    /// The crop, Z0:Z1,Y0:Y1,X0:X1, when one was taken.
    pub crop: Option<String>,
    /// Where the crop came from: `flag` (`--crop`) or `sidecar` (the sample's `default_crop`).
    pub crop_from: Option<crate::hybrid::crop::CropSource>,
    /// `[nz, ny, nx]` of what was compared.
    pub dims: [usize; 3],
    /// Voxel edge (m).
    pub voxel_size_m: f64,
    /// Pore fraction.
    pub porosity: f64,
}

/// The whole `poresph compare` report.
#[derive(Clone, Debug, Serialize)]
pub struct CompareReport {
    /// poresph version.
    pub version: String,
    /// Input image.
    pub image: CompareImage,
    /// Boundary conditions of every model.
    pub boundary: Boundary,
    /// The models compared.
    pub models: Vec<Model>,
    /// Per requested axis.
    pub axes: BTreeMap<Axis, CompareAxis>,
    /// Warnings a reader needs with the numbers (an unconverged reference, unresolved throats).
    pub caveats: Vec<String>,
}

fn percent(e: Option<f64>) -> String {
    e.map_or_else(|| "n/a".into(), |e| format!("{:+.1} %", 100.0 * e))
}

fn class_label(c: &SizeClass) -> String {
    if c.size_ratio == [0.0, 1.0] {
        "all".into()
    } else {
        format!("{:.1}–{:.1}", c.size_ratio[0], c.size_ratio[1])
    }
}

fn model_label(m: Model) -> &'static str {
    match m {
        Model::Network => "pore network",
        Model::Sph => "SPH",
        Model::Lbm => "lattice Boltzmann",
    }
}

fn resolution_label(m: Model, n: usize) -> String {
    match m {
        Model::Network => "pore network".into(),
        Model::Sph => format!("SPH, K = {n}"),
        Model::Lbm => format!("lattice Boltzmann, N = {n}"),
    }
}

impl CompareReport {
    /// Human-readable summary, units on every number.
    pub fn summary_text(&self) -> String {
        let mut s = String::new();
        let im = &self.image;
        let crop = match (&im.crop, im.crop_from) {
            (Some(c), Some(crate::hybrid::crop::CropSource::Sidecar)) => {
                format!(" (crop {c}: the sample's default_crop; --crop or --whole to change it)")
            }
            (Some(c), _) => format!(" (crop {c})"),
            (None, _) => String::new(),
        };
        let _ = writeln!(
            s,
            "{}{crop}: {}x{}x{} voxels (z,y,x), voxel {:.4e} m, porosity {:.4}",
            im.path, im.dims[0], im.dims[1], im.dims[2], im.voxel_size_m, im.porosity
        );
        let _ = writeln!(s, "boundary: flow axis {}; lateral {}", self.boundary.flow_axis, self.boundary.lateral);
        for (axis, a) in &self.axes {
            if !a.percolating {
                let _ = writeln!(
                    s,
                    "{axis}: not percolating (k = 0 m²): {}",
                    a.reason.map(|r| r.to_string()).unwrap_or_default()
                );
                continue;
            }
            match &a.reference {
                Some(r) => {
                    let u = r.uncertainty.map(|u| format!(" ± {:.1} %", 100.0 * u)).unwrap_or_default();
                    let _ = writeln!(
                        s,
                        "k_{axis} reference: {:.4e} m² = {:.4} mD{u} ({}: {})",
                        r.m2, r.md, r.source, r.detail
                    );
                }
                None => {
                    let _ = writeln!(s, "k_{axis}: no reference");
                }
            }
            for (m, r) in a.models.present() {
                for l in &r.levels {
                    let cpu = l.cpu_s.map(|c| format!(", {c:.1} s CPU")).unwrap_or_default();
                    let steps = if l.steps > 0 {
                        format!(", {} steps{}", l.steps, if l.converged { "" } else { ", not converged" })
                    } else {
                        String::new()
                    };
                    let _ = writeln!(
                        s,
                        "  {:<28} {:.4e} m² = {:>10.4} mD in {:>8.2} s{cpu} ({} {}{steps}); error {}",
                        resolution_label(m, l.resolution),
                        l.m2,
                        l.md,
                        l.wall_s,
                        l.size,
                        r.size_unit,
                        percent(l.error)
                    );
                }
                if let Some(e) = &r.extrapolated {
                    let _ = writeln!(
                        s,
                        "  {} extrapolated: {:.4e} m² = {:.4} mD (order {:.2}, GCI {:.1} %)",
                        model_label(m),
                        e.m2,
                        e.md,
                        e.order,
                        100.0 * e.gci
                    );
                } else if let Some(w) = &r.why_not {
                    let _ = writeln!(s, "  {}: no extrapolation ({w})", model_label(m));
                }
                if let Some(t) = &r.throats {
                    let _ = writeln!(
                        s,
                        "  {} checks the network: {} throats, {} face contacts ({} without a resolved conductance); pore mass balance max {:.2} % of throughput",
                        model_label(m),
                        t.compared,
                        t.face_contacts,
                        t.without_resolved_conductance,
                        100.0 * t.mass_balance.max_imbalance
                    );
                    for c in &t.conductance_classes {
                        let _ = writeln!(
                            s,
                            "    throats, size ratio {:<8}: {:>5} conduits, {:>5.1} % of their flow, network / {} conductance {:.3}",
                            class_label(c),
                            c.conduits,
                            100.0 * c.flow_share,
                            m,
                            c.conductance_ratio
                        );
                    }
                    if let Some(c) = &t.face_class {
                        let _ = writeln!(
                            s,
                            "    face contacts          : {:>5} conduits, network / {m} conductance {:.3}",
                            c.conduits, c.conductance_ratio
                        );
                    }
                }
            }
        }
        for (axis, a) in &self.axes {
            if let Some(sol) = &a.solute {
                s.push_str(&sol.summary_text(*axis));
            }
        }
        for c in &self.caveats {
            let _ = writeln!(s, "caveat: {c}");
        }
        s
    }

    /// Markdown page; `plots` are (caption, PNG file name next to it), `solute_plots` the
    /// breakthrough PNG of each axis with a solute.
    pub fn markdown(&self, plots: &[(String, String)], solute_plots: &BTreeMap<Axis, String>) -> String {
        let mut s = String::new();
        let im = &self.image;
        let _ = writeln!(s, "# Models side by side: {}\n", im.path);
        let crop = im.crop.as_ref().map(|c| format!(", crop {c}")).unwrap_or_default();
        let _ = writeln!(
            s,
            "{} × {} × {} voxels (z, y, x){crop}, voxel {:.4e} m, porosity {:.4}.\n\nBoundary conditions of every model: flow axis {}; lateral faces {}.\n",
            im.dims[0], im.dims[1], im.dims[2], im.voxel_size_m, im.porosity, self.boundary.flow_axis, self.boundary.lateral
        );
        let _ = writeln!(s, "## Permeability, error and run time\n");
        let _ =
            writeln!(s, "| axis | model | resolution | k (mD) | error | wall time (s) | CPU time (s) | size | steps |");
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
        for (axis, a) in &self.axes {
            if let Some(r) = &a.reference {
                let _ = writeln!(s, "| {axis} | reference ({}) | | {:.4} | | | | | |", r.source, r.md);
            }
            for (m, r) in a.models.present() {
                for l in &r.levels {
                    let _ = writeln!(
                        s,
                        "| {axis} | {} | {} | {:.4} | {} | {:.2} | {} | {} {} | {} |",
                        model_label(m),
                        l.resolution,
                        l.md,
                        percent(l.error),
                        l.wall_s,
                        l.cpu_s.map_or("–".into(), |c| format!("{c:.1}")),
                        l.size,
                        r.size_unit,
                        l.steps
                    );
                }
            }
        }
        let _ = writeln!(s, "\n## The network checked conduit by conduit\n");
        let _ = writeln!(s, "Network conduit conductance over the one the direct model implies (its flow through the throat's interface over the difference of its pores' mean pressures), flow-weighted geometric mean per class of the size ratio ρ = √(A_throat / A_pore).\n");
        let _ = writeln!(s, "| axis | direct model | conduits | size ratio ρ | count | share of their flow | network / direct conductance |");
        let _ = writeln!(s, "|---|---|---|---|---|---|---|");
        for (axis, a) in &self.axes {
            for (m, r) in a.models.present() {
                let Some(t) = &r.throats else { continue };
                for (what, c) in t
                    .conductance_classes
                    .iter()
                    .map(|c| ("throats", c))
                    .chain(t.face_class.iter().map(|c| ("face contacts", c)))
                {
                    let _ = writeln!(
                        s,
                        "| {axis} | {} | {what} | {} | {} | {:.1} % | {:.3} |",
                        model_label(m),
                        class_label(c),
                        c.conduits,
                        100.0 * c.flow_share,
                        c.conductance_ratio
                    );
                }
            }
        }
        for (axis, a) in &self.axes {
            if let Some(sol) = &a.solute {
                s.push_str(&sol.markdown(*axis, solute_plots.get(axis).map(String::as_str)));
            }
        }
        if !self.caveats.is_empty() {
            let _ = writeln!(s, "\n## Caveats\n");
            for c in &self.caveats {
                let _ = writeln!(s, "- {c}");
            }
        }
        for (caption, file) in plots {
            let _ = writeln!(s, "\n![{caption}]({file})");
        }
        s
    }

    /// Writes the error-against-run-time plot of `axis` (every model and resolution a labelled
    /// point, the lattice Boltzmann history as a line) to `path`.
    pub fn error_vs_time_png(&self, axis: Axis, path: &Path) -> Result<(), crate::report::plots::PlotError> {
        let a = &self.axes[&axis];
        let reference = a.reference.as_ref().map_or(f64::NAN, |r| r.m2);
        let mut points: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for (m, r) in a.models.present() {
            for l in &r.levels {
                if let Some(e) = l.error {
                    let label = resolution_label(m, l.resolution);
                    // The reference level itself has error 0, which a log axis cannot place.
                    let label = if e == 0.0 { format!("{label} (the reference: error 0, not drawn)") } else { label };
                    points.push((label, vec![(l.wall_s, e.abs())]));
                }
            }
            if !r.history.is_empty() {
                let h: Vec<(f64, f64)> = r.history.iter().map(|p| (p.time_s, (p.m2 / reference - 1.0).abs())).collect();
                lines.push((format!("{} while it converges", model_label(m)), h));
            }
        }
        let series: Vec<Series> = lines
            .iter()
            .map(|(l, p)| Series { label: l, points: p, line: true })
            .chain(points.iter().map(|(l, p)| Series { label: l, points: p, line: false }))
            .collect();
        let source = a.reference.as_ref().map_or("none".to_string(), |r| r.source.to_string());
        log_log_png(
            path,
            &format!("Error against run time, flow along {axis} (reference: {source})"),
            "wall time (s)",
            "|k / k_reference − 1| (–)",
            &series,
        )
    }
}

/// One row per conduit (throats, then face contacts) of a direct model's check: size factors
/// S = g μ (m³), flows as fractions of each model's total, pressure differences as fractions of
/// the drop across the sample. `h` voxel edge (m), `len` image length (voxels), `area` its
/// section (voxels²), `k_network`/`k_direct` (m²) the two models' permeabilities.
pub fn write_throat_table(
    path: &Path,
    checks: &[ConduitCheck],
    h: f64,
    len: f64,
    area: f64,
    k_network: f64,
    k_direct: f64,
) -> std::io::Result<()> {
    let h3 = h * h * h;
    // Total flow per unit driving (mean gradient 1, μ = 1) in voxel units: k A.
    let total = |k_m2: f64| k_m2 / (h * h) * area;
    let (qn, qd) = (total(k_network), total(k_direct));
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "conduit,throat,pore1,pore2,size_ratio,network_size_factor_m3,direct_size_factor_m3,network_flow_fraction,direct_flow_fraction,network_dp_fraction,direct_dp_fraction")?;
    for c in checks {
        let direct = c.direct_g.map(|g| format!("{:.6e}", g * h3)).unwrap_or_default();
        let (kind, throat, p1, p2) = match c.conduit {
            Conduit::Throat { throat, pores } => {
                ("throat", throat.to_string(), pores[0].to_string(), pores[1].to_string())
            }
            Conduit::Face { pore, outlet: false } => ("inlet", String::new(), String::new(), pore.to_string()),
            Conduit::Face { pore, outlet: true } => ("outlet", String::new(), pore.to_string(), String::new()),
        };
        writeln!(
            f,
            "{kind},{throat},{p1},{p2},{:.6},{:.6e},{},{:.6e},{:.6e},{:.6e},{:.6e}",
            c.size_ratio,
            c.network_g * h3,
            direct,
            c.network_q / qn,
            c.direct_q / qd,
            c.network_dp / len,
            c.direct_dp / len
        )?;
    }
    f.flush()
}

/// The scatter plot of network / direct conductance against the size ratio, throats and face
/// contacts, with the line of agreement (ratio 1) across the plot.
pub fn conductance_png(
    path: &Path,
    title: &str,
    checks: &[ConduitCheck],
) -> Result<(), crate::report::plots::PlotError> {
    let ratio = |faces: bool| -> Vec<(f64, f64)> {
        checks
            .iter()
            .filter(|c| matches!(c.conduit, Conduit::Face { .. }) == faces)
            .filter_map(|c| c.direct_g.map(|g| (c.size_ratio, c.network_g / g)))
            .collect()
    };
    let (inner, faces) = (ratio(false), ratio(true));
    ratio_log_log_png(
        path,
        title,
        "size ratio √(A_throat / A_pore) (–)",
        "g_network / g_direct (–)",
        &[
            Series { label: "throats", points: &inner, line: false },
            Series { label: "face contacts", points: &faces, line: false },
        ],
    )
}
