//! The exact Stokes flow through a *voxelised* channel section: ∫w dA of ∇²w = −1 on a 2-D
//! pore mask (w = 0 on the outline), i.e. Q μ / G of a straight channel with that staircase
//! section, in voxel⁴ (voxel edge 1).
//!
//! A staircase disc is not a disc: its flow differs from Hagen–Poiseuille with the same area by
//! 5–10 %, so a solver run on a voxel image must be judged against the flow through the voxels
//! it was given. Computed by cell-centred 5-point finite differences with each voxel split into
//! m × m cells (mirror ghosts put w = 0 on the cell faces of the outline), solved by plain CG to
//! a relative residual of 1e-12, and extrapolated from m = 4, 8, 16 with the observed order
//! (the re-entrant staircase corners make it less than 2).

/// ∫w dA on `mask` (`mask[u][v]`, `true` = pore) with `m × m` cells per voxel.
pub fn section_flux_fd(mask: &[Vec<bool>], m: usize) -> f64 {
    let nu = mask.len() * m;
    let nv = mask.first().map_or(0, Vec::len) * m;
    let inside = |a: usize, b: usize| mask[a / m][b / m];
    let n = nu * nv;
    let h2 = 1.0 / (m * m) as f64;
    let apply = |x: &[f64], y: &mut [f64]| {
        for a in 0..nu {
            for b in 0..nv {
                let k = a * nv + b;
                if !inside(a, b) {
                    y[k] = 0.0;
                    continue;
                }
                let mut s = 0.0;
                for (da, db) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                    let (aa, bb) = (a as i64 + da, b as i64 + db);
                    let nb = aa >= 0
                        && bb >= 0
                        && (aa as usize) < nu
                        && (bb as usize) < nv
                        && inside(aa as usize, bb as usize);
                    if nb {
                        s += x[k] - x[aa as usize * nv + bb as usize];
                    } else {
                        s += 2.0 * x[k];
                    }
                }
                y[k] = s;
            }
        }
    };
    let b: Vec<f64> = (0..n).map(|k| if inside(k / nv, k % nv) { h2 } else { 0.0 }).collect();
    let mut x = vec![0.0; n];
    let mut r = b.clone();
    let mut p = r.clone();
    let mut ap = vec![0.0; n];
    let mut rr: f64 = r.iter().map(|v| v * v).sum();
    let bn = rr.sqrt();
    if bn == 0.0 {
        return 0.0;
    }
    for _ in 0..100_000 {
        apply(&p, &mut ap);
        let alpha = rr / p.iter().zip(&ap).map(|(a, b)| a * b).sum::<f64>();
        for k in 0..n {
            x[k] += alpha * p[k];
            r[k] -= alpha * ap[k];
        }
        let rn: f64 = r.iter().map(|v| v * v).sum();
        if rn.sqrt() < 1e-12 * bn {
            break;
        }
        let beta = rn / rr;
        rr = rn;
        for k in 0..n {
            p[k] = r[k] + beta * p[k];
        }
    }
    x.iter().sum::<f64>() * h2
}

/// The extrapolated flux of [`section_flux_fd`] from 4, 8 and 16 cells per voxel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionFlux {
    /// The fluxes at m = 4, 8, 16.
    pub levels: [f64; 3],
    /// Observed order log2((q4 − q8)/(q8 − q16)).
    pub order: f64,
    /// Richardson extrapolation with that order (voxel⁴).
    pub extrapolated: f64,
}

/// [`SectionFlux`] of `mask`.
pub fn section_flux(mask: &[Vec<bool>]) -> SectionFlux {
    let levels = [4, 8, 16].map(|m| section_flux_fd(mask, m));
    let [q4, q8, q16] = levels;
    let order = ((q4 - q8) / (q8 - q16)).log2();
    SectionFlux { levels, order, extrapolated: q16 + (q16 - q8) / (2f64.powf(order) - 1.0) }
}

/// Staircase disc of radius `r` voxels on an `n × n` section: voxel (u, v) is pore when its
/// centre lies strictly inside the circle about (cu, cv).
pub fn disc(n: usize, cu: f64, cv: f64, r: f64) -> Vec<Vec<bool>> {
    (0..n).map(|u| (0..n).map(|v| (u as f64 - cu).powi(2) + (v as f64 - cv).powi(2) < r * r).collect()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_of_voxels_is_the_square_duct() {
        // 6 x 6 pore voxels inside a solid frame: the exact duct coefficient times 6⁴.
        let mask: Vec<Vec<bool>> =
            (0..8).map(|u| (0..8).map(|v| (1..7).contains(&u) && (1..7).contains(&v)).collect()).collect();
        let s = section_flux(&mask);
        let exact = crate::SQUARE_DUCT_Q_COEFF * 6f64.powi(4);
        assert!((s.extrapolated / exact - 1.0).abs() < 1e-4, "{s:?} vs {exact}");
    }
}
