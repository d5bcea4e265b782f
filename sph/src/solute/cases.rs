//! Solute benchmark scenes with exact answers, parametrised by resolution and Péclet number.
//! Fluid and units as the flow cases ([`crate::scene::cases`]): ρ0 = 1 kg/m³, μ = 0.01 Pa·s
//! (ν = 0.01 m²/s), characteristic length 1 m, quintic spline at h = Δx (the scene default).
//! The solute has D_m = ν (Schmidt number 1): the diffusive time b²/D_m the Taylor–Aris cases
//! must outlast is then the viscous time, and neither limits the step (the acoustic one does).
//!
//! - `diffusion-gaussian`: fluid at rest in a periodic box, C = exp(−|x − x_c|²/(2σ0²)); the
//!   variance grows as σ0² + 2 D_m t per axis (ground-truth.md §5.3).
//! - `ogata-banks`: a 2-D column in plug flow at v, step injection; first-type inlet
//!   ([`InletBoundary::Reservoir`]) against Ogata–Banks, flux inlet against Lindstrom et al.
//! - `taylor-aris-plates` / `taylor-aris-tube`: a Gaussian slab released in steady plane /
//!   circular Poiseuille flow (started on the exact profile); the cross-section-averaged
//!   variance grows as 2 D_eff t once t ≫ b²/D_m (ground-truth.md §5.1).

use crate::scene::layout::{layout, SceneError};
use crate::scene::simulate::sim_config;
use crate::scene::spec::{
    DomainSpec, DrivingSpec, FluidSpec, GeometrySpec, OutputSpec, RunSpec, SceneSpec, SolverSpec,
};
use crate::solute::{Injection, InletBoundary, SoluteConfig};
use crate::{Domain, KernelKind, SimConfig, Simulation, SoundSpeed, SphError, WallParticles};

/// Density (kg/m³) of the benchmark fluid.
pub const DENSITY: f64 = 1.0;
/// Dynamic viscosity (Pa·s) of the benchmark fluid.
pub const VISCOSITY: f64 = 0.01;
/// Molecular diffusivity D_m (m²/s) of the benchmark solute (Schmidt number ν/D_m = 1).
pub const DIFFUSIVITY: f64 = 0.01;

/// A solute benchmark case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SoluteCase {
    /// Pure diffusion of a Gaussian.
    DiffusionGaussian,
    /// 1-D column in plug flow with a step at the inlet.
    OgataBanks,
    /// Taylor–Aris dispersion between parallel plates.
    TaylorArisPlates,
    /// Taylor–Aris dispersion in a circular tube.
    TaylorArisTube,
}

/// Names accepted by [`SoluteCase::parse`].
pub const SOLUTE_CASE_NAMES: [&str; 4] =
    ["diffusion-gaussian", "ogata-banks", "taylor-aris-plates", "taylor-aris-tube"];

/// One run of a case: its resolution and Péclet number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoluteRun {
    /// Spatial dimension.
    pub dimension: usize,
    /// Particles across the case's length: σ0/Δx (Gaussian), the column length (Ogata–Banks),
    /// the gap (plates), the diameter (tube).
    pub resolution: usize,
    /// Péclet number asked for: 0 (Gaussian), v L/D_m on the column length (Ogata–Banks),
    /// U b/D_m (plates, b the half-gap), U a/D_m (tube, a the radius).
    pub peclet: f64,
    /// Inlet of the Ogata–Banks runs; `None` for the released plumes.
    pub inlet: Option<InletBoundary>,
}

