//! Throats: interfaces between regions across voxel faces, with their section geometry.

use super::leaf_memo::SectionWorkspaces;
use super::{project_section, section_shape, Pores, SectionPlane, Throats};
use crate::grid::{Axis, Grid};
use crate::watershed::Regions;
use rayon::prelude::*;

/// One face between voxel `i` (region a) and its +axis neighbour (region b ≠ a), both pore.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct FacePair {
    /// `(min(a, b) − 1) << 32 | (max(a, b) − 1)`: the pore pair.
    pub key: u64,
    /// Linear index of the voxel on the − side.
    pub i: usize,
    /// Axis index (0 = x, 1 = y, 2 = z) of the face's normal.
    pub axis: u8,
}

/// Every face between two regions of `regions`, sorted (so by pore pair first: the faces of
/// each throat of [`measure`] together, in its order).
pub(super) fn face_pairs(regions: &Regions) -> Vec<FacePair> {
    let mut pairs = unsorted_face_pairs(regions);
    pairs.par_sort_unstable();
    pairs
}

/// The faces of [`face_pairs`], unsorted.
fn unsorted_face_pairs(regions: &Regions) -> Vec<FacePair> {
    let d = regions.grid.dims();
    let [nz, ny, nx] = d.zyx();
    let reg = regions.grid.as_slice();
    let stride = [1usize, nx, nx * ny];
    (0..nz)
        .into_par_iter()
        .flat_map_iter(|z| {
            let mut v = Vec::new();
            for y in 0..ny {
                for x in 0..nx {
                    let i = d.index(z, y, x);
                    let a = reg[i];
                    if a == 0 {
                        continue;
                    }
                    let c = [x + 1 < nx, y + 1 < ny, z + 1 < nz];
                    for k in 0..3 {
                        if !c[k] {
                            continue;
                        }
                        let b = reg[i + stride[k]];
                        if b != 0 && b != a {
                            let (lo, hi) = (a.min(b) as u64 - 1, a.max(b) as u64 - 1);
                            v.push(FacePair { key: (lo << 32) | hi, i, axis: k as u8 });
                        }
                    }
                }
            }
            v
        })
        .collect()
}

/// All throats of the regions whose [`face_pairs`] are `pairs`, ordered by (pore1, pore2):
/// one per pore pair of `pairs`.
pub(super) fn measure(
    mask: &Grid<bool>,
    dt: &Grid<f32>,
    pairs: &[FacePair],
    pores: &Pores,
    ws: &SectionWorkspaces,
) -> Throats {
    let d = mask.dims();
    let [_, ny, nx] = d.zyx();
    let stride = [1usize, nx, nx * ny];
    let groups: Vec<&[FacePair]> = pairs.chunk_by(|a, b| a.key == b.key).collect();
    let dtv = dt.as_slice();
    let rows: Vec<Row> = groups
        .par_iter()
        .map(|g| {
            let p1 = (g[0].key >> 32) as usize;
            let p2 = (g[0].key & 0xffff_ffff) as usize;
            let mut count = [0usize; 3];
            let mut csum = [0.0f64; 3];
            let mut rmax = 0.0f32;
            for f in g.iter() {
                let k = f.axis as usize;
                count[k] += 1;
                let j = f.i + stride[k];
                rmax = rmax.max(dtv[f.i]).max(dtv[j]);
                let (z, y, x) = d.coords(f.i);
                let mut c = [x as f64, y as f64, z as f64];
                c[k] += 0.5;
                for q in 0..3 {
                    csum[q] += c[q];
                }
            }
            // Dominant axis; ties go to x, then y, then z.
            let k = (0..3).fold(0, |best, k| if count[k] > count[best] { k } else { best });
            let axis = Axis::ALL[k];
            // The section is what flow along the axis crosses: the interface's faces normal to
            // it (both voxels of such a face project onto one cell). A face normal to another
            // axis is crossed sideways; projecting its two voxels would add cells that flow
            // along the axis does not pass through the interface at. The section is the plane
            // between the pair's two voxels, walled where either voxel beside it is solid.
            let voxels: Vec<usize> =
                g.iter().filter(|f| f.axis as usize == k).flat_map(|f| [f.i, f.i + stride[k]]).collect();
            let sec = project_section(mask, axis, &voxels, SectionPlane::Interface);
            let nf = g.len() as f64;
            let centroid = csum.map(|s| s / nf);
            let dist = |p: usize| {
                let c = pores.centroid[p];
                ((c[0] - centroid[0]).powi(2) + (c[1] - centroid[1]).powi(2) + (c[2] - centroid[2]).powi(2)).sqrt()
            };
            let (c1, c2) = (pores.centroid[p1], pores.centroid[p2]);
            let direct = ((c1[0] - c2[0]).powi(2) + (c1[1] - c2[1]).powi(2) + (c1[2] - c2[2]).powi(2)).sqrt();
            let area = sec.area();
            let perimeter = sec.perimeter();
            Row {
                moments: sec.second_moments(),
                conn: [p1 as u32, p2 as u32],
                centroid,
                rmax: rmax as f64,
                area,
                perimeter,
                axis,
                direct,
                lengths: [(dist(p1) - 0.5).max(0.0), 1.0, (dist(p2) - 0.5).max(0.0)],
                stokes: sec.stokes_conductance_in(ws),
                xi: section_shape::xi(&sec),
            }
        })
        .collect();
    let mut t = Throats::default();
    for r in rows {
        t.conns.push(r.conn);
        t.centroid.push(r.centroid);
        t.inscribed_radius.push(r.rmax);
        t.area.push(r.area);
        t.perimeter.push(r.perimeter);
        t.moments.push(r.moments);
        t.shape_factor.push(r.area / (r.perimeter * r.perimeter));
        t.axis.push(r.axis);
        t.direct_length.push(r.direct);
        t.conduit_lengths.push(r.lengths);
        t.stokes.push(r.stokes);
        t.xi.push(r.xi);
    }
    t
}

struct Row {
    conn: [u32; 2],
    centroid: [f64; 3],
    rmax: f64,
    area: f64,
    perimeter: f64,
    moments: [f64; 3],
    axis: Axis,
    direct: f64,
    lengths: [f64; 3],
    stokes: f64,
    xi: f64,
}
