//! Random packs of equal spheres in a periodic box: overlapping (Boolean model) or
//! non-overlapping (random sequential addition). Seeded, so a seed gives the same sample on
//! every machine (xoshiro256++, a fixed, documented generator).

use super::error::{require, Range};
use super::{dims_of, try_grid, GenerateError, Sample};
use poresph_network::grid::{Dims, Grid};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use serde_json::json;
use std::f64::consts::PI;

/// Parameters of a random sphere pack.
#[derive(Clone, Debug)]
pub struct RandomPack {
    /// Box shape `[nz, ny, nx]`, voxels (periodic).
    pub dims: [usize; 3],
    /// Sphere radius, voxels.
    pub radius: f64,
    /// Target porosity in (0, 1). Overlapping packs stop at the first sphere that brings the
    /// voxel porosity to or below it; non-overlapping packs stop when the ideal spheres' volume
    /// reaches (1 − porosity) of the box.
    pub porosity: f64,
    /// Spheres may overlap (true) or must not (false; reachable only above porosity ≈ 0.62,
    /// the random-sequential-addition jamming limit of solid fraction ≈ 0.38).
    pub overlapping: bool,
    /// RNG seed.
    pub seed: u64,
}

/// A generated pack: the sample and the sphere centres `[z, y, x]` in voxel coordinates
/// (voxel `i` spans `[i, i + 1)`), in the periodic box.
#[derive(Clone, Debug)]
pub struct Pack {
    /// The sample.
    pub sample: Sample,
    /// Sphere centres, voxels.
    pub centres: Vec<[f64; 3]>,
}

/// After this many consecutive rejected insertions a non-overlapping pack is declared jammed.
const MAX_REJECTIONS: usize = 100_000;

/// Generates a [`RandomPack`].
pub fn random_pack(p: &RandomPack) -> Result<Pack, GenerateError> {
    let dims = dims_of(p.dims)?;
    let r = p.radius;
    let open_unit = Range::Interval { low: 0.0, low_closed: false, high: 1.0, high_closed: false };
    require("target porosity", p.porosity, open_unit)?;
    // At least half a voxel, and a diameter below the smallest box extent.
    let min_extent = dims.nz.min(dims.ny).min(dims.nx) as f64;
    let radii = Range::Interval { low: 0.5, low_closed: true, high: 0.5 * min_extent, high_closed: false };
    require("sphere radius (voxels)", r, radii)?;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(p.seed);
    let extent = [dims.nz as f64, dims.ny as f64, dims.nx as f64];
    let mut random_centre = || extent.map(|n| rng.random::<f64>() * n);
    let mut solid = try_grid(dims, false)?;
    let mut solid_voxels = 0usize;
    let mut centres = Vec::new();
    let total = dims.len() as f64;
    if p.overlapping {
        while 1.0 - solid_voxels as f64 / total > p.porosity {
            let c = random_centre();
            solid_voxels += paint_sphere(&mut solid, c, r, true);
            centres.push(c);
        }
    } else {
        let target = ((1.0 - p.porosity) * total / (4.0 / 3.0 * PI * r.powi(3))).ceil() as usize;
        let mut cells = CellList::new(dims, 2.0 * r);
        let mut rejections = 0usize;
        while centres.len() < target {
            let c = random_centre();
            if cells.any_within(&centres, c, 2.0 * r) {
                rejections += 1;
                if rejections >= MAX_REJECTIONS {
                    let reached = centres.len() as f64 * 4.0 / 3.0 * PI * r.powi(3) / total;
                    return Err(GenerateError::Jammed { reached, target: 1.0 - p.porosity });
                }
                continue;
            }
            rejections = 0;
            cells.insert(centres.len(), c);
            centres.push(c);
            paint_sphere(&mut solid, c, r, true);
        }
    }
    let pore = solid.map(|&s| !s);
    let sample = Sample {
        pore,
        kind: if p.overlapping { "overlapping_spheres" } else { "nonoverlapping_spheres" },
        parameters: json!({
            "dims": p.dims, "radius_voxels": r, "target_porosity": p.porosity, "seed": p.seed,
            "rng": "xoshiro256++ (rand 0.10)", "periodic": true, "spheres": centres.len(), "centres_zyx_voxels": centres,
        }),
        analytic: None,
    };
    Ok(Pack { sample, centres })
}

