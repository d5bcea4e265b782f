//! The report of `poresph lbm`: the lattice Boltzmann permeability per axis with the run's
//! settings and convergence, as JSON and as a text summary.

use super::extrapolated::Extrapolated;
use poresph_lbm::convergence::Extrapolation;
use poresph_lbm::study::extrapolate;
use poresph_lbm::{AxisStudy, LbmParams, LbmResult, StudyGap};
use poresph_network::grid::Axis;
use poresph_network::permeability::millidarcy;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// The image the run was made on.
#[derive(Clone, Debug, Serialize)]
pub struct LbmImage {
    /// Input file.
    pub path: String,
    /// `[nz, ny, nx]`.
    pub dims: [usize; 3],
    /// Voxel edge (m).
    pub voxel_size_m: f64,
    /// Lattice nodes per voxel edge (`--refine`; 1: one node per voxel) of the solve
    /// `permeability` holds (the finest of a convergence study). The lattice spacing is
    /// `voxel_size_m / refine`.
    pub refine: usize,
    /// Pore fraction of the image.
    pub porosity: f64,
}

/// One axis: k in SI and mD next to the lattice run's own record.
#[derive(Clone, Debug, Serialize)]
pub struct LbmAxis {
    /// Permeability (m²).
    pub m2: f64,
    /// Permeability (mD, 1 D = 9.869233e-13 m²).
    #[serde(rename = "mD")]
    pub md: f64,
    /// Domain length along the axis (m), from the image box.
    pub length_m: f64,
    /// Cross-section of the image box (m²), solid included.
    pub area_m2: f64,
    /// The run (lattice units; k in voxel²).
    pub run: LbmResult,
    /// Wall time of this axis (s).
    pub time_s: f64,
}

impl LbmAxis {
    /// Converts a lattice result with voxel edge `h` (m) for an image of `dims` (`[nz, ny, nx]`).
    pub fn new(run: LbmResult, h: f64, dims: [usize; 3], time_s: f64) -> Self {
        let m2 = run.k_voxel2 * h * h;
        let along = dims[run.axis.dims_index()];
        let area = dims.iter().product::<usize>() / along;
        LbmAxis { m2, md: millidarcy(m2), length_m: along as f64 * h, area_m2: area as f64 * h * h, run, time_s }
    }
}

/// One lattice of a convergence study.
#[derive(Clone, Debug, Serialize)]
pub struct LbmLevel {
    /// Lattice nodes per voxel edge.
    pub refine: usize,
    /// Permeability (m²).
    pub m2: f64,
    /// Permeability (mD).
    #[serde(rename = "mD")]
    pub md: f64,
    /// Time steps run.
    pub steps: usize,
    /// Whether the run met its convergence rule.
    pub converged: bool,
    /// Wall time (s).
    pub time_s: f64,
}

impl LbmLevel {
    /// The level of a solve on `refine` nodes per voxel edge that gave `m2` (m²) in `time_s`.
    pub fn new(refine: usize, m2: f64, run: &LbmResult, time_s: f64) -> Self {
        LbmLevel { refine, m2, md: millidarcy(m2), steps: run.steps, converged: run.converged, time_s }
    }
}

/// A convergence study of one axis: k on every lattice, and the extrapolation or why there
/// is none.
#[derive(Clone, Debug, Serialize)]
pub struct LbmConvergence {
    /// Coarsest first.
    pub levels: Vec<LbmLevel>,
    /// From the three finest levels; `None` with `why_not`.
    pub extrapolated: Option<Extrapolated>,
    /// Why there is no extrapolation (fewer than three levels, a level not converged, no
    /// power law through the levels, no percolating path).
    pub why_not: Option<String>,
}

impl LbmConvergence {
    /// The study of `levels` (coarsest first, N strictly increasing), extrapolated by
    /// [`extrapolate`].
    pub fn new(levels: Vec<LbmLevel>) -> Self {
        let points: Vec<(usize, f64, bool)> = levels.iter().map(|l| (l.refine, l.m2, l.converged)).collect();
        Self::with(levels, extrapolate(&points))
    }

