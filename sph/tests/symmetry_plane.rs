//! A symmetry (mirror) face of the box: half a plane Poiseuille channel, no-slip wall at
//! y = a and mirror plane at y = a + H, must carry exactly the lower half of the full
//! channel of width 2H: u(y') = f/(2ν) y'(2H − y'), y' = y − a, so the box permeability is
//! k = H³/(3 Y) for a box of height Y (superficial velocity over the box).

mod common;

use common::max_profile_error;
use poresph_sph::scene::geometry::Plates;
use poresph_sph::scene::{seed, PoreSpace};
use poresph_sph::{Domain, KernelKind, SimConfig, Simulation, SoundSpeed, StopRule, WallParticles};

#[test]
fn mirror_face_gives_the_half_channel_of_plane_poiseuille() {
    // Morris's fluid and force; H = 0.5 mm resolved by 10 particles (the full channel of
    // width 2H by 20, the resolution of the 1 % Poiseuille tests).
    let (nu, f, h) = (1e-6, 1e-4, 0.5e-3);
    let n = 10;
    let dx = h / n as f64;
    let a = 3.0 * dx; // solid slab below the channel inside the box, mirrored at y = 0
    let size = [6.0 * dx, h + a];
    let domain = Domain::new(size, [true, false]).unwrap();
    let plates = Plates { normal: 1, lo: a, hi: 1.0 };
    let space = PoreSpace::new(domain, &plates).with_mirror_faces([false, true]);
    let seeding = seed(&space, dx, 3.0 * dx).unwrap();
    assert_eq!(seeding.fluid.len(), 6 * n);
    let mirror = seeding.wall_mirror.clone().expect("the top face has mirror particles");
    let walls = seeding.walls.clone().unwrap();
    // Three mirror layers above y = a + H, three solid layers below y = a, and the solid slab's
    // reflection below y = 0 lies deeper than the support: nothing there.
    assert_eq!(mirror.iter().filter(|&&m| m == 2).count(), 3 * 6);
    assert_eq!(walls.len(), 2 * 3 * 6);
    assert!(walls.iter().zip(&mirror).all(|(p, &m)| (m == 2) == (p[1] > size[1])));

    let cfg = SimConfig {
        density: 1000.0,
        viscosity: 1e-3,
        dx,
        kernel: KernelKind::QuinticSpline,
        h_over_dx: 1.0,
        body_force: Some(vec![f, 0.0]),
        domain: Some(Domain { min: vec![0.0, 0.0], max: size.to_vec(), periodic: vec![true, false] }),
        sound_speed: SoundSpeed::Auto { reference_length: Some(2.0 * h), reference_velocity: None },
        ..Default::default()
    };
    let walls = WallParticles { positions: walls, velocities: None, mirror: Some(mirror) };
    let mut sim = Simulation::<2>::new(cfg, seeding.fluid, Some(walls)).unwrap();
    let s =
        sim.run(StopRule { end_time: Some(3.0), max_steps: None, steady: Some(Default::default()) }, |_| {}).unwrap();
    assert!(s.steady, "no steady state by t = {} s", s.time);
    let peak = f * h * h / (2.0 * nu);
    let exact = |y: f64| {
        let y = y - a;
        f / (2.0 * nu) * y * (2.0 * h - y)
    };
    let profile = max_profile_error(sim.fluid_positions(), sim.fluid_velocities(), exact, peak);
    let k_ratio = s.permeability.unwrap() / (h.powi(3) / (3.0 * size[1]));
    eprintln!(
        "half channel with a mirror face: profile error {:.3} % of the peak, k / k_exact = {k_ratio:.5}",
        profile * 100.0
    );
    // The full channel at 20 across is within 1 % (tests/poiseuille.rs); the mirror face must
    // not add to that: the same 1 % bound on the profile and on k.
    assert!(profile < 0.01, "profile error {profile}");
    assert!((k_ratio - 1.0).abs() < 0.01, "k ratio {k_ratio}");
}
