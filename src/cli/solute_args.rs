//! The solute flags of the SPH runs (`--solute D_M --inject step|pulse:SECONDS --paths N`), the
//! files they write (breakthrough CSV + PNG, tracer paths as VTK lines) and the summary lines.

use crate::report::breakthrough::{breakthrough_png, write_csv, TimeAxis};
use crate::sph_io::solute_run::{SoluteOutcome, SphSolute};
use anyhow::Context;
use poresph_sph::solute::{Injection, SoluteSpec};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Solute flags: absent `--solute`, no solute is allocated and the others must be absent too.
#[derive(clap::Args, Debug, Default)]
pub struct SoluteArgs {
    /// Once the flow is steady, inject a passive solute of molecular diffusivity D_M (m²/s, ≥ 0)
    /// through the inlet face (flux inlet) for --pore-volumes pore volumes.
    #[arg(long, value_name = "D_M")]
    pub solute: Option<f64>,
    /// Injection at the inlet face: step, or pulse:SECONDS.
    #[arg(long, value_name = "step|pulse:SECONDS")]
    pub inject: Option<Injection>,
    /// Tracer paths followed from the inlet face to the outlet face (flux-weighted choice).
    #[arg(long, value_name = "N")]
    pub paths: Option<usize>,
    /// Length of the solute stage in pore volumes V/Q (default 3).
    #[arg(long, value_name = "PV")]
    pub pore_volumes: Option<f64>,
    /// Write the breakthrough to PREFIX.csv (t_s,c_over_c0) and PREFIX.png.
    #[arg(long, value_name = "PREFIX")]
    pub breakthrough: Option<PathBuf>,
}

impl SoluteArgs {
    /// The stage asked for, `None` without `--solute`; the other flags alone are an error.
    pub fn spec(&self) -> anyhow::Result<Option<SoluteSpec>> {
        let Some(d) = self.solute else {
            anyhow::ensure!(
                self.inject.is_none()
                    && self.paths.is_none()
                    && self.pore_volumes.is_none()
                    && self.breakthrough.is_none(),
                "--inject, --paths, --pore-volumes and --breakthrough need --solute D_M"
            );
            return Ok(None);
        };
        let mut spec = SoluteSpec::new(d);
        if let Some(i) = self.inject {
            spec.injection = i;
        }
        spec.paths = self.paths.unwrap_or(0);
        if let Some(pv) = self.pore_volumes {
            spec.pore_volumes = pv;
        }
        spec.validate().map_err(|e| anyhow::anyhow!("--solute: {e}"))?;
        Ok(Some(spec))
    }

    /// Writes PREFIX.csv / PREFIX.png (with `--breakthrough`) and DIR/paths.vtp (with tracers
    /// and a VTK folder `vtk`) for the run of `origin`.
    pub fn write_outputs(&self, out: &SoluteOutcome, vtk: Option<&Path>, origin: &str) -> anyhow::Result<()> {
        let b = &out.report.breakthrough;
        if let Some(prefix) = &self.breakthrough {
            let csv = PathBuf::from(format!("{}.csv", prefix.display()));
            write_csv(&csv, b).with_context(|| format!("writing {}", csv.display()))?;
            let png = PathBuf::from(format!("{}.png", prefix.display()));
            breakthrough_png(&png, &format!("SPH breakthrough, {origin}"), &[("SPH", b)], TimeAxis::Seconds)
                .with_context(|| format!("writing {}", png.display()))?;
        }
        if let (Some(dir), Some(paths)) = (vtk, &out.paths) {
            let p = dir.join("paths.vtp");
            paths.write(&p).with_context(|| format!("writing {}", p.display()))?;
        }
        Ok(())
    }
}

/// The solute lines of a run's terminal summary.
pub fn summary_text(s: &SphSolute) -> String {
    let b = &s.breakthrough;
    let mut t = String::new();
    let opt = |x: Option<f64>| x.map_or_else(|| "–".to_string(), |v| format!("{v:.4e}"));
    let _ = writeln!(
        t,
        "  solute ({}, D_m = {:.3e} m²/s): Pe = {} (ℓ = {:.4e} m), {} steps over {:.2} pore volumes, {:.3} s",
        b.injection,
        b.diffusivity_m2_s,
        opt(b.peclet),
        b.length_scale.value_m,
        s.stage.steps,
        s.stage.pore_volumes,
        s.stage.wall_s
    );
    let _ = writeln!(
        t,
        "  mean arrival {:.4e} s against V/Q = {:.4e} s ({:+.3} %), σ² = {:.4e} s², D_L = {} m²/s (D_L/D_m {})",
        b.mean_arrival_s,
        b.expected_arrival_s,
        b.arrival_balance * 100.0,
        b.variance_s2,
        opt(b.dispersion_m2_s),
        opt(b.dispersion_over_diffusivity)
    );
    if s.travel_times.tracers > 0 {
        let _ = writeln!(
            t,
            "  tracers: {} of {} arrived, travel time mean {} s, std {} s",
            s.travel_times.arrived,
            s.travel_times.tracers,
            opt(s.travel_times.mean_s),
            opt(s.travel_times.std_s)
        );
    }
    t
}