    /// The report of a library study on an image of voxel edge `h` (m).
    pub fn of_study(study: &AxisStudy, h: f64) -> Self {
        let h2 = h * h;
        let levels = study
            .levels
            .iter()
            .map(|l| LbmLevel::new(l.nodes_per_voxel, l.k_voxel2 * h2, &l.result, l.time_s))
            .collect();
        let extrapolation = study.extrapolation.clone().map(|e| Extrapolation { limit: e.limit * h2, ..e });
        Self::with(levels, extrapolation)
    }

    fn with(levels: Vec<LbmLevel>, extrapolation: Result<Extrapolation, StudyGap>) -> Self {
        match extrapolation {
            Ok(e) => LbmConvergence { extrapolated: Some(Extrapolated::from(&e)), why_not: None, levels },
            Err(gap) => LbmConvergence { levels, extrapolated: None, why_not: Some(gap.to_string()) },
        }
    }

    /// One line: k on each lattice, then the extrapolation or why there is none.
    pub fn summary(&self) -> String {
        let join = |f: &dyn Fn(&LbmLevel) -> String| self.levels.iter().map(f).collect::<Vec<_>>().join(" / ");
        let levels = format!(
            "direct solve on {} nodes per voxel edge: {} mD",
            join(&|l| l.refine.to_string()),
            join(&|l| format!("{:.4}", l.md))
        );
        match (&self.extrapolated, &self.why_not) {
            (Some(e), _) => format!("{levels}; observed order {:.2}, extrapolated k = {:.4e} m² = {:.4} mD, uncertainty of the finest (GCI) {:.1} %", e.order, e.m2, e.md, 100.0 * e.gci),
            (None, why) => format!("{levels}; no extrapolation: {}", why.as_deref().unwrap_or("")),
        }
    }
}

/// The whole `poresph lbm` report.
#[derive(Clone, Debug, Serialize)]
pub struct LbmReport {
    /// poresph version.
    pub version: String,
    /// Input image.
    pub image: LbmImage,
    /// Lattice settings (lattice units), echoed so a result can be reproduced.
    pub lattice: LbmParams,
    /// Per requested axis (the finest level of a convergence study).
    pub permeability: BTreeMap<Axis, LbmAxis>,
    /// Per requested axis, with `--refine` listing several levels.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub convergence: BTreeMap<Axis, LbmConvergence>,
    /// Wall time per stage (s).
    pub timing_s: BTreeMap<String, f64>,
}

impl LbmReport {
    /// Human-readable summary, units on every number.
    pub fn summary_text(&self) -> String {
        let mut s = String::new();
        let im = &self.image;
        let l = &self.lattice;
        let _ = writeln!(
            s,
            "{}: {}x{}x{} voxels (z,y,x), voxel {:.4e} m, porosity {:.4}",
            im.path, im.dims[0], im.dims[1], im.dims[2], im.voxel_size_m, im.porosity
        );
        let _ = writeln!(
            s,
            "lattice Boltzmann D3Q19 TRT: {} node(s) per voxel edge (lattice spacing {:.4e} m), tau {}, magic {:.4}, {}, lateral faces {:?}, stop {:?}",
            im.refine,
            im.voxel_size_m / im.refine as f64,
            l.tau,
            l.magic,
            match l.inlet {
                poresph_lbm::Inlet::Buffer => format!("buffer {} layers", l.buffer),
                poresph_lbm::Inlet::Mirror => "flow faces mirror-periodic".to_string(),
            },
            l.lateral,
            l.stop
        );
        for (axis, a) in &self.permeability {
            let r = &a.run;
            if !r.percolating {
                let _ = writeln!(s, "k_{axis} = 0 m² (not percolating: no path of pore voxels through open faces or edges joins the two {axis} faces; voxels that meet only at a solid edge or a corner carry no flow)");
                continue;
            }
            let _ = writeln!(
                s,
                "k_{axis} = {:.4e} m² = {:.4} mD  (L = {:.4e} m, A = {:.4e} m², {} steps, last change {:.1e}{}, Mach {:.1e}, {:.1} s)",
                a.m2,
                a.md,
                a.length_m,
                a.area_m2,
                r.steps,
                r.change,
                if r.converged { "" } else { ", NOT CONVERGED" },
                r.max_mach,
                a.time_s
            );
        }
        for (axis, c) in &self.convergence {
            let _ = writeln!(s, "k_{axis}: {}", c.summary());
        }
        s
    }
}
