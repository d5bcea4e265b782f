//! From a validated [`SceneSpec`] to particles: the box, the geometry placed in it, the lattice
//! seeding and the reference permeability the run is scored against.

use super::geometry::{
    volume_matched_radius, CubicLattice, CylinderArray, CylinderLattice, Duct, Occupancy, Plates, PoreSpace,
    SphereArray, Tube,
};
use super::seeding::{seed, SeedError, Seeding};
use super::spec::{CubicLatticeSpec, CylinderLatticeSpec, FieldError, GeometrySpec, SceneSpec};
use crate::Domain;
use poresph_analytic as analytic;

/// A permeability to compare against, with where it comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// Permeability along x (m²), superficial velocity over the whole box cross-section.
    pub permeability_m2: f64,
    /// Formula or table it comes from.
    pub source: &'static str,
}

/// Everything the solver needs from the scene, before any physics choice.
#[derive(Clone, Debug)]
pub struct Layout<const D: usize> {
    /// The box.
    pub domain: Domain,
    /// Fluid and wall particles.
    pub seeding: Seeding<D>,
    /// Analytic or tabulated permeability, where one is known for this geometry (none when a
    /// wall moves: the flow is then not driven by the body force alone).
    pub reference: Option<Reference>,
    /// Surface velocity of each wall particle (m/s), in the order of `seeding.walls`; `None`
    /// when every wall is at rest.
    pub wall_velocities: Option<Vec<[f64; D]>>,
}

