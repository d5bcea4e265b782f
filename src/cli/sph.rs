//! `poresph sph run SCENE.toml` and `poresph sph bench CASE`: argument parsing, progress and
//! report formatting around `poresph_sph::scene`. No physics here.

use super::format::write_json;
use super::progress::Spinner;
use super::Global;
use crate::breakthrough::LengthScale;
use crate::export::vtk::PolyData;
use crate::sph_io::solute_run::{run_solute_stage, SoluteOutcome};
use crate::sph_io::{
    load_scene_file, particles_polydata, ParticleView, RunReport, RunTiming, SceneFile, SeriesRow, TimeSeries,
};
use anyhow::Context;
use poresph_sph::scene::bench::{error_vs_time_slope, observed_order, run_case, BenchRun};
use poresph_sph::scene::cases::{BenchCase, CASE_NAMES};
use poresph_sph::scene::simulate::stop_rule;
use poresph_sph::scene::{prepare, SceneSpec};
use poresph_sph::solid::bench::{SolidCase, SOLID_CASE_NAMES};
use poresph_sph::solute::bench::{run_solute_case, SoluteBenchRun};
use poresph_sph::solute::cases::{SoluteCase, SOLUTE_CASE_NAMES};
use poresph_sph::solute::SoluteSpec;
use poresph_sph::Simulation;
use std::io::Write;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

/// Arguments of `poresph sph`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand, Debug)]
enum Command {
    /// Run a scene (TOML) to steady state or its step/time limit.
    Run(RunArgs),
    /// Timed runs of a benchmark case at one or more resolutions, scored against its reference.
    Bench(BenchArgs),
    /// Run on a segmented image: fluid in the pores that percolate along the axis, walls from
    /// the solid, driving and initial field from the pore network, checked against it.
    Image(Box<super::sph_image::Args>),
}

#[derive(clap::Args, Debug)]
struct RunArgs {
    /// Scene file (TOML): an analytic scene, or an image scene (`[geometry] kind = "image"`).
    scene: PathBuf,
    /// Write the JSON summary to PATH, or to stdout with `-`.
    #[arg(long, value_name = "PATH|-")]
    json: Option<String>,
    /// Write particle snapshots (.vtp) into DIR (created), plus DIR/series.csv.
    #[arg(long, value_name = "DIR")]
    vtk: Option<PathBuf>,
    /// Write the time series CSV to PATH (default DIR/series.csv with --vtk).
    #[arg(long, value_name = "PATH")]
    csv: Option<PathBuf>,
    #[command(flatten)]
    solute: super::solute_args::SoluteArgs,
}

#[derive(clap::Args, Debug)]
struct BenchArgs {
    /// Case: poiseuille-2d, poiseuille-3d, tube-3d, cylinders-square-2d, spheres-sc-3d, couette;
    /// solute: diffusion-gaussian, ogata-banks, taylor-aris-plates, taylor-aris-tube;
    /// elastic solid: oscillating-plate, compression, lame-cylinder, turek-hron-csm3.
    case: String,
    /// Particles across the characteristic length (repeatable or comma-separated; default: the
    /// case's own list).
    #[arg(long, value_delimiter = ',')]
    resolution: Vec<usize>,
    /// Solid fraction of the array cases (default 0.2 cylinders, 0.125 spheres).
    #[arg(allow_hyphen_values = true, long)]
    solid_fraction: Option<f64>,
    /// Péclet numbers of the solute cases with a flow (ogata-banks, taylor-aris-plates,
    /// taylor-aris-tube; repeatable or comma-separated; default: the case's own list).
    #[arg(allow_hyphen_values = true, long, value_delimiter = ',')]
    peclet: Vec<f64>,
    /// Write the JSON report to PATH, or to stdout with `-`.
    #[arg(long, value_name = "PATH|-")]
    json: Option<String>,
}

