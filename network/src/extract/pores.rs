//! Pore-body geometry and pore–face contacts, one pass over the region grid.

use super::leaf_memo::SectionWorkspaces;
use super::{project_section, section_shape, Face, FaceContact, Pores, SectionPlane};
use crate::grid::{Axis, Grid};
use crate::watershed::Regions;
use rayon::prelude::*;

#[derive(Clone, Copy)]
struct Acc {
    n: u64,
    sum: [f64; 3],
    rmax: f32,
    lo: [usize; 3],
    hi: [usize; 3],
    surface: u64,
    faces: u8,
    through: [u64; 3],
}

impl Acc {
    const EMPTY: Acc =
        Acc { n: 0, sum: [0.0; 3], rmax: 0.0, lo: [usize::MAX; 3], hi: [0; 3], surface: 0, faces: 0, through: [0; 3] };
    fn merge(&mut self, o: &Acc) {
        self.n += o.n;
        for k in 0..3 {
            self.sum[k] += o.sum[k];
            self.lo[k] = self.lo[k].min(o.lo[k]);
            self.hi[k] = self.hi[k].max(o.hi[k]);
        }
        self.rmax = self.rmax.max(o.rmax);
        self.surface += o.surface;
        self.faces |= o.faces;
        for k in 0..3 {
            self.through[k] += o.through[k];
        }
    }
}

/// Volume, centroid, radii, surface, touched faces and faces between the region's own
/// voxels of every region.
pub(super) fn measure(mask: &Grid<bool>, dt: &Grid<f32>, regions: &Regions) -> Pores {
    let d = mask.dims();
    let [nz, ny, nx] = d.zyx();
    let n = regions.count as usize;
    let reg = regions.grid.as_slice();
    let m = mask.as_slice();
    let dtv = dt.as_slice();
    let acc = (0..nz)
        .into_par_iter()
        .fold(
            || vec![Acc::EMPTY; n],
            |mut acc, z| {
                for y in 0..ny {
                    for x in 0..nx {
                        let i = d.index(z, y, x);
                        let r = reg[i];
                        if r == 0 {
                            continue;
                        }
                        let a = &mut acc[r as usize - 1];
                        a.n += 1;
                        let c = [x, y, z];
                        for k in 0..3 {
                            a.sum[k] += c[k] as f64;
                            a.lo[k] = a.lo[k].min(c[k]);
                            a.hi[k] = a.hi[k].max(c[k]);
                        }
                        a.rmax = a.rmax.max(dtv[i]);
                        let ext = [nx, ny, nz];
                        let stride = [1, nx, nx * ny];
                        for k in 0..3 {
                            if c[k] == 0 {
                                a.faces |= Face { axis: Axis::ALL[k], high: false }.bit();
                            } else if !m[i - stride[k]] {
                                a.surface += 1;
                            }
                            if c[k] + 1 < ext[k] && reg[i + stride[k]] == r {
                                a.through[k] += 1;
                            }
                            if c[k] + 1 == ext[k] {
                                a.faces |= Face { axis: Axis::ALL[k], high: true }.bit();
                            } else if !m[i + stride[k]] {
                                a.surface += 1;
                            }
                        }
                    }
                }
                acc
            },
        )
        .reduce(
            || vec![Acc::EMPTY; n],
            |mut a, b| {
                for (x, y) in a.iter_mut().zip(&b) {
                    x.merge(y);
                }
                a
            },
        );
    let mut p = Pores::default();
    for a in &acc {
        let v = a.n as f64;
        p.volume.push(v);
        p.centroid.push([a.sum[0] / v, a.sum[1] / v, a.sum[2] / v]);
        p.inscribed_radius.push(a.rmax as f64);
        p.equivalent_radius.push((3.0 * v / (4.0 * std::f64::consts::PI)).cbrt());
        p.surface_area.push(a.surface as f64);
        p.faces.push(a.faces);
        p.extent.push([0, 1, 2].map(|k| (a.hi[k] + 1 - a.lo[k]) as f64));
        p.lower.push(a.lo);
        p.through_faces.push(a.through.map(|t| t as f64));
    }
    p
}

