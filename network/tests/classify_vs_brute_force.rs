//! Per-component voxel counts, bounding boxes and faces against a direct per-voxel tally, on
//! random volumes with many components crossing the parallel slab boundaries.

use poresph_network::classify::{classify, classify_runs, Faces};
use poresph_network::grid::{Axis, Dims, Grid};
use poresph_network::labeling::{label, label_runs, Connectivity};

#[test]
fn component_statistics_match_a_direct_tally() {
    let mut state = 0x1234_5678_9abc_def1u64;
    for (dims, rho) in [((30, 17, 23), 0.1), ((50, 9, 9), 0.35), ((3, 40, 41), 0.25), ((1, 1, 7), 0.5)] {
        let dims = Dims::new(dims.0, dims.1, dims.2).unwrap();
        let mask = Grid::from_fn(dims, |_, _, _| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 <= rho
        });
        let labels = label(&mask, Connectivity::TwentySix);
        let got = classify(&labels, Connectivity::TwentySix);
        let n = labels.count as usize;
        let mut voxels = vec![0u64; n];
        let mut min = vec![[u32::MAX; 3]; n];
        let mut max = vec![[0u32; 3]; n];
        for (i, &id) in labels.grid.as_slice().iter().enumerate() {
            if id == 0 {
                continue;
            }
            let (z, y, x) = dims.coords(i);
            let k = id as usize - 1;
            voxels[k] += 1;
            for (d, v) in [z, y, x].into_iter().enumerate() {
                min[k][d] = min[k][d].min(v as u32);
                max[k][d] = max[k][d].max(v as u32);
            }
        }
        assert_eq!(got.components.len(), n);
        for (k, c) in got.components.iter().enumerate() {
            assert_eq!(c.id as usize, k + 1);
            assert_eq!(c.voxels, voxels[k], "{dims} component {}", k + 1);
            assert_eq!((c.bbox.min, c.bbox.max), (min[k], max[k]), "{dims} component {}", k + 1);
            for axis in Axis::ALL {
                let d = axis.dims_index();
                let n_axis = dims.extent(axis) as u32;
                assert_eq!(c.faces.0 & Faces::low(axis) != 0, min[k][d] == 0);
                assert_eq!(c.faces.0 & Faces::high(axis) != 0, max[k][d] == n_axis - 1);
            }
        }
        let total: u64 = voxels.iter().sum();
        assert_eq!(got.phase.voxels, total);
        assert_eq!(got.phase.voxels, mask.count_true() as u64);
        assert_eq!(got.percolating_any.voxels + got.blind.voxels + got.isolated.voxels, total);
        // From the runs, without a label volume: the same classification.
        let runs = classify_runs(&label_runs(&mask, Connectivity::TwentySix), Connectivity::TwentySix);
        assert_eq!(runs.components, got.components, "{dims}: run classification");
        assert_eq!(
            (runs.phase, runs.percolating, runs.blind, runs.isolated),
            (got.phase, got.percolating, got.blind, got.isolated)
        );
    }
}