/// Runs `poresph sph`.
pub fn run(args: Args, global: &Global) -> anyhow::Result<()> {
    match args.command {
        Command::Run(a) => run_scene(a, global),
        Command::Bench(a) => bench(a, global),
        Command::Image(a) => super::sph_image::run(*a, global),
    }
}

fn run_scene(args: RunArgs, global: &Global) -> anyhow::Result<()> {
    let solute = args.solute.spec()?;
    let spec = match load_scene_file(&args.scene)? {
        SceneFile::Analytic(spec) => spec,
        SceneFile::Image(scene) => {
            anyhow::ensure!(
                args.csv.is_none(),
                "{}: --csv is for analytic scenes; an image scene writes its report with --json",
                args.scene.display()
            );
            let outputs = super::sph_image::Outputs { json: args.json, vtk: args.vtk, solute: args.solute };
            let input = super::common::InputArgs::default();
            return super::sph_image::run_on(
                &scene.image,
                &input,
                scene.crop.as_ref(),
                &scene.params,
                scene.grey.as_ref(),
                &outputs,
                global,
            );
        }
    };
    let origin = args.scene.display().to_string();
    let csv = args.csv.clone().or_else(|| args.vtk.as_ref().map(|d| d.join("series.csv")));
    if let Some(dir) = &args.vtk {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let ((mut report, solute_out), series) = match spec.dimension {
        2 => run_dim::<2>(&spec, &origin, args.vtk.as_deref(), solute.as_ref(), global)?,
        _ => run_dim::<3>(&spec, &origin, args.vtk.as_deref(), solute.as_ref(), global)?,
    };
    if let Some(out) = solute_out {
        args.solute.write_outputs(&out, args.vtk.as_deref(), &origin)?;
        report.solute = Some(out.report);
    }
    if let Some(path) = &csv {
        series.write(path).with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json.as_deref() != Some("-") && !global.quiet {
        print_run(&report);
    }
    if let Some(target) = &args.json {
        write_json(Path::new(target), &report)?;
    }
    Ok(())
}

/// Writes frame `index` of `sim` into `dir`; `wall_velocities` are the walls' surface
/// velocities from the layout (the solver's own are the Adami-extrapolated ones).
fn snapshot<const D: usize>(
    sim: &Simulation<D>,
    wall_velocities: Option<&[[f64; D]]>,
    dir: &Path,
    index: usize,
) -> anyhow::Result<()> {
    let view = ParticleView::of(sim, wall_velocities);
    let poly: PolyData = particles_polydata(&view);
    poly.write(&dir.join(format!("particles_{index:05}.vtp")))?;
    Ok(())
}

/// Particle snapshots into `dir`: frame 0 at the start, one every `every` steps (0: none)
/// during the run, and the final state unless the last frame already shows it.
struct Snapshots<'a, const D: usize> {
    dir: &'a Path,
    wall_velocities: Option<&'a [[f64; D]]>,
    every: u64,
    frames: usize,
    last_step: Option<u64>,
}

impl<const D: usize> Snapshots<'_, D> {
    fn write(&mut self, sim: &Simulation<D>) -> anyhow::Result<()> {
        snapshot(sim, self.wall_velocities, self.dir, self.frames)
            .with_context(|| format!("writing snapshot {} at step {}", self.frames, sim.steps()))?;
        self.frames += 1;
        self.last_step = Some(sim.steps());
        Ok(())
    }
}

