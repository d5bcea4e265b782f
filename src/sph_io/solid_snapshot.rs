//! Elastic-solid snapshots as VTK PolyData (`.vtp`): the solid's particles at their current
//! positions with displacement, velocity, Cauchy stress, mean and von Mises stress, grain and
//! clamp flags. 2-D runs are written in the plane z = 0 (in-plane stress components only).

use crate::export::vtk::{DataArray, PolyData};
use poresph_sph::ElasticSolid;

fn to3<const D: usize>(p: &[f64; D]) -> [f64; 3] {
    std::array::from_fn(|i| if i < D { p[i] } else { 0.0 })
}

/// Builds the PolyData of the solid: arrays `displacement_m`, `velocity_m_per_s`,
/// `stress_Pa` (Cauchy, tension positive, 3 × 3 row-major), `mean_stress_Pa` (−tr σ / D,
/// compression positive), `von_mises_Pa` (of the in-plane tensor in 2-D), `grain`, `clamped`.
pub fn solid_polydata<const D: usize>(solid: &ElasticSolid<D>) -> PolyData {
    let n = solid.len();
    let mut stress = Vec::with_capacity(n);
    let mut mean = Vec::with_capacity(n);
    let mut mises = Vec::with_capacity(n);
    for i in 0..n {
        let s = solid.cauchy_stress(i);
        let mut t = [0.0; 9];
        for a in 0..D {
            for b in 0..D {
                t[3 * a + b] = s[(a, b)];
            }
        }
        let m = s.trace() / D as f64;
        let dev2: f64 = (0..D)
            .flat_map(|a| (0..D).map(move |b| (a, b)))
            .map(|(a, b)| {
                let d = s[(a, b)] - if a == b { m } else { 0.0 };
                d * d
            })
            .sum();
        stress.push(t);
        mean.push(-m);
        mises.push((1.5 * dev2).sqrt());
    }
    PolyData {
        points: solid.positions().iter().map(to3).collect(),
        point_data: vec![
            DataArray::vector("displacement_m", &(0..n).map(|i| to3(&solid.displacement(i))).collect::<Vec<_>>()),
            DataArray::vector("velocity_m_per_s", &solid.velocities().iter().map(to3).collect::<Vec<_>>()),
            DataArray::tensor("stress_Pa", &stress),
            DataArray::scalar("mean_stress_Pa", mean),
            DataArray::scalar("von_mises_Pa", mises),
            DataArray::scalar("grain", solid.grains().iter().map(|&g| g as f64).collect()),
            DataArray::scalar("clamped", solid.clamped().iter().map(|&c| c as u8 as f64).collect()),
        ],
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use poresph_sph::space::Space;
    use poresph_sph::{ElasticMaterial, SolidConfig, SolidParticles};

    #[test]
    fn a_block_at_rest_writes_zero_stress_and_its_grains() {
        let dx = 0.01;
        let pos: Vec<[f64; 2]> = (0..16).map(|i| [(i % 4) as f64 * dx, (i / 4) as f64 * dx]).collect();
        let mut p = SolidParticles::uniform(pos, dx, 1000.0);
        p.grain = (0..16).map(|i| (i % 4 / 2) as u32).collect();
        p.clamped[0] = true;
        let s = ElasticSolid::new(
            p,
            ElasticMaterial::new(1e6, 0.3).unwrap(),
            SolidConfig { dx, bonds: poresph_sph::solid::Bonds::Continuum, ..Default::default() },
            Space::open(),
        )
        .unwrap();
        let poly = solid_polydata(&s);
        assert_eq!(poly.points.len(), 16);
        assert_eq!(poly.points[5], [dx, dx, 0.0]);
        let by = |name: &str| poly.point_data.iter().find(|a| a.name == name).unwrap();
        assert_eq!(by("stress_Pa").components, 9);
        assert!(by("stress_Pa").values.iter().all(|v| v.abs() < 1e-9));
        assert_eq!(by("grain").values[2], 1.0);
        assert_eq!(by("clamped").values[0], 1.0);
        let mut buf = Vec::new();
        poly.write_to(&mut buf).unwrap();
        assert!(String::from_utf8_lossy(&buf).contains("Name=\"stress_Pa\" NumberOfComponents=\"9\""));
    }
}