impl SoluteCase {
    /// Case by name; `None` for an unknown name.
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "diffusion-gaussian" => SoluteCase::DiffusionGaussian,
            "ogata-banks" => SoluteCase::OgataBanks,
            "taylor-aris-plates" => SoluteCase::TaylorArisPlates,
            "taylor-aris-tube" => SoluteCase::TaylorArisTube,
            _ => return None,
        })
    }

    /// The case's name.
    pub fn name(&self) -> &'static str {
        match self {
            SoluteCase::DiffusionGaussian => SOLUTE_CASE_NAMES[0],
            SoluteCase::OgataBanks => SOLUTE_CASE_NAMES[1],
            SoluteCase::TaylorArisPlates => SOLUTE_CASE_NAMES[2],
            SoluteCase::TaylorArisTube => SOLUTE_CASE_NAMES[3],
        }
    }

    /// Resolution used when none is given.
    pub fn default_resolution(&self) -> usize {
        match self {
            SoluteCase::DiffusionGaussian => 4,
            SoluteCase::OgataBanks => 200,
            SoluteCase::TaylorArisPlates => 20,
            SoluteCase::TaylorArisTube => 10,
        }
    }

    /// The runs at one resolution: the Gaussian in 2-D and 3-D; Ogata–Banks at Pe = 10, 100,
    /// 1000 with each inlet; Taylor–Aris at Pe = 5, 10, 20.
    pub fn runs(&self, resolution: usize) -> Vec<SoluteRun> {
        let run = |dimension, peclet, inlet| SoluteRun { dimension, resolution, peclet, inlet };
        match self {
            SoluteCase::DiffusionGaussian => vec![run(2, 0.0, None), run(3, 0.0, None)],
            SoluteCase::OgataBanks => [InletBoundary::Reservoir, InletBoundary::Flux]
                .into_iter()
                .flat_map(|b| [10.0, 100.0, 1000.0].map(|pe| run(2, pe, Some(b))))
                .collect(),
            SoluteCase::TaylorArisPlates => [5.0, 10.0, 20.0].map(|pe| run(2, pe, None)).to_vec(),
            SoluteCase::TaylorArisTube => [5.0, 10.0, 20.0].map(|pe| run(3, pe, None)).to_vec(),
        }
    }

    /// [`Self::runs`] at the Péclet numbers `peclets` instead of the case's own: each of its
    /// dimension and inlet variants at every one, in that order; `None` for the Gaussian, which
    /// has no flow.
    pub fn runs_at_peclet(&self, resolution: usize, peclets: &[f64]) -> Option<Vec<SoluteRun>> {
        if *self == SoluteCase::DiffusionGaussian {
            return None;
        }
        let mut variants = self.runs(resolution);
        variants.dedup_by(|a, b| a.dimension == b.dimension && a.inlet == b.inlet);
        Some(variants.iter().flat_map(|v| peclets.iter().map(move |&peclet| SoluteRun { peclet, ..*v })).collect())
    }
}

/// A released Gaussian: fluid at rest on a periodic lattice of `n` spacings per axis
/// (Δx = `dx`, quintic at h = Δx), C = exp(−|x − x_c|²/(2σ0²)) about the box centre, D_m =
/// `d_m`, the inventory sampled every `sample` seconds. The step is diffusion-limited: ν =
/// D_m/100 and a fixed sound speed D_m/Δx (nothing flows; the acoustic limit 0.25 Δx²/D_m
/// stays above the diffusive 0.1 Δx²/D_m).
pub fn gaussian<const D: usize>(
    n: usize,
    dx: f64,
    sigma0: f64,
    d_m: f64,
    sample: f64,
) -> Result<Simulation<D>, SphError> {
    let l = n as f64 * dx;
    let cfg = SimConfig {
        density: DENSITY,
        viscosity: DENSITY * d_m / 100.0,
        dx,
        kernel: KernelKind::QuinticSpline,
        h_over_dx: 1.0,
        domain: Some(Domain { min: vec![0.0; D], max: vec![l; D], periodic: vec![true; D] }),
        sound_speed: SoundSpeed::Fixed(d_m / dx),
        ..Default::default()
    };
    let mut sim = Simulation::<D>::new(cfg, lattice::<D>([n; D], dx), None)?;
    let centre = 0.5 * l;
    sim.add_solute(SoluteConfig::new(d_m, sample), |x| {
        let r2: f64 = x.iter().map(|v| (v - centre).powi(2)).sum();
        (-r2 / (2.0 * sigma0 * sigma0)).exp()
    })?;
    Ok(sim)
}