fn run_dim<const D: usize>(
    spec: &SceneSpec,
    origin: &str,
    vtk: Option<&Path>,
    solute: Option<&SoluteSpec>,
    global: &Global,
) -> anyhow::Result<((RunReport, Option<SoluteOutcome>), TimeSeries)> {
    let setup = std::time::Instant::now();
    let mut prepared = prepare::<D>(spec).with_context(|| format!("{origin}: setting up the scene"))?;
    let setup_s = setup.elapsed().as_secs_f64();
    let (layout, sim) = (&prepared.layout, &mut prepared.simulation);
    let every = spec.output.series_every;
    let mut series = TimeSeries::default();
    let wall_velocities = layout.wall_velocities.as_deref();
    let mut snapshots = vtk.map(|dir| Snapshots {
        dir,
        wall_velocities,
        every: spec.output.snapshot_every,
        frames: 0,
        last_step: None,
    });
    if let Some(s) = snapshots.as_mut() {
        s.write(sim)?;
    }
    let bar = Spinner::start(global, "starting");
    let mut failed: Option<anyhow::Error> = None;
    let clock = std::time::Instant::now();
    // One run: the observer writes snapshots between steps while the steady detector carries on.
    let summary = sim
        .run_observed(stop_rule(spec), |sim, st| {
            if st.step % every == 0 {
                series.rows.push(SeriesRow {
                    step: st.step,
                    t_s: st.time,
                    kinetic_energy_j: st.kinetic_energy,
                    mean_velocity_m_per_s: st.mean_velocity[0],
                    max_density_deviation: st.max_density_deviation,
                    dt_s: st.dt,
                });
                bar.stage(format!("step {} t = {:.4e} s ū = {:.4e} m/s", st.step, st.time, st.mean_velocity[0]));
            }
            match snapshots.as_mut() {
                Some(s) if s.every > 0 && st.step % s.every == 0 => match s.write(sim) {
                    Ok(()) => ControlFlow::Continue(()),
                    Err(e) => {
                        failed = Some(e);
                        ControlFlow::Break(())
                    }
                },
                _ => ControlFlow::Continue(()),
            }
        })
        .with_context(|| format!("{origin}: running"))?;
    if let Some(e) = failed {
        return Err(e);
    }
    let wall_s = clock.elapsed().as_secs_f64();
    drop(bar);
    if let Some(s) = snapshots.as_mut() {
        if s.last_step != Some(sim.steps()) {
            s.write(sim)?;
        }
    }
    let frames = snapshots.map_or(0, |s| s.frames);
    let report = RunReport::new(origin, spec, layout, &summary, RunTiming { setup_s, wall_s }, frames);
    let solute = match solute {
        Some(request) => {
            let bar = Spinner::start(global, "solute stage");
            let scale = LengthScale {
                value_m: spec.characteristic_length(),
                definition: "the scene's characteristic length (plates: the gap, tube: the diameter, duct: the smaller side, arrays: the cell)".into(),
            };
            let out = run_solute_stage(sim, request, 0, scale, |p| {
                if p.steps % every == 0 {
                    bar.stage(p.to_string());
                }
            })
            .with_context(|| format!("{origin}: solute stage"))?;
            Some(out)
        }
        None => None,
    };
    Ok(((report, solute), series))
}

fn print_run(r: &RunReport) {
    let o = &r.outcome;
    println!("scene {}", r.scene);
    println!(
        "  particles: {} fluid + {} wall (spacing {:.4e} m, lattice porosity {:.4})",
        o.fluid_particles, o.wall_particles, r.spacing_m, o.lattice_porosity
    );
    println!(
        "  {} steps to t = {:.4e} s ({}), wall time {:.3} s, {:.3e} particle-steps/s",
        o.steps,
        o.t_final_s,
        if o.steady { "steady" } else { "not steady: limit reached" },
        r.wall_s,
        r.particle_steps_per_s
    );
    println!(
        "  sound speed {:.4e} m/s ({}), max density deviation {:.3e}",
        o.sound_speed.m_per_s, o.sound_speed.limit, o.max_density_deviation
    );
    if let (Some(k), Some(md)) = (o.permeability_m2, r.permeability_md) {
        println!("  permeability k = {k:.6e} m² ({md:.6e} mD)");
    }
    if let (Some(k), Some(e)) = (o.reference_m2, o.rel_error) {
        println!("  reference {k:.6e} m² ({}), relative error {:+.3} %", o.reference_source.unwrap_or(""), e * 100.0);
    }
    if let Some(s) = &r.solute {
        print!("{}", super::solute_args::summary_text(s));
    }
}