/// Marks the voxels whose centres lie within `r` of `c` (`[z, y, x]`, voxels) as solid,
/// wrapped around the box when `periodic`, else only the part inside it; returns how many
/// were newly marked.
pub(super) fn paint_sphere(solid: &mut Grid<bool>, c: [f64; 3], r: f64, periodic: bool) -> usize {
    let d = solid.dims();
    let n = [d.nz, d.ny, d.nx];
    let range = |k: usize| {
        let (lo, hi) = ((c[k] - r - 0.5).floor() as i64, (c[k] + r - 0.5).ceil() as i64);
        if periodic {
            lo..=hi
        } else {
            lo.max(0)..=hi.min(n[k] as i64 - 1)
        }
    };
    let wrap = |i: i64, n: usize| i.rem_euclid(n as i64) as usize;
    let mut added = 0;
    for z in range(0) {
        let dz = z as f64 + 0.5 - c[0];
        for y in range(1) {
            let dy = y as f64 + 0.5 - c[1];
            for x in range(2) {
                let dx = x as f64 + 0.5 - c[2];
                if dz * dz + dy * dy + dx * dx <= r * r {
                    let v = solid.get_mut(wrap(z, n[0]), wrap(y, n[1]), wrap(x, n[2]));
                    added += !*v as usize;
                    *v = true;
                }
            }
        }
    }
    added
}

/// Uniform cell grid over the periodic box, cells at least `reach` wide, for overlap queries.
struct CellList {
    n: [usize; 3],
    size: [f64; 3],
    box_len: [f64; 3],
    cells: Vec<Vec<usize>>,
}

impl CellList {
    fn new(dims: Dims, reach: f64) -> Self {
        let box_len = [dims.nz as f64, dims.ny as f64, dims.nx as f64];
        let n = box_len.map(|l| ((l / reach).floor() as usize).max(1));
        let size = [box_len[0] / n[0] as f64, box_len[1] / n[1] as f64, box_len[2] / n[2] as f64];
        CellList { n, size, box_len, cells: vec![Vec::new(); n[0] * n[1] * n[2]] }
    }

    fn cell_of(&self, c: [f64; 3]) -> [usize; 3] {
        [0, 1, 2].map(|k| ((c[k] / self.size[k]) as usize).min(self.n[k] - 1))
    }

    fn insert(&mut self, id: usize, c: [f64; 3]) {
        let [i, j, k] = self.cell_of(c);
        self.cells[(i * self.n[1] + j) * self.n[2] + k].push(id);
    }

    /// Whether a centre in `centres` lies closer than `dist` to `c` (minimum image).
    fn any_within(&self, centres: &[[f64; 3]], c: [f64; 3], dist: f64) -> bool {
        let home = self.cell_of(c);
        // With fewer than 3 cells on an axis the ±1 neighbours repeat: visit each cell once.
        let offsets = |k: usize| -> Vec<usize> {
            let n = self.n[k];
            let mut v: Vec<usize> = [n - 1, 0, 1].iter().map(|&o| (home[k] + o) % n).collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let (oz, oy, ox) = (offsets(0), offsets(1), offsets(2));
        for &i in &oz {
            for &j in &oy {
                for &k in &ox {
                    for &id in &self.cells[(i * self.n[1] + j) * self.n[2] + k] {
                        let d2: f64 = (0..3)
                            .map(|a| {
                                let d = centres[id][a] - c[a];
                                let d = d - self.box_len[a] * (d / self.box_len[a]).round();
                                d * d
                            })
                            .sum();
                        if d2 < dist * dist {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }
}