/// Particles at (i + ½)Δx on a `dims` lattice, first axis fastest.
fn lattice<const D: usize>(dims: [usize; D], dx: f64) -> Vec<[f64; D]> {
    let total: usize = dims.iter().product();
    (0..total)
        .map(|mut k| {
            std::array::from_fn(|i| {
                let c = k % dims[i];
                k /= dims[i];
                (c as f64 + 0.5) * dx
            })
        })
        .collect()
}

/// Rows across an Ogata–Banks column (periodic y): two kernel supports and two spacings.
pub const COLUMN_ROWS: usize = 8;

/// An Ogata–Banks column: 2-D, `n` spacings along x (length 1 m) and [`COLUMN_ROWS`] across,
/// all periodic, the fluid in plug flow at `v` (m/s), D_m = v·1 m/`peclet`, a step injected at
/// the inlet face through `inlet`, outlet sampled every `sample` seconds.
pub fn column(n: usize, v: f64, peclet: f64, inlet: InletBoundary, sample: f64) -> Result<Simulation<2>, SphError> {
    let dx = 1.0 / n as f64;
    let size = [1.0, COLUMN_ROWS as f64 * dx];
    let cfg = SimConfig {
        density: DENSITY,
        viscosity: VISCOSITY,
        dx,
        kernel: KernelKind::QuinticSpline,
        h_over_dx: 1.0,
        domain: Some(Domain { min: vec![0.0; 2], max: size.to_vec(), periodic: vec![true; 2] }),
        sound_speed: SoundSpeed::Auto { reference_length: Some(1.0), reference_velocity: Some(v) },
        ..Default::default()
    };
    let fluid = lattice::<2>([n, COLUMN_ROWS], dx);
    let vel = vec![[v, 0.0]; fluid.len()];
    let mut sim = Simulation::with_velocities(cfg, fluid, vel, None)?;
    let solute = SoluteConfig { injection: Some(Injection::Step), inlet, ..SoluteConfig::new(v / peclet, sample) };
    sim.add_solute(solute, |_| 0.0)?;
    Ok(sim)
}

/// Which Poiseuille conduit a Taylor–Aris case runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Conduit {
    /// Plates 1 m apart (half-gap b = 0.5 m), 2-D.
    Plates,
    /// A tube of diameter 1 m (radius a = 0.5 m), 3-D.
    Tube,
}

/// A Taylor–Aris set-up: the flow, and the numbers the run is scored with.
pub struct Dispersion<const D: usize> {
    /// The solver at t = 0 on the exact Poiseuille profile with the plume released.
    pub simulation: Simulation<D>,
    /// b (plates) or a (tube), m.
    pub length: f64,
    /// Nominal mean velocity U (m/s) of the profile the run starts on.
    pub mean_velocity: f64,
    /// Centre of the released plume along x (m).
    pub x0: f64,
    /// End of the run (s): 1.5 b²/D_m (plates), a²/D_m (tube).
    pub t_end: f64,
    /// Start of the fit window (s): 0.75 b²/D_m (plates), 0.5 a²/D_m (tube): the slowest
    /// symmetric transverse mode has decayed by e^{−π²·0.75} = 6e-4 (plates) and
    /// e^{−14.68·0.5} = 7e-4 (tube) of its start.
    pub t_fit: f64,
}