fn bench(args: BenchArgs, global: &Global) -> anyhow::Result<()> {
    if let Some(case) = SoluteCase::parse(&args.case) {
        return solute_bench(case, &args, global);
    }
    anyhow::ensure!(
        args.peclet.is_empty(),
        "--peclet applies to the solute cases ogata-banks, taylor-aris-plates and taylor-aris-tube, not to {}",
        args.case
    );
    if let Some(case) = SolidCase::parse(&args.case) {
        anyhow::ensure!(
            args.solid_fraction.is_none(),
            "--solid-fraction does not apply to the solid case {}",
            case.name()
        );
        return super::sph_solid::bench(case, &args.resolution, args.json.as_deref(), global);
    }
    let case = BenchCase::parse(&args.case, args.solid_fraction).with_context(|| {
        format!(
            "unknown bench case '{}'; known: {}, {}, {}",
            args.case,
            CASE_NAMES.join(", "),
            SOLUTE_CASE_NAMES.join(", "),
            SOLID_CASE_NAMES.join(", ")
        )
    })?;
    let arrays = matches!(case, BenchCase::CylindersSquare2d { .. } | BenchCase::SpheresSc3d { .. });
    anyhow::ensure!(
        arrays || args.solid_fraction.is_none(),
        "--solid-fraction applies to the array cases cylinders-square-2d and spheres-sc-3d only, not to {}",
        case.name()
    );
    let resolutions = if args.resolution.is_empty() { case.default_resolutions() } else { args.resolution.clone() };
    let bar = Spinner::start(global, "starting");
    let mut runs: Vec<BenchRun> = Vec::new();
    for &n in &resolutions {
        bar.stage(format!("{} at resolution {n}", case.name()));
        let run = run_case(case, n).with_context(|| format!("bench {} at resolution {n}", case.name()))?;
        runs.push(run);
    }
    drop(bar);
    let order = observed_order(&runs);
    let time_slope = error_vs_time_slope(&runs);
    let json = serde_json::json!({
        "case": case.name(),
        "runs": runs,
        "observed_order": order,
        "error_vs_wall_time_slope": time_slope,
    });
    if args.json.as_deref() != Some("-") && !global.quiet {
        print_bench(&runs, order, time_slope);
    }
    if let Some(target) = &args.json {
        write_json(Path::new(target), &json)?;
    }
    Ok(())
}

fn opt(v: Option<f64>, fmt: impl Fn(f64) -> String) -> String {
    v.map_or_else(|| "-".to_string(), fmt)
}

fn print_bench(runs: &[BenchRun], order: Option<f64>, time_slope: Option<f64>) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "{:>5} {:>9} {:>8} {:>10} {:>10} {:>13} {:>13} {:>10} {:>10} {:>14} {:>14}",
        "res",
        "particles",
        "steps",
        "wall [s]",
        "cpu [s]",
        "k [m²]",
        "k_ref [m²]",
        "rel.err",
        "u_linf",
        "p-steps/s",
        "p-steps/cpu-s"
    );
    for r in runs {
        let _ = writeln!(
            out,
            "{:>5} {:>9} {:>8} {:>10.3} {:>10} {:>13} {:>13} {:>10} {:>10} {:>14.4e} {:>14}",
            r.resolution,
            r.particles,
            r.outcome.steps,
            r.wall_s,
            opt(r.cpu_s, |c| format!("{c:.3}")),
            opt(r.outcome.permeability_m2, |k| format!("{k:.6e}")),
            opt(r.outcome.reference_m2, |k| format!("{k:.6e}")),
            opt(r.outcome.rel_error, |e| format!("{:+.3}%", e * 100.0)),
            opt(r.profile_linf_rel, |e| format!("{:.3}%", e * 100.0)),
            r.particle_steps_per_s,
            opt(r.particle_steps_per_cpu_s, |p| format!("{p:.4e}"))
        );
    }
    for r in runs {
        if let Some(checks) = &r.transient_profile_linf_rel {
            let at: Vec<String> =
                checks.iter().map(|c| format!("t = {:.4} s: {:.3}%", c.t_s, c.linf_rel * 100.0)).collect();
            let _ = writeln!(out, "res {} start-up profile u_linf: {}", r.resolution, at.join(", "));
        }
    }
    if let Some(r) = runs.first() {
        let _ = writeln!(
            out,
            "case {} ({}-D), {} thread(s); reference: {}",
            r.case,
            r.dimension,
            r.threads,
            r.outcome.reference_source.unwrap_or("none")
        );
    }
    let _ =
        writeln!(out, "observed order of convergence (−d ln|err| / d ln res): {}", opt(order, |o| format!("{o:.2}")));
    let _ =
        writeln!(out, "error vs wall time slope (d ln|err| / d ln wall_s): {}", opt(time_slope, |o| format!("{o:.2}")));
}

