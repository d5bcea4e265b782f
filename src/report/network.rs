//! The `poresph network` report: one serialisable document (JSON) and its Markdown rendering.
//! Every permeability comes with the voxel size, L and A it was computed with, so a unit
//! mistake is visible on the page.

use poresph_network::direct_check::SizeClass;
use poresph_network::grid::Axis;
use poresph_network::permeability::AxisResult;
use poresph_network::pipeline::StageTimings;
use poresph_network::trim::TrimReport;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// What was read.
#[derive(Clone, Debug, Serialize)]
pub struct ImageSummary {
    /// Input file.
    pub path: String,
    /// `[nz, ny, nx]`.
    pub dims: [usize; 3],
    /// Voxel edge (m).
    pub voxel_size_m: f64,
    /// Pore fraction of the image.
    pub porosity: f64,
    /// 26-connected pore components.
    pub pore_components: u32,
}

/// Size of the extracted network.
#[derive(Clone, Debug, Serialize)]
pub struct NetworkSummary {
    /// Pore bodies.
    pub pores: usize,
    /// Throats.
    pub throats: usize,
    /// Conductance model name.
    pub conductance: String,
    /// Throats and face contacts `[throats, contacts]` the layer floor caps (models with a
    /// floor only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor_capped: Option<[usize; 2]>,
    /// Open throats and face contacts `[throats, contacts]`, charged by their own layers
    /// (`voxel-stokes-layers` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub open_conduits: Option<[usize; 2]>,
    /// The boundary convention in words.
    pub boundary: String,
}

/// Wall time of a `poresph network` run (s): reading, each pipeline stage, each axis' solve
/// and the whole run. Serialised flat (`load`, `labels`, …, `solve_x`, `total`).
#[derive(Clone, Debug, Default, Serialize)]
pub struct NetworkTiming {
    /// Reading the image.
    pub load: f64,
    /// The pipeline's stages.
    #[serde(flatten)]
    pub stages: StageTimings,
    /// Each axis' two solves (hydraulic and electrical), keyed `solve_x` … in the JSON.
    #[serde(flatten, serialize_with = "solve_keys")]
    pub solve: BTreeMap<Axis, f64>,
    /// The whole run, outputs included.
    pub total: f64,
}

fn solve_keys<S: serde::Serializer>(solve: &BTreeMap<Axis, f64>, s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeMap;
    let mut m = s.serialize_map(Some(solve.len()))?;
    for (axis, t) in solve {
        m.serialize_entry(&format!("solve_{axis}"), t)?;
    }
    m.end()
}

impl NetworkTiming {
    /// `(name, seconds)` in run order, as the Markdown table lists them.
    pub fn rows(&self) -> Vec<(String, f64)> {
        let mut rows = vec![("load".to_string(), self.load)];
        rows.extend(self.stages.into_iter().map(|(k, &t)| (k.to_string(), t)));
        rows.extend(self.solve.iter().map(|(axis, &t)| (format!("solve_{axis}"), t)));
        rows.push(("total".to_string(), self.total));
        rows
    }
}

/// The whole report.
#[derive(Clone, Debug, Serialize)]
pub struct NetworkReport {
    /// poresph version.
    pub version: String,
    /// Input image.
    pub image: ImageSummary,
    /// Network size and model.
    pub network: NetworkSummary,
    /// Viscosity used (Pa·s).
    pub viscosity_pa_s: f64,
    /// What trimming removed, per axis.
    pub trimmed: BTreeMap<Axis, TrimReport>,
    /// Results per axis.
    pub permeability: BTreeMap<Axis, AxisResult>,
    /// What the user should know about trusting k for this image
    /// ([`poresph_network::validity::caveats`]); empty when nothing.
    pub caveats: Vec<String>,
    /// Wall time per stage (s).
    pub timing_s: NetworkTiming,
    /// The conduit-by-conduit electrical check against a direct voxel solve, per axis, when
    /// asked for (`--electrical-check`).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub electrical_check: BTreeMap<Axis, ElectricalCheck>,
}

/// The network's electrical conduction against a direct solve of the image's voxels on one
/// axis ([`poresph_network::direct_check::check_electrical`]).
#[derive(Clone, Debug, Serialize)]
pub struct ElectricalCheck {
    /// Formation factor of the direct voxel solve.
    pub direct_formation_factor: f64,
    /// The network's formation factor on the same axis.
    pub network_formation_factor: f64,
    /// Conduits compared (throats and face contacts with both ends kept).
    pub conduits: usize,
    /// Per class of size ratio and for all (the last entry): the current-weighted geometric
    /// mean of network / direct conductance.
    pub classes: Vec<SizeClass>,
}

/// Boundary convention, as echoed in every report.
pub const BOUNDARY: &str = "image faces normal to the flow axis are reservoirs (p = dP at the low face, 0 at the high face); \
every pore touching a face voxel connects to it through a conduit from its centroid to the face plane; the other faces are \
no-flow; L = image length along the axis, A = full image cross-section (solid included)";

impl NetworkSummary {
    /// " (layer floor caps T throats and C face contacts[; T′ throats and C′ face contacts
    /// open])" when the model has a floor, else "".
    fn floor_capped_text(&self) -> String {
        let open =
            self.open_conduits.map_or(String::new(), |[t, c]| format!("; {t} throats and {c} face contacts open"));
        self.floor_capped
            .map_or(String::new(), |[t, c]| format!(" (layer floor caps {t} throats and {c} face contacts{open})"))
    }
}