/// The Taylor–Aris scene in `conduit` at `resolution` particles across (gap or diameter) and
/// Péclet number `peclet` (on b or a): U = Pe D_m/b, body force balancing the exact profile,
/// a Gaussian slab of σ0 = b (a) about the box middle, D_m = [`DIFFUSIVITY`]. The box is 8
/// final plume widths long (using the exact D_eff to size it), so the tails never meet.
pub fn dispersion<const D: usize>(
    conduit: Conduit,
    resolution: usize,
    peclet: f64,
) -> Result<Dispersion<D>, SceneError> {
    let d_m = DIFFUSIVITY;
    let len = 0.5;
    let u = peclet * d_m / len;
    let nu = VISCOSITY / DENSITY;
    let (t_end, t_fit, d_eff, f, dimension) = match conduit {
        Conduit::Plates => (
            1.5 * len * len / d_m,
            0.75 * len * len / d_m,
            d_m * poresph_analytic::ade::taylor_aris_plates(peclet),
            3.0 * nu * u / (len * len),
            2,
        ),
        Conduit::Tube => (
            len * len / d_m,
            0.5 * len * len / d_m,
            d_m * poresph_analytic::ade::taylor_aris_tube(peclet),
            8.0 * nu * u / (len * len),
            3,
        ),
    };
    let dx = 1.0 / resolution as f64;
    let sigma0 = len;
    let sigma_end = (sigma0 * sigma0 + 2.0 * d_eff * t_end).sqrt();
    let along = (8.0 * sigma_end / dx).ceil() * dx;
    let (size, periodic, geometry) = match conduit {
        Conduit::Plates => (
            vec![along, 1.0],
            vec![true, false],
            GeometrySpec::Plates { gap: 1.0, top_velocity: None, bottom_velocity: None },
        ),
        Conduit::Tube => (vec![along, 1.0, 1.0], vec![true, false, false], GeometrySpec::Tube { radius: len }),
    };
    let spec = SceneSpec {
        name: None,
        dimension,
        resolution: resolution as f64,
        domain: DomainSpec { size, periodic },
        fluid: FluidSpec { density: DENSITY, viscosity: VISCOSITY },
        driving: DrivingSpec { body_force: f },
        geometry,
        run: RunSpec::default(),
        output: OutputSpec::default(),
        solver: SolverSpec::default(),
    };
    let config = sim_config(&spec);
    let lay = layout::<D>(&spec, config.kernel.support_radius(config.h_over_dx))?;
    let fluid = lay.seeding.fluid.clone();
    let vel: Vec<[f64; D]> = fluid
        .iter()
        .map(|p| {
            // Offsets from the conduit's axis (plates: y = 0.5; tube: y = z = 0.5).
            let r2: f64 = (1..D).map(|k| (p[k] - 0.5).powi(2)).sum();
            let mut v = [0.0; D];
            v[0] = match conduit {
                Conduit::Plates => 1.5 * u * (1.0 - r2 / (len * len)),
                Conduit::Tube => 2.0 * u * (1.0 - r2 / (len * len)),
            };
            v
        })
        .collect();
    let walls = lay.seeding.walls.clone().map(|positions| WallParticles {
        positions,
        velocities: None,
        mirror: lay.seeding.wall_mirror.clone(),
    });
    let mut simulation = Simulation::with_velocities(config, fluid, vel, walls)?;
    let x0 = 0.5 * along;
    simulation.add_solute(SoluteConfig::new(d_m, t_end / 200.0), |p| {
        (-(p[0] - x0).powi(2) / (2.0 * sigma0 * sigma0)).exp()
    })?;
    Ok(Dispersion { simulation, length: len, mean_velocity: u, x0, t_end, t_fit })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_at_peclet_keep_each_variant_in_order() {
        let r = SoluteCase::OgataBanks.runs_at_peclet(50, &[7.0]).unwrap();
        let inlets: Vec<_> = r.iter().map(|r| r.inlet).collect();
        assert_eq!(inlets, [Some(InletBoundary::Reservoir), Some(InletBoundary::Flux)]);
        assert!(r.iter().all(|r| (r.dimension, r.resolution, r.peclet) == (2, 50, 7.0)));
        let t = SoluteCase::TaylorArisTube.runs_at_peclet(8, &[5.0, 15.0]).unwrap();
        let got: Vec<_> = t.iter().map(|r| (r.dimension, r.resolution, r.peclet, r.inlet)).collect();
        assert_eq!(got, [(3, 8, 5.0, None), (3, 8, 15.0, None)]);
        assert!(SoluteCase::DiffusionGaussian.runs_at_peclet(4, &[1.0]).is_none());
    }
}
