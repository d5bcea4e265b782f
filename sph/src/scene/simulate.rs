//! From a scene to a running solver: the [`SimConfig`] a scene implies, the [`Simulation`] on
//! its seeded particles, and the stopping rule.

use super::layout::{layout, Layout, SceneError};
use super::spec::{SceneSpec, SoundSpeedRule, SoundSpeedSpec};
use crate::{Domain, SimConfig, Simulation, SoundSpeed, SteadyRule, StopRule, WallParticles};

/// Safety limit on steps when a scene gives neither `run.max_steps` nor `run.max_time`.
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000;

/// The solver configuration of a scene: fluid, body force along x, Δx, kernel, the box (min 0,
/// max = size) and the sound speed of [`sound_speed`]; the run's stop rule is [`stop_rule`].
pub fn sim_config(spec: &SceneSpec) -> SimConfig {
    let d = spec.dimension;
    let mut body_force = vec![0.0; d];
    body_force[0] = spec.driving.body_force;
    SimConfig {
        density: spec.fluid.density,
        viscosity: spec.fluid.viscosity,
        body_force: Some(body_force),
        dx: spec.spacing(),
        h_over_dx: spec.solver.h_over_dx,
        kernel: spec.solver.kernel,
        domain: Some(Domain {
            min: vec![0.0; d],
            max: spec.domain.size.clone(),
            periodic: spec.domain.periodic.clone(),
        }),
        sound_speed: sound_speed(spec),
        target_density_variation: spec.solver.target_density_variation,
        ..Default::default()
    }
}

/// The solver's sound-speed choice for the scene's rule, with L = L_char: `step-matched` is the
/// core's automatic choice (Morris's bound raised to the viscous-free value), `morris` its bound
/// alone, a number is fixed.
pub fn sound_speed(spec: &SceneSpec) -> SoundSpeed {
    let reference_length = Some(spec.characteristic_length());
    match spec.solver.sound_speed {
        SoundSpeedSpec::Fixed(c) => SoundSpeed::Fixed(c),
        SoundSpeedSpec::Rule(SoundSpeedRule::StepMatched) => {
            SoundSpeed::Auto { reference_length, reference_velocity: None }
        }
        SoundSpeedSpec::Rule(SoundSpeedRule::Morris) => {
            SoundSpeed::Morris { reference_length, reference_velocity: None }
        }
    }
}

/// Steady state (tolerance from the scene, the solver's default window) or the scene's step /
/// time limit; [`DEFAULT_MAX_STEPS`] when neither limit is given.
pub fn stop_rule(spec: &SceneSpec) -> StopRule {
    // Without any limit a scene that never settles would run forever.
    let max_steps = match (spec.run.max_steps, spec.run.max_time) {
        (None, None) => Some(DEFAULT_MAX_STEPS),
        (s, _) => s,
    };
    StopRule {
        end_time: spec.run.max_time,
        max_steps,
        steady: spec.run.stop_at_steady.then_some(SteadyRule {
            tolerance: spec.run.steady_tolerance,
            window: None,
            extrapolate: false,
            statistical: None,
        }),
    }
}

/// A scene ready to run: its particles and reference, and the solver built on them.
pub struct Prepared<const D: usize> {
    /// Box, seeding and reference permeability.
    pub layout: Layout<D>,
    /// The solver, at t = 0.
    pub simulation: Simulation<D>,
}

/// Validates `spec`, seeds it (walls `ceil(support/Δx)` layers deep for the scene's kernel)
/// and builds the solver. `D` must equal `spec.dimension`.
pub fn prepare<const D: usize>(spec: &SceneSpec) -> Result<Prepared<D>, SceneError> {
    spec.validate()?;
    let config = sim_config(spec);
    let support = config.kernel.support_radius(config.h_over_dx);
    let layout = layout::<D>(spec, support)?;
    let walls = layout.seeding.walls.clone().map(|positions| WallParticles {
        positions,
        velocities: layout.wall_velocities.clone(),
        mirror: layout.seeding.wall_mirror.clone(),
    });
    let simulation = Simulation::<D>::new(config, layout.seeding.fluid.clone(), walls)?;
    Ok(Prepared { layout, simulation })
}