/// Why a scene could not be laid out.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A field is invalid or inconsistent with the others.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The particle lattice could not be built.
    #[error(transparent)]
    Seed(#[from] SeedError),
    /// The solver refused the configuration or the particles, or blew up.
    #[error(transparent)]
    Solver(#[from] crate::SphError),
}

fn bad(field: &str, problem: String) -> SceneError {
    SceneError::Field(FieldError { field: field.to_string(), problem })
}

/// Number of whole cells of side `cell` along `size`, or an error naming the axis.
fn whole_cells(size: f64, cell: f64, axis: usize) -> Result<usize, SceneError> {
    let ratio = size / cell;
    let n = ratio.round();
    if n < 1.0 || (ratio - n).abs() > 1e-6 {
        return Err(bad(
            &format!("domain.size[{axis}]"),
            format!("must hold a whole number of cells of {cell} m, holds {ratio:.4}"),
        ));
    }
    Ok(n as usize)
}

/// Distance from every in-box lattice node `(j + ½) Δx` to the nearest obstacle centre.
fn node_distances<const D: usize>(domain: &Domain, spacing: f64, dist: impl Fn([f64; D]) -> f64) -> Vec<f64> {
    let dims: [usize; D] = std::array::from_fn(|i| (domain.size(i) / spacing).round().max(1.0) as usize);
    let total: usize = dims.iter().product();
    (0..total)
        .map(|mut k| {
            dist(std::array::from_fn(|i| {
                let c = k % dims[i];
                k /= dims[i];
                (c as f64 + 0.5) * spacing
            }))
        })
        .collect()
}

/// Validates `spec`, places its geometry in the box and seeds particles at Δx = L_char /
/// resolution with walls `ceil(support_in_spacings)` layers deep (support = kernel support
/// radius / Δx). `D` must equal `spec.dimension`.
pub fn layout<const D: usize>(spec: &SceneSpec, support_in_spacings: f64) -> Result<Layout<D>, SceneError> {
    spec.validate()?;
    if spec.dimension != D {
        return Err(bad("dimension", format!("is {}, but a {D}-D scene was requested", spec.dimension)));
    }
    let size: [f64; D] = std::array::from_fn(|i| spec.domain.size[i]);
    let periodic: [bool; D] = std::array::from_fn(|i| spec.domain.periodic[i]);
    let domain = Domain::new(size, periodic)
        .ok_or_else(|| bad("domain.size", "every size must be a finite length > 0 m".into()))?;
    let centre: [f64; D] = domain.centre();
    let spacing = spec.spacing();
    let match_volume = spec.geometry.match_volume();
    let need_periodic = |axes: &[usize], kind: &str| -> Result<(), SceneError> {
        match axes.iter().find(|&&i| !periodic[i]) {
            Some(&i) => Err(bad(&format!("domain.periodic[{i}]"), format!("a {kind} needs this axis periodic"))),
            None => Ok(()),
        }
    };
    let fits = |extent: f64, axis: usize, what: &str| -> Result<(), SceneError> {
        if extent > size[axis] * (1.0 + 1e-9) {
            return Err(bad(
                &format!("geometry.{what}"),
                format!("{extent} m does not fit in domain.size[{axis}] = {} m", size[axis]),
            ));
        }
        Ok(())
    };
    let (geometry, reference): (Box<dyn Occupancy<D>>, Option<Reference>) = match spec.geometry {
        GeometrySpec::Plates { gap, .. } => {
            fits(gap, 1, "gap")?;
            let slit = (D == 2 || periodic[2]) && !spec.geometry.has_moving_wall();
            let k = slit.then(|| Reference {
                permeability_m2: analytic::parallel_plates(gap, size[1]),
                source: "plane Poiseuille k = H^3/(12 P)",
            });
            (Box::new(Plates::centred(1, centre[1], gap)), k)
        }
        GeometrySpec::Tube { radius } => {
            fits(2.0 * radius, 1, "radius")?;
            fits(2.0 * radius, 2, "radius")?;
            let k = Reference {
                permeability_m2: analytic::tube(radius, domain.cross_section(0)),
                source: "Hagen-Poiseuille k = pi R^4/(8 A_box)",
            };
            (Box::new(Tube { axis: 0, centre, radius }), Some(k))
        }
        GeometrySpec::Duct { width, height } => {
            fits(width, 1, "width")?;
            fits(height, 2, "height")?;
            let mut half_width = [0.0; D];
            half_width[1] = 0.5 * width;
            half_width[2] = 0.5 * height;
            let k = Reference {
                permeability_m2: analytic::rectangular_duct(width, height, domain.cross_section(0)),
                source: "rectangular duct series (0.0351442537 s^4 for a square)/A_box",
            };
            (Box::new(Duct { axis: 0, centre, half_width }), Some(k))
        }
        GeometrySpec::SphereArray { lattice, solid_fraction: c, cell, .. } => {
            need_periodic(&[0, 1, 2], "sphere array")?;
            for axis in 0..3 {
                whole_cells(size[axis], cell, axis)?;
            }
            let lattice = match lattice {
                CubicLatticeSpec::Sc => CubicLattice::Sc,
                CubicLatticeSpec::Bcc => CubicLattice::Bcc,
                CubicLatticeSpec::Fcc => CubicLattice::Fcc,
            };
            let mut array = SphereArray::with_solid_fraction(lattice, cell, c).ok_or_else(|| {
                bad(
                    "geometry.solid_fraction",
                    format!("{c} is not below the touching fraction {:.4}", lattice.touching_fraction()),
                )
            })?;
            if match_volume {
                let d = node_distances::<D>(&domain, spacing, |p| array.centre_distance(&p[..3]));
                array.radius = volume_matched_radius(d, c).unwrap_or(array.radius);
            }
            let k = (lattice == CubicLattice::Sc)
                .then(|| analytic::sc_spheres_k_over_l2(c))
                .flatten()
                .map(|k| Reference { permeability_m2: k * cell * cell, source: "Sangani & Acrivos 1982 series (c <= 0.3) and Zick & Homsy 1982 Table 2 (SC), PCHIP between rows" });
            (Box::new(array), k)
        }
        GeometrySpec::CylinderArray { lattice, solid_fraction: c, cell, .. } => {
            need_periodic(&[0, 1], "cylinder array")?;
            whole_cells(size[0], cell, 0)?;
            let (lattice, cell_xy) = match lattice {
                CylinderLatticeSpec::Square => {
                    whole_cells(size[1], cell, 1)?;
                    (CylinderLattice::Square, [cell, cell])
                }
                CylinderLatticeSpec::Hexagonal => {
                    // Rows of height √3 L rarely fit the particle lattice exactly: stretch the
                    // cell to the box height (documented on CylinderArray::with_solid_fraction).
                    let rows = (size[1] / (3f64.sqrt() * cell)).round().max(1.0);
                    (CylinderLattice::Hexagonal, [cell, size[1] / rows])
                }
            };
            let mut array = CylinderArray::with_solid_fraction(lattice, cell_xy, c)
                .ok_or_else(|| bad("geometry.solid_fraction", format!("{c} makes neighbouring cylinders touch")))?;
            if match_volume {
                let d = node_distances::<D>(&domain, spacing, |p| array.centre_distance([p[0], p[1]]));
                array.radius = volume_matched_radius(d, c).unwrap_or(array.radius);
            }
            let k = (lattice == CylinderLattice::Square)
                .then(|| analytic::square_cylinders_transverse_k_over_l2(c))
                .flatten()
                .map(|k| Reference {
                    permeability_m2: k * cell * cell,
                    source: "Sangani & Acrivos 1982 Table 1 (square, transverse)",
                });
            (Box::new(array), k)
        }
    };
    let space = PoreSpace::new(domain.clone(), geometry.as_ref());
    let seeding = seed(&space, spacing, support_in_spacings * spacing)?;
    let wall_velocities =
        spec.geometry.has_moving_wall().then(|| plate_wall_velocities(&spec.geometry, &seeding, centre[1])).flatten();
    Ok(Layout { domain, seeding, reference, wall_velocities })
}

/// The velocity of the plate each wall particle belongs to: below the gap centre `mid` (m) the
/// bottom plate, above it the top plate (on a periodic y axis the solid slab between the
/// plates is split at the box edge, each half next to its own plate).
fn plate_wall_velocities<const D: usize>(
    geometry: &GeometrySpec,
    seeding: &Seeding<D>,
    mid: f64,
) -> Option<Vec<[f64; D]>> {
    let (bottom, top) = geometry.plate_velocities();
    let as_array = |v: Option<&[f64]>| -> [f64; D] { std::array::from_fn(|i| v.map_or(0.0, |v| v[i])) };
    let (bottom, top) = (as_array(bottom), as_array(top));
    let walls = seeding.walls.as_ref()?;
    Some(walls.iter().map(|p| if p[1] > mid { top } else { bottom }).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::spec::{DomainSpec, DrivingSpec, FluidSpec, OutputSpec, RunSpec};

    pub(crate) fn spec(
        dimension: usize,
        size: Vec<f64>,
        periodic: Vec<bool>,
        geometry: GeometrySpec,
        resolution: f64,
    ) -> SceneSpec {
        SceneSpec {
            name: None,
            dimension,
            resolution,
            domain: DomainSpec { size, periodic },
            fluid: FluidSpec { density: 1000.0, viscosity: 1e-3 },
            driving: DrivingSpec { body_force: 1e-4 },
            geometry,
            run: RunSpec::default(),
            output: OutputSpec::default(),
            solver: Default::default(),
        }
    }

    #[test]
    fn plates_between_box_walls() {
        let s = spec(
            2,
            vec![0.4e-3, 1e-3],
            vec![true, false],
            GeometrySpec::Plates { gap: 1e-3, top_velocity: None, bottom_velocity: None },
            10.0,
        );
        let l = layout::<2>(&s, 3.0).unwrap();
        assert_eq!(l.seeding.fluid.len(), 40);
        assert_eq!(l.seeding.walls.as_ref().unwrap().len(), 2 * 3 * 4);
        assert!((l.reference.unwrap().permeability_m2 - 1e-6 / 12.0).abs() < 1e-18);
    }

    #[test]
    fn moving_plates_give_their_wall_particles_the_plate_velocity() {
        let g = GeometrySpec::Plates {
            gap: 1e-3,
            top_velocity: Some(vec![2e-5, 0.0]),
            bottom_velocity: Some(vec![-1e-5, 0.0]),
        };
        let mut s = spec(2, vec![0.4e-3, 1e-3], vec![true, false], g, 10.0);
        s.driving.body_force = 0.0;
        let l = layout::<2>(&s, 3.0).unwrap();
        assert!(l.reference.is_none(), "no permeability for Couette flow");
        let walls = l.seeding.walls.as_ref().unwrap();
        let v = l.wall_velocities.as_ref().unwrap();
        assert_eq!(v.len(), walls.len());
        for (p, u) in walls.iter().zip(v) {
            assert_eq!(*u, if p[1] > 1e-3 { [2e-5, 0.0] } else { [-1e-5, 0.0] }, "{p:?}");
        }
        // Same gap inside a periodic box: the solid slab above the gap belongs to the top plate.
        let g = GeometrySpec::Plates { gap: 1e-3, top_velocity: Some(vec![2e-5, 0.0]), bottom_velocity: None };
        let mut s = spec(2, vec![0.4e-3, 2e-3], vec![true, true], g, 10.0);
        s.driving.body_force = 0.0;
        let l = layout::<2>(&s, 3.0).unwrap();
        let walls = l.seeding.walls.as_ref().unwrap();
        for (p, u) in walls.iter().zip(l.wall_velocities.as_ref().unwrap()) {
            assert_eq!(*u, if p[1] > 1.5e-3 { [2e-5, 0.0] } else { [0.0, 0.0] }, "{p:?}");
        }
        let still = spec(
            2,
            vec![0.4e-3, 1e-3],
            vec![true, false],
            GeometrySpec::Plates { gap: 1e-3, top_velocity: Some(vec![0.0, 0.0]), bottom_velocity: None },
            10.0,
        );
        assert!(layout::<2>(&still, 3.0).unwrap().wall_velocities.is_none());
    }

    #[test]
    fn plate_velocities_and_a_zero_force_are_validated() {
        let plates = |top: Vec<f64>| GeometrySpec::Plates { gap: 1e-3, top_velocity: Some(top), bottom_velocity: None };
        let mut s = spec(2, vec![0.4e-3, 1e-3], vec![true, false], plates(vec![1e-5, 0.0]), 10.0);
        s.driving.body_force = 0.0;
        s.validate().unwrap();
        let err = |g: GeometrySpec, f: f64| {
            let mut s = s.clone();
            s.geometry = g;
            s.driving.body_force = f;
            s.validate().unwrap_err().to_string()
        };
        assert!(err(plates(vec![1e-5]), 0.0).contains("`geometry.top_velocity`: needs 2 entries"));
        assert!(err(plates(vec![f64::NAN, 0.0]), 0.0).contains("`geometry.top_velocity[0]`: is NaN"));
        assert!(
            err(plates(vec![1e-5, 1e-6]), 0.0).contains("`geometry.top_velocity[1]`: plates slide in their own plane")
        );
        assert!(err(plates(vec![0.0, 0.0]), 0.0).contains("`driving.body_force`: is 0 and no plate moves"));
        assert!(err(plates(vec![1e-5, 0.0]), -1.0).contains("must be positive or 0"));
    }

    #[test]
    fn arrays_need_whole_cells_and_periodic_axes() {
        let g = GeometrySpec::SphereArray {
            lattice: CubicLatticeSpec::Sc,
            solid_fraction: 0.125,
            cell: 1e-3,
            match_volume: true,
        };
        let s = spec(3, vec![1e-3, 1e-3, 1e-3], vec![true; 3], g.clone(), 8.0);
        let l = layout::<3>(&s, 3.0).unwrap();
        // k/L² at c = 0.125 (L = 1 mm): the Sangani–Acrivos series node 0.03985411 of
        // poresph-analytic, 0.9e-4 above Zick & Homsy's K = 4.292 (0.03985034); both are V2.
        let k = l.reference.unwrap().permeability_m2;
        assert!((k / 0.039_854_11e-6 - 1.0).abs() < 1e-6, "{k}");
        assert!((k / 0.039_850_34e-6 - 1.0).abs() < 2e-4, "{k}");
        let s = spec(3, vec![1.5e-3, 1e-3, 1e-3], vec![true; 3], g.clone(), 8.0);
        let err = layout::<3>(&s, 3.0).unwrap_err().to_string();
        assert!(err.contains("domain.size[0]"), "{err}");
        let s = spec(3, vec![1e-3, 1e-3, 1e-3], vec![true, false, true], g, 8.0);
        assert!(layout::<3>(&s, 3.0).unwrap_err().to_string().contains("domain.periodic[1]"));
        let hex = GeometrySpec::CylinderArray {
            lattice: CylinderLatticeSpec::Hexagonal,
            solid_fraction: 0.3,
            cell: 1e-3,
            match_volume: false,
        };
        let s = spec(2, vec![1e-3, 1.75e-3], vec![true, true], hex, 20.0);
        let l = layout::<2>(&s, 3.0).unwrap();
        assert!(l.reference.is_none());
        assert!((l.seeding.porosity() - 0.7).abs() < 0.02);
    }

    #[test]
    fn invalid_values_name_the_field() {
        let mut s = spec(3, vec![1e-3; 3], vec![true; 3], GeometrySpec::Tube { radius: 0.5e-3 }, 8.0);
        s.fluid.viscosity = f64::NAN;
        assert_eq!(layout::<3>(&s, 3.0).unwrap_err().to_string(), "scene field `fluid.viscosity`: is NaN");
        s.fluid.viscosity = -1.0;
        assert!(layout::<3>(&s, 3.0).unwrap_err().to_string().contains("fluid.viscosity"));
        s.fluid.viscosity = 1e-3;
        s.geometry = GeometrySpec::Tube { radius: 0.6e-3 };
        assert!(layout::<3>(&s, 3.0).unwrap_err().to_string().contains("geometry.radius"));
        let s2 = spec(2, vec![1e-3; 2], vec![true; 2], GeometrySpec::Tube { radius: 0.5e-3 }, 8.0);
        assert!(s2.validate().unwrap_err().to_string().contains("geometry.kind"));
    }

    /// Solid node counts at every boundary between distinct distance shells of an SC sphere
    /// centred in a cube of `res`³ nodes, in exact integer arithmetic: 4 d²/Δx² = Σ (2j + 1 − res)².
    fn sc_shell_boundaries(res: i64) -> Vec<usize> {
        let mut d2: Vec<i64> = Vec::new();
        for i in 0..res {
            for j in 0..res {
                for k in 0..res {
                    d2.push([i, j, k].iter().map(|&m| (2 * m + 1 - res).pow(2)).sum());
                }
            }
        }
        d2.sort_unstable();
        (1..d2.len()).filter(|&i| d2[i] != d2[i - 1]).collect()
    }

    #[test]
    fn volume_matched_solid_count_is_scale_free() {
        let c = 0.125;
        for res in [12usize, 16, 20] {
            let n = res.pow(3);
            let best = *sc_shell_boundaries(res as i64)
                .iter()
                .min_by(|a, b| (**a as f64 - c * n as f64).abs().total_cmp(&(**b as f64 - c * n as f64).abs()))
                .unwrap();
            for cell in [1.0, 1e-4, 1e-6] {
                let g = GeometrySpec::SphereArray {
                    lattice: CubicLatticeSpec::Sc,
                    solid_fraction: c,
                    cell,
                    match_volume: true,
                };
                let s = spec(3, vec![cell; 3], vec![true; 3], g, res as f64);
                let l = layout::<3>(&s, 3.0).unwrap();
                assert_eq!(l.seeding.box_nodes, n);
                assert_eq!(n - l.seeding.fluid.len(), best, "res {res}, L = {cell} m");
            }
        }
    }
}
