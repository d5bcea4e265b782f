//! Gaussian blobs (porespy `generators.blobs`): uniform white noise, Gaussian-filtered, then
//! thresholded at the quantile that gives the target porosity. Seeded (xoshiro256++).

use super::error::{require, Range};
use super::{dims_of, try_grid, GenerateError, Sample};
use poresph_network::gaussian::gaussian_filter;
use poresph_network::grid::Grid;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use serde_json::json;

/// Parameters of a blob sample.
#[derive(Clone, Debug)]
pub struct Blobs {
    /// Box shape `[nz, ny, nx]`, voxels.
    pub dims: [usize; 3],
    /// Target porosity in [0, 1]; met exactly (quantile threshold) unless filtered values tie.
    pub porosity: f64,
    /// Blob size control as in porespy: σ = mean(dims) / (40 · blobiness) voxels; larger
    /// blobiness gives smaller, more numerous blobs.
    pub blobiness: f64,
    /// RNG seed.
    pub seed: u64,
}

/// Generates [`Blobs`]. Memory ≈ 9 bytes per voxel at peak (f32 field, f32 scratch, mask).
pub fn blobs(p: &Blobs) -> Result<Sample, GenerateError> {
    let dims = dims_of(p.dims)?;
    let unit = Range::Interval { low: 0.0, low_closed: true, high: 1.0, high_closed: true };
    require("target porosity", p.porosity, unit)?;
    require("blobiness", p.blobiness, Range::Positive)?;
    let sigma = (dims.nz + dims.ny + dims.nx) as f64 / 3.0 / (40.0 * p.blobiness);
    // A filter wider than the box smooths the noise into one blob, and its kernel (9σ taps)
    // would cost time and memory without bound as blobiness → 0.
    let widest = dims.nz.max(dims.ny).max(dims.nx);
    if sigma > widest as f64 {
        let least = p.blobiness * sigma / widest as f64;
        return Err(GenerateError::BlobsWiderThanBox { blobiness: p.blobiness, sigma, widest, least });
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(p.seed);
    // Centred noise: the filtered field then clusters around 0, where f32 is fine-grained, not
    // around 0.5 (ulp 6e-8), where a 512³ field has so many ties that the threshold misses φ.
    let mut field = try_grid(dims, 0f32)?;
    field.as_mut_slice().iter_mut().for_each(|v| *v = rng.random::<f32>() - 0.5);
    gaussian_filter(&mut field, sigma);
    let field = field.into_vec();
    // The k smallest values become pore: k = round(φ N) voxels exactly (ties have probability 0).
    let k = (p.porosity * dims.len() as f64).round() as usize;
    let threshold = if k >= field.len() {
        f32::INFINITY
    } else {
        let mut copy = field.clone();
        *copy.select_nth_unstable_by(k, f32::total_cmp).1
    };
    let pore = Grid::from_vec(dims, field.into_iter().map(|v| v < threshold).collect()).expect("length matches dims");
    Ok(Sample {
        pore,
        kind: "blobs",
        parameters: json!({
            "dims": p.dims, "target_porosity": p.porosity, "blobiness": p.blobiness, "sigma_voxels": sigma,
            "seed": p.seed, "rng": "xoshiro256++ (rand 0.10), uniform noise on [-0.5, 0.5)",
            "filter": "gaussian, taps to ceil(4 sigma), edges replicated (poresph_network::gaussian)",
        }),
        analytic: None,
    })
}
