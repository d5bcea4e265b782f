//! Passive solute on the SPH particles: diffusion against exact solutions, the inlet/outlet
//! rules, the solute balance, the discrete maximum principle and the stiff cases. Tolerances
//! are stated at each assertion; full resolutions are benches (`poresph sph bench
//! diffusion-gaussian | ogata-banks | taylor-aris-plates | taylor-aris-tube`).

mod common;

use common::plates_2d;
use poresph_sph::{
    Domain, DtLimit, Injection, KernelKind, SimConfig, Simulation, SoluteConfig, SoundSpeed, StopRule, WallParticles,
};
use std::ops::ControlFlow;

/// Plane Poiseuille channel, gap 1 m (half-gap b = 0.5 m), `n` particles across and `along`
/// along x, ρ0 = 1, ν = 0.01 m²/s, quintic at h = Δx, started on the exact profile of mean
/// velocity `u` (m/s).
fn channel(n: usize, along: usize, u: f64) -> Simulation<2> {
    let dx = 1.0 / n as f64;
    let nu = 0.01;
    let cfg = SimConfig {
        density: 1.0,
        viscosity: nu,
        dx,
        kernel: KernelKind::QuinticSpline,
        h_over_dx: 1.0,
        body_force: Some(vec![12.0 * nu * u, 0.0]),
        domain: Some(Domain { min: vec![0.0; 2], max: vec![along as f64 * dx, 1.0], periodic: vec![true, false] }),
        sound_speed: SoundSpeed::Auto { reference_length: Some(1.0), reference_velocity: None },
        ..Default::default()
    };
    let (fluid, walls, _) = plates_2d(n, along, 3, dx);
    let vel = fluid.iter().map(|p| [6.0 * u * p[1] * (1.0 - p[1]), 0.0]).collect();
    Simulation::with_velocities(
        cfg,
        fluid,
        vel,
        Some(WallParticles { positions: walls, velocities: None, mirror: None }),
    )
    .unwrap()
}

/// Fluid at rest for a diffusion run (ρ0 = 1, quintic at h = Δx): ν = D_m/100 and the sound
/// speed D_m/Δx keep the acoustic and viscous limits above the diffusive 0.1 Δx²/D_m, so the
/// step is diffusion-limited.
fn at_rest(dx: f64, d_m: f64, domain: Domain) -> SimConfig {
    SimConfig {
        density: 1.0,
        viscosity: d_m / 100.0,
        dx,
        kernel: KernelKind::QuinticSpline,
        h_over_dx: 1.0,
        domain: Some(domain),
        sound_speed: SoundSpeed::Fixed(d_m / dx),
        ..Default::default()
    }
}

