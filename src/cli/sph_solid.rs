//! `poresph sph bench` for the elastic-solid cases (oscillating-plate, compression,
//! lame-cylinder, turek-hron-csm3): runs, the report table and the JSON. No physics here.

use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use anyhow::Context;
use poresph_sph::solid::bench::{observed_order, CaseResult, SolidBenchRun, SolidCase};
use std::io::Write;
use std::path::Path;

/// Runs `case` at `resolutions` (its defaults when empty), prints the table unless quiet or
/// the JSON goes to stdout, and writes the JSON report when asked.
pub fn bench(case: SolidCase, resolutions: &[usize], json: Option<&str>, global: &Global) -> anyhow::Result<()> {
    let resolutions = if resolutions.is_empty() { case.default_resolutions() } else { resolutions.to_vec() };
    let bar = Spinner::start(global, "starting");
    let mut runs = Vec::new();
    for &n in &resolutions {
        bar.stage(format!("{} at resolution {n}", case.name()));
        runs.push(case.run(n).with_context(|| format!("bench {} at resolution {n}", case.name()))?);
    }
    drop(bar);
    let order = observed_order(&runs);
    if json != Some("-") && !global.quiet {
        print(&runs, order);
    }
    if let Some(target) = json {
        let report = serde_json::json!({ "case": case.name(), "runs": runs, "observed_order": order });
        write_json(Path::new(target), &report)?;
    }
    Ok(())
}

fn measured(r: &SolidBenchRun) -> String {
    match &r.result {
        CaseResult::Plate(p) => format!(
            "T = {:.5} s (theory {:.5} s), tip amplitude {:.3e} m, swing ratio/period {}",
            p.period_s,
            p.reference_period_s,
            p.tip_amplitude_m,
            p.amplitude_ratio_per_period.map_or("-".into(), |d| format!("{d:.5}"))
        ),
        CaseResult::Compression(c) => format!(
            "σ/ε = {:.5e} Pa (E {:.3e} Pa), ν = {:.4} ({:.4})",
            c.modulus_pa, c.reference_modulus_pa, c.poisson_ratio, c.reference_poisson_ratio
        ),
        CaseResult::Lame(l) => format!(
            "u_r inner {:.5e} m (exact {:.5e}), outer {:.5e} m (exact {:.5e}), worst ring {}",
            l.inner_displacement_m,
            l.exact_inner_displacement_m,
            l.outer_displacement_m,
            l.exact_outer_displacement_m,
            l.worst_ring
        ),
        CaseResult::Csm3(c) => format!(
            "tip y {:.3} ± {:.3} mm ({:+.2} %) at {:.4} Hz ({:+.2} %); reference {:.3} ± {:.3} mm at {:.4} Hz",
            c.tip_y_mean_m * 1e3,
            c.tip_y_amplitude_m * 1e3,
            c.amplitude_rel_error * 100.0,
            c.frequency_hz,
            c.frequency_rel_error * 100.0,
            c.reference_tip_y_mean_m * 1e3,
            c.reference_tip_y_amplitude_m * 1e3,
            c.reference_frequency_hz
        ),
    }
}

fn print(runs: &[SolidBenchRun], order: Option<f64>) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "{:>5} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10} {:>14}",
        "res", "particles", "substeps", "wall [s]", "cpu [s]", "rel.err", "µs/p-sub", "p-sub/s"
    );
    for r in runs {
        let _ = writeln!(
            out,
            "{:>5} {:>9} {:>9} {:>10.3} {:>10} {:>+9.3}% {:>10} {:>14.4e}",
            r.resolution,
            r.particles,
            r.substeps,
            r.wall_s,
            r.cpu_s.map_or("-".into(), |c| format!("{c:.3}")),
            r.rel_error * 100.0,
            r.cpu_us_per_particle_substep.map_or("-".into(), |c| format!("{c:.3}")),
            r.particle_substeps_per_s
        );
    }
    for r in runs {
        let _ = writeln!(out, "res {}: {}", r.resolution, measured(r));
    }
    if let Some(r) = runs.first() {
        let _ = writeln!(
            out,
            "case {} ({}-D solid), {} thread(s), c_s = {:.4e} m/s, c_p = {:.4e} m/s; reference: {}",
            r.case, r.dimension, r.threads, r.sound_speed_m_per_s, r.wave_speed_m_per_s, r.reference_source
        );
    }
    let _ = writeln!(
        out,
        "observed order of convergence (−d ln|err| / d ln res): {}",
        order.map_or("-".into(), |o| format!("{o:.2}"))
    );
}
