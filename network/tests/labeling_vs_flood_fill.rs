//! The fast slab-parallel labeling against a brute-force flood fill on random volumes.
//!
//! Exact ids are compared, not just partitions: both sides number components in C order of
//! their first voxel, so equal ids imply equal partitions and the deterministic numbering.
//! Densities sit near the site-percolation thresholds of each connectivity (simple cubic:
//! p_c ≈ 0.3116 for 6, 0.1373 for 18, 0.0976 for 26), where components are largest and most
//! tangled, plus a dense and a sparse case. Shapes include thin slabs and 1-voxel extents.

use poresph_network::grid::{Dims, Grid};
use poresph_network::labeling::{label, label_phase_runs, label_runs, Connectivity, Labels};

/// Deterministic xorshift64* stream in [0, 1): the test needs no RNG crate.
struct Rng(u64);
impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_mask(dims: Dims, density: f64, seed: u64) -> Grid<bool> {
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    Grid::from_fn(dims, |_, _, _| rng.next_f64() < density)
}

/// Breadth-first flood fill, the obviously correct reference (same numbering contract).
fn flood_fill(mask: &Grid<bool>, connectivity: Connectivity) -> Labels {
    let dims = mask.dims();
    let offsets = connectivity.offsets();
    let m = mask.as_slice();
    let mut labels = vec![0u32; dims.len()];
    let mut count = 0u32;
    let mut stack = Vec::new();
    for start in 0..dims.len() {
        if !m[start] || labels[start] != 0 {
            continue;
        }
        count += 1;
        labels[start] = count;
        stack.push(start);
        while let Some(i) = stack.pop() {
            let (z, y, x) = dims.coords(i);
            for &(dz, dy, dx) in &offsets {
                let (z2, y2, x2) = (z as i64 + dz as i64, y as i64 + dy as i64, x as i64 + dx as i64);
                if z2 < 0 || y2 < 0 || x2 < 0 || z2 >= dims.nz as i64 || y2 >= dims.ny as i64 || x2 >= dims.nx as i64 {
                    continue;
                }
                let j = dims.index(z2 as usize, y2 as usize, x2 as usize);
                if m[j] && labels[j] == 0 {
                    labels[j] = count;
                    stack.push(j);
                }
            }
        }
    }
    Labels { grid: Grid::from_vec(dims, labels).unwrap(), count }
}

fn check(dims: Dims, density: f64, seed: u64, connectivity: Connectivity) {
    let mask = random_mask(dims, density, seed);
    let fast = label(&mask, connectivity);
    let slow = flood_fill(&mask, connectivity);
    assert_eq!(fast.count, slow.count, "{dims} ρ={density} seed={seed} {connectivity:?}: component count");
    if let Some(i) = fast.grid.as_slice().iter().zip(slow.grid.as_slice()).position(|(a, b)| a != b) {
        panic!(
            "{dims} ρ={density} seed={seed} {connectivity:?}: voxel {:?} fast {} flood {}",
            dims.coords(i),
            fast.grid.as_slice()[i],
            slow.grid.as_slice()[i]
        );
    }
    // The run form: the same id at every voxel, and each row's runs cover exactly its phase
    // voxels, in increasing x.
    let runs = label_runs(&mask, connectivity);
    assert_eq!(runs.count, slow.count);
    let want = slow.grid.as_slice();
    assert!(
        (0..dims.len()).all(|i| runs.id_at(i) == want[i]),
        "{dims} ρ={density} seed={seed} {connectivity:?}: id_at"
    );
    for r in 0..dims.nz * dims.ny {
        let mut seen = Vec::new();
        runs.for_each_voxel_of_row(r, |i, id| seen.push((i, id)));
        let row: Vec<(usize, u32)> =
            (r * dims.nx..(r + 1) * dims.nx).filter(|&i| want[i] != 0).map(|i| (i, want[i])).collect();
        assert_eq!(seen, row, "{dims} ρ={density} seed={seed} {connectivity:?}: row {r}");
    }
    // The other phase, labeled in place: the flood fill of the complemented mask.
    let other = flood_fill(&mask.map(|&p| !p), connectivity);
    let runs = label_phase_runs(&mask, false, connectivity);
    assert_eq!(runs.count, other.count, "{dims} ρ={density} seed={seed} {connectivity:?}: other phase");
    assert!(
        (0..dims.len()).all(|i| runs.id_at(i) == other.grid.as_slice()[i]),
        "{dims} ρ={density} seed={seed} {connectivity:?}: other phase id_at"
    );
}