/// Runs to `t` (s after now), checking after every step that C/C0 stays in [lo, hi] up to
/// round-off (1e-12: the updates are convex combinations, computed in f64).
fn run_in_range(sim: &mut Simulation<2>, t: f64, lo: f64, hi: f64) -> Vec<DtLimit> {
    let mut limits = Vec::new();
    let stop = StopRule { end_time: Some(sim.time() + t), max_steps: None, steady: None };
    sim.run_observed(stop, |sim, st| {
        limits.push(st.dt_limit);
        for &c in sim.solute().unwrap().concentrations() {
            assert!(c >= lo - 1e-12 && c <= hi + 1e-12, "C/C0 = {c} outside [{lo}, {hi}] at step {}", st.step);
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    limits
}

fn balance(sim: &Simulation<2>, initial: f64) -> f64 {
    let s = sim.solute().unwrap();
    (s.inventory() - (initial + s.injected() - s.outflow())).abs() / (initial + s.injected()).max(1e-300)
}

/// σ² = σ0² + 2 D_m t (ground-truth.md §5.3), σ0 = 4h, 2-D, quintic at h = Δx, until the
/// variance doubles. The 1 % on D_m; the operator's own lattice factor predicts
/// +0.073 % (Kernel::lattice_viscous_factor / σ0Δx²), met to 1e-4 (the periodic images' tails
/// Ogata–Banks (first-type inlet through the reservoir strip) and the flux-inlet solution
/// (Lindstrom et al.) on a 100-particle column at Pe = vL/D = 100: the 2 % L2. The
/// Taylor–Aris between plates at Pe_b = 10 with 10 particles across the gap: the 5 %
/// Pe = U b/D_m = 1e4 with a step through the flux inlet: advection-dominated, the inlet value
/// enters a fluid at 0. No negative concentration and no overshoot above the inlet value at
/// any step (the convex update), and the solute balance closes to round-off.
#[test]
fn advection_dominated_step_stays_between_zero_and_the_inlet_value() {
    let u = 1e-3;
    let mut sim = channel(10, 40, u);
    let d_m = u * 0.5 / 1e4;
    let cfg = SoluteConfig { injection: Some(Injection::Step), ..SoluteConfig::new(d_m, 0.5) };
    sim.add_solute(cfg, |_| 0.0).unwrap();
    // 400 s: the front at the centre line (1.5 U) gets 0.6 m = 6 Δx into the box.
    let limits = run_in_range(&mut sim, 400.0, 0.0, 1.0);
    let s = sim.solute().unwrap();
    assert!(s.injected() > 0.0, "nothing entered");
    assert!(balance(&sim, 0.0) < 1e-12, "{}", balance(&sim, 0.0));
    assert!(!limits.contains(&DtLimit::Diffusive));
}

/// D_m = 0: pure advection. No diffusion stage runs, so every particle keeps exactly the value
/// it entered with (0 or 1), and the diffusive limit never binds.
#[test]
fn pure_advection_carries_values_unchanged() {
    let mut sim = channel(10, 40, 1e-3);
    let cfg = SoluteConfig { injection: Some(Injection::Step), ..SoluteConfig::new(0.0, 0.5) };
    sim.add_solute(cfg, |_| 0.0).unwrap();
    let limits = run_in_range(&mut sim, 600.0, 0.0, 1.0);
    let c = sim.solute().unwrap().concentrations();
    assert!(c.iter().all(|&v| v == 0.0 || v == 1.0));
    assert!(c.contains(&1.0));
    assert!(!limits.contains(&DtLimit::Diffusive));
}

/// A pulse shorter than one step (a tenth of it) into the settled channel flow: each stream
/// tube's particle whose passage window (Δx/u about its crossing) overlaps the pulse takes its
/// share, so the solute entering is the mass flux times the duration, m Σ_i u_i / L · τ (the
/// periodic box's flux; 1e-3 covers the rows' speed changes over the window), and the
/// balance closes.
#[test]
fn pulse_shorter_than_a_step_injects_flux_times_duration() {
    let u = 1e-2;
    let mut sim = channel(10, 40, u);
    // Settle the SPH's own profile: 3 viscous times b²/ν.
    sim.run(StopRule { end_time: Some(75.0), max_steps: None, steady: None }, |_| {}).unwrap();
    let tau = 0.1 * sim.time_step_limits().dt();
    let flux = sim.particle_mass() * sim.fluid_velocities().iter().map(|v| v[0]).sum::<f64>() / 4.0;
    let cfg = SoluteConfig { injection: Some(Injection::Pulse { duration: tau }), ..SoluteConfig::new(1e-4, 0.5) };
    sim.add_solute(cfg, |_| 0.0).unwrap();
    // The slowest row (0.285 U at Δx/2 from a wall) crosses within Δx/(0.285 U) = 35 s.
    let stop = StopRule { end_time: Some(sim.time() + 40.0), max_steps: None, steady: None };
    sim.run(stop, |_| {}).unwrap();
    let s = sim.solute().unwrap();
    eprintln!("pulse τ = {tau:.3e} s: injected {:.6e}, flux × τ {:.6e}", s.injected(), flux * tau);
    assert!((s.injected() / (flux * tau) - 1.0).abs() < 1e-3, "{} vs {}", s.injected(), flux * tau);
    assert!(s.concentrations().iter().all(|&c| (0.0..=1.0).contains(&c)));
    assert!(balance(&sim, 0.0) < 1e-12);
}

/// With an inlet the face is closed to diffusion: fluid at rest (no crossing), C = 1 in the
/// first half of the box. The particles just upstream of the face (x near L) get no solute
/// from those just downstream (x near 0), while without an inlet the face is an ordinary
/// periodic one and they do.
#[test]
fn no_diffusive_flux_crosses_the_inlet_face() {
    let near_face = |with_inlet: bool| {
        let mut sim = channel(10, 40, 1e-9);
        let mut cfg = SoluteConfig::new(1e-2, 1.0);
        if with_inlet {
            cfg.injection = Some(Injection::Step);
        }
        sim.add_solute(cfg, |x| if x[0] < 2.0 { 1.0 } else { 0.0 }).unwrap();
        sim.run(StopRule { end_time: Some(2.0), max_steps: None, steady: None }, |_| {}).unwrap();
        let s = sim.solute().unwrap();
        let at_end = sim.fluid_positions().iter().zip(s.concentrations()).filter(|(p, _)| p[0] > 3.9);
        at_end.map(|(_, &c)| c).fold(0.0, f64::max)
    };
    let (closed, open) = (near_face(true), near_face(false));
    eprintln!("max C/C0 within Δx upstream of the face: closed {closed:.2e}, open {open:.2e}");
    // √(D t) = 0.14 m = 1.4 Δx: through an open face the first column gets ~30 %.
    assert!(open > 0.1, "{open}");
    // Closed: only what diffused the long way round, 2 m through a fluid at rest: erfc(7) ~ 4e-23.
    assert!(closed < 1e-12, "{closed}");
}

/// A time-step factor beyond the convexity bound: C_d = 0.5 with the diffusive limit binding
/// (w² Σ_j K_ij = 2.76 on the 2-D quintic lattice, so 0.5 × 2.76 > 1). The stage sub-cycles
/// and the maximum principle still holds; at the default C_d = 0.1 it never sub-cycles.
#[test]
fn a_step_beyond_the_convexity_bound_is_sub_cycled() {
    for (cfl, want_substeps) in [(0.5, true), (0.1, false)] {
        let mut sim = channel(10, 40, 1e-4);
        let cfg = SoluteConfig { injection: Some(Injection::Step), cfl, ..SoluteConfig::new(1.0, 0.01) };
        sim.add_solute(cfg, |x| if x[1] < 0.5 { 1.0 } else { 0.0 }).unwrap();
        let limits = run_in_range(&mut sim, 0.05, 0.0, 1.0);
        assert!(limits[..limits.len() - 1].iter().all(|&l| l == DtLimit::Diffusive));
        let sub = sim.solute().unwrap().substeps();
        assert_eq!(sub > 0, want_substeps, "C_d {cfl}: {sub} sub-steps");
    }
}

/// Tracers (D_m = 0, channel flow started on the exact profile): each path runs from the
/// inlet face to the outlet face, its travel time is the box length over the tracer's own
/// speed (rows keep their speed in plane flow; 1 % covers the drift of the SPH profile from the
/// exact one it starts on), and the flux-weighted sample's mean travel time is L/ū =
/// V_pore/Q within 3 % (40 tracers on 10 rows: the quantile picks weight each row to ±½
/// tracer). The run lasts 6 L/U: the slowest row (0.285 U, Δx/2 from a wall) starts up to
/// 1.2 m = 0.6 L upstream of the face and then needs 3.5 L/U.
#[test]
fn tracer_paths_and_travel_times() {
    let u = 0.1;
    let mut sim = channel(10, 20, u);
    let l = 2.0;
    let cfg = SoluteConfig { paths: 40, ..SoluteConfig::new(0.0, 1.0) };
    sim.add_solute(cfg, |_| 0.0).unwrap();
    sim.run(StopRule { end_time: Some(6.0 * l / u), max_steps: None, steady: None }, |_| {}).unwrap();
    let s = sim.solute().unwrap();
    let paths = s.paths();
    assert!(paths.len() >= 30, "{} tracers", paths.len());
    let ids = sim.fluid_ids();
    let mut times = Vec::new();
    for p in paths {
        let t = p.travel_time().unwrap_or_else(|| panic!("tracer {} has not arrived", p.particle));
        let slot = ids.iter().position(|&i| i == p.particle).unwrap();
        let speed = sim.fluid_velocities()[slot][0];
        assert!((t * speed / l - 1.0).abs() < 0.01, "tracer {}: {t} s at {speed} m/s", p.particle);
        let (first, last) = (p.points.first().unwrap(), p.points.last().unwrap());
        assert!(first.1[0].abs() < 1e-12 && (last.1[0] - l).abs() < 1e-12, "path {first:?} .. {last:?}");
        assert!(p.points.windows(2).all(|w| w[1].0 >= w[0].0 && w[1].1[0] >= w[0].1[0] - 1e-9));
        times.push(t);
    }
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    let ubar = sim.fluid_velocities().iter().map(|v| v[0]).sum::<f64>() / sim.fluid_len() as f64;
    eprintln!("{} tracers: mean travel time {mean:.4} s, L/ū = {:.4} s", times.len(), l / ubar);
    assert!((mean * ubar / l - 1.0).abs() < 0.03, "{mean} vs {}", l / ubar);
}

/// σ² = σ0² + 2 D_m t per axis (ground-truth.md §5.3) for a Gaussian of σ0 = 4h released in
/// fluid at rest (2-D periodic lattice, quintic at h = Δx), run until the variance doubles in
/// a box of ±4.5 final widths. The 1 % on D_m; the operator's own lattice factor
/// (Kernel::lattice_viscous_factor / σ0Δx² = 1.000732) is met to 1e-4 (the periodic images'
/// tails). Solute conserved to round-off (1e-12 relative over 80 steps); Pe = 0, so every step
/// but the last (shortened to the end time) is diffusion-limited.
#[test]
fn gaussian_spreads_at_the_molecular_diffusivity() {
    let (dx, d_m) = (0.01, 0.01);
    let sigma0 = 4.0 * dx;
    let n = 51;
    let l = n as f64 * dx;
    let cfg = at_rest(dx, d_m, Domain { min: vec![0.0; 2], max: vec![l; 2], periodic: vec![true; 2] });
    let fluid: Vec<[f64; 2]> = (0..n * n).map(|k| [((k % n) as f64 + 0.5) * dx, ((k / n) as f64 + 0.5) * dx]).collect();
    let mut sim = Simulation::new(cfg, fluid, None).unwrap();
    let c = 0.5 * l;
    sim.add_solute(SoluteConfig::new(d_m, 1.0), |x| {
        (-((x[0] - c).powi(2) + (x[1] - c).powi(2)) / (2.0 * sigma0 * sigma0)).exp()
    })
    .unwrap();
    let var = |sim: &Simulation<2>| (0..2).map(|k| sim.solute_moments(k, c).unwrap().variance).sum::<f64>() / 2.0;
    let (v0, m0) = (var(&sim), sim.solute().unwrap().inventory());
    let t = sigma0 * sigma0 / (2.0 * d_m);
    let limits = run_in_range(&mut sim, t, 0.0, 1.0);
    let d = (var(&sim) - v0) / (2.0 * t);
    eprintln!("Gaussian σ0 = 4h: D/D_m − 1 = {:+.4} %", (d / d_m - 1.0) * 100.0);
    assert!((d / d_m - 1.0).abs() < 0.01, "{d}");
    assert!((d / d_m - 1.000732).abs() < 1e-4, "{d}");
    assert!(balance(&sim, m0) < 1e-12, "{}", balance(&sim, m0));
    assert!(limits[..limits.len() - 1].iter().all(|&l| l == DtLimit::Diffusive));
}

/// Fluid at rest in a channel `n` particles across (gap n Δx, Δx = 1 m), periodic along x
/// (`along` columns) and, in 3-D, walled on both cross axes (a square duct); 3 wall layers
/// (the quintic's support at h = Δx). C/C0 = 1 + ½ cos(k x), k = 2π/L: the axial mode decays as
/// exp(−D k² t) with D = D_m whatever the section (the walls carry no flux).
fn axial_mode_in_a_gap<const D: usize>(n: usize, along: usize) -> (Simulation<D>, f64) {
    let (dx, d_m) = (1.0, 1.0);
    let l = along as f64 * dx;
    let mut max = vec![l; D];
    let mut periodic = vec![false; D];
    periodic[0] = true;
    max[1..].fill(n as f64 * dx);
    let cfg = at_rest(dx, d_m, Domain { min: vec![0.0; D], max, periodic });
    let layers = 3i64;
    let (mut fluid, mut walls) = (Vec::new(), Vec::new());
    let cross = (-layers..n as i64 + layers).collect::<Vec<_>>();
    let side: Vec<Vec<i64>> = if D == 2 {
        cross.iter().map(|&j| vec![j]).collect()
    } else {
        cross.iter().flat_map(|&j| cross.iter().map(move |&k| vec![j, k])).collect()
    };
    for i in 0..along {
        for s in &side {
            let mut x = [0.0; D];
            x[0] = (i as f64 + 0.5) * dx;
            for (a, &j) in s.iter().enumerate() {
                x[a + 1] = (j as f64 + 0.5) * dx;
            }
            if s.iter().all(|&j| (0..n as i64).contains(&j)) {
                fluid.push(x)
            } else {
                walls.push(x)
            }
        }
    }
    let mut sim =
        Simulation::new(cfg, fluid, Some(WallParticles { positions: walls, velocities: None, mirror: None })).unwrap();
    let k = 2.0 * std::f64::consts::PI / l;
    sim.add_solute(SoluteConfig::new(d_m, 1.0), |x| 1.0 + 0.5 * (k * x[0]).cos()).unwrap();
    (sim, k)
}

/// Amplitude of the cos(k x) mode of C/C0 (least squares over the particles).
fn mode_amplitude<const D: usize>(sim: &Simulation<D>, k: f64) -> f64 {
    let c = sim.solute().unwrap().concentrations();
    let (mut num, mut den) = (0.0, 0.0);
    for (x, &ci) in sim.fluid_positions().iter().zip(c) {
        let e = (k * x[0]).cos();
        num += ci * e;
        den += e * e;
    }
    num / den
}

/// Axial diffusion in gaps 2 to 4 particles across (2-D plates) and in a 2 × 2 duct (3-D): the
/// mode decays at D = D_m, within 1 %. Why 1 %: the zero-gradient mirror gives the section-
/// averaged operator the open lattice's axial second moment exactly on a lattice (see
/// `solute::diffusion`), whose own factor is +0.08 % (quintic, h = Δx); k h = 0.16 adds
/// −(kh)² ⟨ξ⁴⟩/(12 ⟨ξ²⟩) ≈ −0.1 %, and the rows' small differences in D across the section
/// relax within n²/D_m ≪ 1/(D_m k²). A kernel truncated at the walls (no wall partners) gives
/// D/D_m = 0.771 at two particles across (2-D), so the test separates the two. The solute is conserved to
/// round-off (1e-12 relative over the run): no flux into the walls.
#[test]
fn axial_diffusion_in_a_narrow_gap_is_the_molecular_one() {
    fn check<const D: usize>(n: usize) {
        let (mut sim, k) = axial_mode_in_a_gap::<D>(n, 40);
        let (a0, m0) = (mode_amplitude(&sim, k), sim.solute().unwrap().inventory());
        let t = 0.5 / (k * k);
        sim.run(StopRule { end_time: Some(t), max_steps: None, steady: None }, |_| {}).unwrap();
        let d = -(mode_amplitude(&sim, k) / a0).ln() / (k * k * t);
        let drift = (sim.solute().unwrap().inventory() / m0 - 1.0).abs();
        eprintln!("{D}-D, {n} across: D/D_m − 1 = {:+.3} %, inventory drift {drift:.1e}", (d - 1.0) * 100.0);
        assert!((d - 1.0).abs() < 0.01, "{D}-D, {n} across: D/D_m = {d}");
        assert!(drift < 1e-12, "{D}-D, {n} across: inventory drift {drift}");
    }
    for n in 2..=4 {
        check::<2>(n);
    }
    check::<3>(2);
}

/// A 2-D comb: a channel 4 particles across (Δx = 1 m), periodic along x (24 columns), with a
/// dead-end cavity 8 × 6 above it joined by a neck 2 wide and 2 long; walls fill the rest of
/// the box 3 layers beyond the fluid. Driven from rest by a body force for ū ≈ 0.05 m/s in the
/// channel (ν = 0.5 m²/s), a step injected through the x face at D_m = ū b/Pe (b = 2 m).
fn comb(pe: f64) -> (Simulation<2>, impl Fn(&[f64; 2]) -> bool) {
    let (nx, u, nu) = (24usize, 0.05, 0.5);
    let cavity = |p: &[f64; 2]| p[1] > 6.0;
    let fluid_at =
        |x: f64, y: f64| y < 4.0 || ((11.0..13.0).contains(&x) && y < 6.0) || ((8.0..16.0).contains(&x) && y < 12.0);
    let (mut fluid, mut walls) = (Vec::new(), Vec::new());
    for i in 0..nx {
        for j in -3i32..15 {
            let p = [i as f64 + 0.5, j as f64 + 0.5];
            if p[1] > 0.0 && fluid_at(p[0], p[1]) {
                fluid.push(p)
            } else {
                walls.push(p)
            }
        }
    }
    let cfg = SimConfig {
        density: 1.0,
        viscosity: nu,
        dx: 1.0,
        kernel: KernelKind::QuinticSpline,
        h_over_dx: 1.0,
        body_force: Some(vec![12.0 * nu * u / 16.0, 0.0]),
        domain: Some(Domain { min: vec![0.0; 2], max: vec![nx as f64, 12.0], periodic: vec![true, false] }),
        sound_speed: SoundSpeed::Auto { reference_length: Some(4.0), reference_velocity: None },
        ..Default::default()
    };
    let mut sim =
        Simulation::new(cfg, fluid, Some(WallParticles { positions: walls, velocities: None, mirror: None })).unwrap();
    let cfg = SoluteConfig { injection: Some(Injection::Step), ..SoluteConfig::new(u * 2.0 / pe, 24.0) };
    sim.add_solute(cfg, |_| 0.0).unwrap();
    (sim, cavity)
}

/// An image rich in dead ends, at Pe 10 and 1e4: stable over two pore volumes (24 m / ū each)
/// of a step, the flow starting from rest. C/C0 stays in [0, 1] at every step (the convex
/// update; the walls' mirror values are convex combinations too), the solute balance closes
/// to round-off (1e-12: no solute enters the walls), and at Pe 10 solute reaches the cavity
/// off the flow path (through the neck; measured mean C/C0 there 0.34 at Pe 10, 0.15 at Pe 1e4,
/// carried by the eddy the start-up flow drives in it).
#[test]
fn a_comb_of_dead_ends_is_stable_and_conservative() {
    for pe in [10.0, 1e4] {
        let (mut sim, cavity) = comb(pe);
        run_in_range(&mut sim, 2.0 * 24.0 / 0.05, 0.0, 1.0);
        let s = sim.solute().unwrap();
        let c_cavity = sim.fluid_positions().iter().zip(s.concentrations()).filter(|(p, _)| cavity(p));
        let (sum, n) = c_cavity.fold((0.0, 0), |(a, n), (_, &c)| (a + c, n + 1));
        eprintln!(
            "comb, Pe {pe}: injected {:.3e}, balance {:.1e}, cavity mean C/C0 {:.2e}",
            s.injected(),
            balance(&sim, 0.0),
            sum / n as f64
        );
        assert!(s.injected() > 0.0 && n > 0);
        assert!(balance(&sim, 0.0) < 1e-12, "Pe {pe}: {}", balance(&sim, 0.0));
        if pe < 100.0 {
            assert!(sum > 0.0, "no solute reached the cavity");
        }
    }
}
