//! What the seed's ∇²W viscosity (eq. 9) does compared with Morris's first-derivative form:
//! a decaying shear wave u_x = U sin(2πy/L) in a periodic box (exact: amplitude
//! U·exp(−ν(2π/L)²t)), on a perfect lattice.
//! (A jittered lattice is no use here: the pressure-driven relaxation of the jitter swamps the
//! shear wave.)

use poresph_sph::{Domain, KernelKind, SimConfig, Simulation, SoundSpeed, StopRule, ViscosityModel};
use std::f64::consts::PI;

const N: usize = 24;
const DX: f64 = 1e-4;
const NU: f64 = 1e-6;
const U: f64 = 1e-4;

struct Decay {
    /// Measured amplitude over the exact one at t_end, minus 1.
    amplitude_error: f64,
}

fn shear_wave(kernel: KernelKind, h_over_dx: f64, model: ViscosityModel) -> Decay {
    let l = N as f64 * DX;
    let k = 2.0 * PI / l;
    let mut pos = Vec::new();
    for j in 0..N {
        for i in 0..N {
            pos.push([(i as f64 + 0.5) * DX, (j as f64 + 0.5) * DX]);
        }
    }
    let vel: Vec<[f64; 2]> = pos.iter().map(|p| [U * (k * p[1]).sin(), 0.0]).collect();
    let cfg = SimConfig {
        density: 1000.0,
        viscosity: NU * 1000.0,
        dx: DX,
        kernel,
        h_over_dx,
        viscosity_model: model,
        domain: Some(Domain { min: vec![0.0, 0.0], max: vec![l, l], periodic: vec![true, true] }),
        sound_speed: SoundSpeed::Auto { reference_length: Some(l), reference_velocity: Some(U) },
        ..Default::default()
    };
    let mut sim = Simulation::with_velocities(cfg, pos, vel, None).unwrap();
    // A quarter of the e-folding time: amplitude e^{-1/4}, many steps, little nonlinearity.
    let t_end = 0.25 / (NU * k * k);
    sim.run(StopRule { end_time: Some(t_end), max_steps: None, steady: None }, |_| {}).unwrap();
    let (p, v) = (sim.fluid_positions(), sim.fluid_velocities());
    let n = p.len() as f64;
    let amp = 2.0 / n * p.iter().zip(v).map(|(x, u)| u[0] * (k * x[1]).sin()).sum::<f64>();
    Decay { amplitude_error: amp / (U * (-0.25f64).exp()) - 1.0 }
}

/// One table, printed: amplitude error at νk²t = ¼ for each kernel and model on the perfect
/// lattice (24 Δx per wavelength). Measured (01:30 UTC), Morris / ∇²W:
/// Wendland h=1.3: +1.11 % / −1.41 %; cubic h=1.3: −0.03 % / −2.28 %; quintic h=1: +0.19 % /
/// +0.49 %; cosine h=2.6 Δx (support): +0.60 % / +3.86 %.
/// Checks: (1) Morris is within 1.5 % for every kernel (a wrong factor in the operator would
/// show as tens of percent); (2) with the cubic spline (W'' jumps at q = 1) and the cosine
/// kernel (∇²W has a 1/r singularity from W'(0) ≠ 0) the ∇²W form errs over 3× more than
/// Morris — what the seed's eq. 9 does.
#[test]
fn laplacian_w_viscosity_errs_more_than_morris_for_rough_kernels() {
    let mut table = Vec::new();
    for kernel in [KernelKind::WendlandC2, KernelKind::CubicSpline, KernelKind::QuinticSpline, KernelKind::Cosine] {
        let h = match kernel {
            KernelKind::Cosine => 2.6,
            KernelKind::QuinticSpline => 1.0,
            _ => 1.3,
        };
        let m = shear_wave(kernel, h, ViscosityModel::Morris).amplitude_error;
        let l = shear_wave(kernel, h, ViscosityModel::LaplacianW).amplitude_error;
        eprintln!("{kernel:?} h/dx={h}: Morris {:+.3} %, LaplacianW {:+.3} %", m * 100.0, l * 100.0);
        assert!(m.abs() < 0.015, "{kernel:?} Morris {m}");
        table.push((kernel, m, l));
    }
    for (kernel, m, l) in table {
        if matches!(kernel, KernelKind::CubicSpline | KernelKind::Cosine) {
            assert!(l.abs() > 3.0 * m.abs(), "{kernel:?}: ∇²W {l} vs Morris {m}");
        }
    }
}