impl NetworkReport {
    /// One line per axis for the terminal.
    pub fn summary_text(&self) -> String {
        let mut s = String::new();
        let im = &self.image;
        let _ = writeln!(
            s,
            "{}: {}x{}x{} voxels (z,y,x), voxel {:.4e} m, porosity {:.4}, {} pore component{}",
            im.path,
            im.dims[0],
            im.dims[1],
            im.dims[2],
            im.voxel_size_m,
            im.porosity,
            im.pore_components,
            if im.pore_components == 1 { "" } else { "s" }
        );
        let _ = writeln!(
            s,
            "network: {} pores, {} throats, conductance model {}{}, viscosity {:.3e} Pa·s",
            self.network.pores,
            self.network.throats,
            self.network.conductance,
            self.network.floor_capped_text(),
            self.viscosity_pa_s
        );
        for (axis, r) in &self.permeability {
            if r.percolating {
                let _ = writeln!(
                    s,
                    "k_{axis} = {:.4e} m² = {:.4} mD  (L = {:.4e} m, A = {:.4e} m², flux balance {:.1e}, formation factor {}, {} pores kept)",
                    r.m2,
                    r.md,
                    r.length_m,
                    r.area_m2,
                    r.flux_balance,
                    r.formation_factor.map_or_else(|| "n/a".to_string(), |f| format!("{f:.3}")),
                    r.trimmed.pores_kept
                );
            } else {
                let _ = writeln!(
                    s,
                    "k_{axis} = 0 m² (not percolating: {})",
                    r.reason.map(|r| r.to_string()).unwrap_or_default()
                );
            }
        }
        for (axis, e) in &self.electrical_check {
            let _ = write!(
                s,
                "electrical check {axis}: formation factor {:.3} against the direct voxel solve's {:.3} ({:.3}); \
                 network / direct conductance over {} conduits (current-weighted geometric mean)",
                e.network_formation_factor,
                e.direct_formation_factor,
                e.network_formation_factor / e.direct_formation_factor,
                e.conduits
            );
            for c in &e.classes {
                let _ = write!(
                    s,
                    "{} size ratio {:.1}-{:.1}: {:.3} ({} conduits, {:.0} % of the current)",
                    if c.size_ratio == [0.0, 1.0] { "; all," } else { ";" },
                    c.size_ratio[0],
                    c.size_ratio[1],
                    c.conductance_ratio,
                    c.conduits,
                    100.0 * c.flow_share
                );
            }
            let _ = writeln!(s);
        }
        for c in &self.caveats {
            let _ = writeln!(s, "caveat: {c}");
        }
        s
    }

    /// Markdown page; `plots` are file names of PNGs placed next to it.
    pub fn markdown(&self, plots: &[(&str, String)]) -> String {
        let mut s = String::new();
        let im = &self.image;
        let _ = writeln!(s, "# Pore-network permeability: {}\n", im.path);
        let _ = writeln!(s, "| quantity | value |\n|---|---|");
        let _ = writeln!(s, "| dims (z, y, x) | {} × {} × {} voxels |", im.dims[0], im.dims[1], im.dims[2]);
        let _ = writeln!(s, "| voxel size | {:.4e} m |", im.voxel_size_m);
        let _ = writeln!(s, "| porosity | {:.4} |", im.porosity);
        let _ = writeln!(s, "| pore components (26-connected) | {} |", im.pore_components);
        let _ = writeln!(s, "| pores / throats | {} / {} |", self.network.pores, self.network.throats);
        let _ =
            writeln!(s, "| conductance model | `{}`{} |", self.network.conductance, self.network.floor_capped_text());
        let _ = writeln!(s, "| viscosity | {:.3e} Pa·s |\n", self.viscosity_pa_s);
        let _ = writeln!(s, "Boundary convention: {}.\n", self.network.boundary);
        let _ = writeln!(s, "## Permeability per axis\n");
        let _ = writeln!(
            s,
            "| axis | percolating | k (m²) | k (mD) | formation factor | L (m) | A (m²) | flux balance | pores kept | isolated / blind pores trimmed | solver |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
        for (axis, r) in &self.permeability {
            let _ = writeln!(
                s,
                "| {axis} | {} | {:.4e} | {:.4} | {} | {:.4e} | {:.4e} | {:.1e} | {} | {} / {} | {} |",
                r.percolating,
                r.m2,
                r.md,
                r.formation_factor.map(|f| format!("{f:.3}")).unwrap_or_else(|| "–".into()),
                r.length_m,
                r.area_m2,
                r.flux_balance,
                r.trimmed.pores_kept,
                r.trimmed.isolated_pores,
                r.trimmed.blind_pores,
                r.solver
            );
            if let Some(why) = &r.reason {
                let _ = writeln!(s, "\n*{axis}: {why}*\n");
            }
        }
        if !self.caveats.is_empty() {
            let _ = writeln!(s, "\n## Caveats\n");
            for c in &self.caveats {
                let _ = writeln!(s, "- {c}");
            }
        }
        if !plots.is_empty() {
            let _ = writeln!(s, "\n## Size distributions\n");
            for (title, file) in plots {
                let _ = writeln!(s, "![{title}]({file})\n");
            }
        }
        let _ = writeln!(s, "\n## Timing\n\n| stage | wall time (s) |\n|---|---|");
        for (k, v) in self.timing_s.rows() {
            let _ = writeln!(s, "| {k} | {v:.3} |");
        }
        s
    }
}