/// One [`FaceContact`] per (pore, image face) pair in contact, ordered by face then pore.
/// The sections of all six faces are measured in one parallel pass (per face, a few large
/// sections would leave the other workers idle).
pub(super) fn face_contacts(
    mask: &Grid<bool>,
    regions: &Regions,
    pores: &Pores,
    ws: &SectionWorkspaces,
) -> Vec<FaceContact> {
    let d = mask.dims();
    let reg = regions.grid.as_slice();
    let mut groups: Vec<(Face, u32, Vec<usize>)> = Vec::new();
    for axis in Axis::ALL {
        let n_axis = d.extent(axis);
        for high in [false, true] {
            let face = Face { axis, high };
            let layer = if high { n_axis - 1 } else { 0 };
            let mut voxels: Vec<(u32, usize)> =
                layer_voxels(d, axis, layer).filter(|&i| reg[i] != 0).map(|i| (reg[i] - 1, i)).collect();
            voxels.sort_unstable();
            groups.extend(voxels.chunk_by(|a, b| a.0 == b.0).map(|g| (face, g[0].0, g.iter().map(|v| v.1).collect())));
        }
    }
    groups
        .par_iter()
        .map(|(face, pore, idx)| {
            let (axis, n_axis) = (face.axis, d.extent(face.axis));
            let sec = project_section(mask, axis, idx, SectionPlane::Layer);
            let plane = if face.high { n_axis as f64 - 0.5 } else { -0.5 };
            let c = pores.centroid[*pore as usize][axis.xyz_index()];
            FaceContact {
                pore: *pore,
                face: *face,
                area: sec.area(),
                perimeter: sec.perimeter(),
                stokes: sec.stokes_conductance_in(ws),
                xi: section_shape::xi(&sec),
                length: (plane - c).abs(),
                layer_resistance: 0.0,
                open_lubrication: 0.0,
                wall_free: false,
                neck_penalty: 1.0,
                approach: Vec::new(),
                window: super::approach::Cut { area: 0.0, perimeter: 0.0 },
            }
        })
        .collect()
}

/// Linear indices of the voxels whose coordinate along `axis` equals `layer`.
fn layer_voxels(d: crate::grid::Dims, axis: Axis, layer: usize) -> impl Iterator<Item = usize> {
    let [nz, ny, nx] = d.zyx();
    let (a, b) = match axis {
        Axis::X => (nz, ny),
        Axis::Y => (nz, nx),
        Axis::Z => (ny, nx),
    };
    (0..a).flat_map(move |i| {
        (0..b).map(move |j| match axis {
            Axis::X => d.index(i, j, layer),
            Axis::Y => d.index(i, layer, j),
            Axis::Z => d.index(layer, i, j),
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Dims;

    #[test]
    fn mean_section_counts_the_faces_between_layers_not_a_steps_volume() {
        // A 3 × 4 duct along x, 8 long, and one voxel beside it at x = 3 whose neighbours
        // along x are solid: a step of the wall, open to the duct only sideways.
        let d = Dims::new(6, 5, 8).unwrap();
        let duct = |z: usize, y: usize| (1..5).contains(&z) && (1..4).contains(&y);
        let mask = Grid::from_fn(d, |z, y, x| duct(z, y) || (z, y, x) == (0, 2, 3));
        let regions = Regions { grid: Grid::from_fn(d, |z, y, x| *mask.get(z, y, x) as u32), count: 1 };
        let dt = crate::distance_transform::distance_transform(&mask);
        let p = measure(&mask, &dt, &regions);
        assert_eq!(p.volume[0], 97.0);
        // 12 faces normal to x on each of the 7 planes between the 8 layers: the duct's own
        // section, where volume / extent would count the step (97 / 8).
        assert_eq!(p.through_faces[0][0], 84.0);
        assert_eq!(p.mean_section(0, Axis::X), 12.0);
    }
}