/// `poresph sph bench` on a solute case: its runs (dimensions, Péclet numbers, inlets) at each
/// resolution, scored against the exact answers.
fn solute_bench(case: SoluteCase, args: &BenchArgs, global: &Global) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.solid_fraction.is_none(),
        "--solid-fraction applies to the array cases cylinders-square-2d and spheres-sc-3d only, not to {}",
        case.name()
    );
    let resolutions =
        if args.resolution.is_empty() { vec![case.default_resolution()] } else { args.resolution.clone() };
    if let Some(bad) = args.peclet.iter().find(|pe| !(pe.is_finite() && **pe > 0.0)) {
        anyhow::bail!("--peclet must be positive numbers, got {bad}");
    }
    let mut plan = Vec::new();
    for &n in &resolutions {
        if args.peclet.is_empty() {
            plan.extend(case.runs(n));
        } else {
            let runs = case.runs_at_peclet(n, &args.peclet);
            plan.extend(runs.with_context(|| format!("--peclet does not apply to {}: it has no flow", case.name()))?);
        }
    }
    let bar = Spinner::start(global, "starting");
    let mut runs: Vec<SoluteBenchRun> = Vec::new();
    for run in plan {
        bar.stage(format!("{} {}-D at resolution {}, Pe {}", case.name(), run.dimension, run.resolution, run.peclet));
        let r = run_solute_case(case, run)
            .with_context(|| format!("bench {} at resolution {}, Pe {}", case.name(), run.resolution, run.peclet))?;
        runs.push(r);
    }
    drop(bar);
    if args.json.as_deref() != Some("-") && !global.quiet {
        print_solute_bench(&runs);
    }
    if let Some(target) = &args.json {
        write_json(Path::new(target), &serde_json::json!({ "case": case.name(), "runs": runs }))?;
    }
    Ok(())
}

fn print_solute_bench(runs: &[SoluteBenchRun]) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "{:>3} {:>4} {:>8} {:>9} {:>9} {:>8} {:>10} {:>10} {:>13} {:>13} {:>10} {:>9} {:>15}",
        "D",
        "res",
        "Pe",
        "inlet",
        "particles",
        "steps",
        "wall [s]",
        "quantity",
        "value",
        "reference",
        "rel.err",
        "balance",
        "C/C0 range"
    );
    for r in runs {
        let _ = writeln!(
            out,
            "{:>3} {:>4} {:>8.3} {:>9} {:>9} {:>8} {:>10.3} {:>10} {:>13.6e} {:>13.6e} {:>9.3}% {:>9.1e} {:>7.4}..{:<7.4}",
            r.dimension,
            r.resolution,
            r.peclet,
            r.inlet.unwrap_or("-"),
            r.particles,
            r.steps,
            r.wall_s,
            r.quantity,
            r.value,
            r.reference,
            r.rel_error * 100.0,
            r.solute_balance_error,
            r.min_concentration,
            r.max_concentration
        );
    }
    if let Some(r) = runs.first() {
        let _ = writeln!(out, "case {}, {} thread(s); reference: {}", r.case, r.threads, r.reference_source);
        let _ = writeln!(out, "Pe: {}", r.peclet_definition);
    }
}