const ALL: [Connectivity; 3] = [Connectivity::Six, Connectivity::Eighteen, Connectivity::TwentySix];

fn threshold(c: Connectivity) -> f64 {
    match c {
        Connectivity::Six => 0.3116,
        Connectivity::Eighteen => 0.1373,
        Connectivity::TwentySix => 0.0976,
    }
}

#[test]
fn random_cubes_near_percolation_threshold() {
    for c in ALL {
        for (k, n) in [5usize, 17, 40].into_iter().enumerate() {
            let dims = Dims::new(n, n, n).unwrap();
            for (j, rho) in [threshold(c), 0.8 * threshold(c), 1.25 * threshold(c)].into_iter().enumerate() {
                check(dims, rho, (k * 10 + j) as u64 + 1, c);
            }
        }
    }
}

#[test]
fn sparse_and_dense_boxes() {
    for c in ALL {
        for (seed, dims) in [(1, Dims::new(23, 11, 31)), (2, Dims::new(9, 37, 6)), (3, Dims::new(64, 8, 8))] {
            let dims = dims.unwrap();
            for rho in [0.02, 0.5, 0.95] {
                check(dims, rho, seed, c);
            }
        }
    }
}

#[test]
fn thin_slabs_and_unit_extents() {
    let shapes =
        [(1, 1, 1), (1, 1, 50), (1, 50, 1), (50, 1, 1), (1, 30, 30), (30, 1, 30), (30, 30, 1), (2, 25, 25), (60, 2, 3)];
    for c in ALL {
        for (seed, &(nz, ny, nx)) in shapes.iter().enumerate() {
            let dims = Dims::new(nz, ny, nx).unwrap();
            for rho in [0.3, 0.6] {
                check(dims, rho, seed as u64 + 100, c);
            }
        }
    }
}

#[test]
fn empty_and_full_masks() {
    let dims = Dims::new(13, 7, 9).unwrap();
    for c in ALL {
        let none = label(&Grid::filled(dims, false), c);
        assert_eq!(none.count, 0);
        assert!(none.grid.as_slice().iter().all(|&v| v == 0));
        let all = label(&Grid::filled(dims, true), c);
        assert_eq!(all.count, 1);
        assert!(all.grid.as_slice().iter().all(|&v| v == 1));
    }
}

/// Connectivities differ exactly where they should: two voxels touching only at a corner.
#[test]
fn corner_edge_and_face_contacts() {
    let dims = Dims::new(2, 2, 2).unwrap();
    let corner = Grid::from_fn(dims, |z, y, x| (z, y, x) == (0, 0, 0) || (z, y, x) == (1, 1, 1));
    let edge = Grid::from_fn(dims, |z, y, x| (z, y, x) == (0, 0, 0) || (z, y, x) == (1, 1, 0));
    let counts = |m: &Grid<bool>| ALL.map(|c| label(m, c).count);
    assert_eq!(counts(&corner), [2, 2, 1]);
    assert_eq!(counts(&edge), [2, 1, 1]);
}

/// The numbering contract: ids do not depend on the thread count (slab layout).
#[test]
fn ids_independent_of_thread_count() {
    let dims = Dims::new(48, 20, 20).unwrap();
    let mask = random_mask(dims, 0.2, 7);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| label(&mask, Connectivity::TwentySix))
    };
    let one = run(1);
    for t in [2, 3, 5] {
        let other = run(t);
        assert_eq!(one.count, other.count);
        assert!(one.grid == other.grid, "labels differ between 1 and {t} threads");
    }
}
