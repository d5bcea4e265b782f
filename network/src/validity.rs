//! What the network's permeability is known to miss, and what to tell the user about an
//! image where it does.
//!
//! In very open pore space a pore network's conduits are short passages between wide pores,
//! the regime its conduit model is least measured in. With the default model
//! (bench/archive/2026-12-25-network-wall-free-contacts.md) SC sphere arrays are within 8 % of
//! Zick & Homsy down to porosity 0.97 wherever the image faces cut them (−8 … +1 % at 0.93 …
//! 0.97), and flow across square cylinder arrays is +6 / +14 % of the direct solve at porosity
//! 0.80 / 0.89 (along them within 5 %). Below porosity 0.75 the errors have either sign and no
//! porosity rule separates them (across cylinder arrays +16 % at porosity 0.70, +2 … +8 % at
//! 0.61 … 0.40), so no caveat is raised there; `poresph compare` measures the error on the image
//! itself.

/// Porosity above which the network's conduits are short passages between wide pores and the
/// caveat is raised (module docs): the open geometries measured above it are cylinder arrays at
/// 0.80 / 0.89 (+6 / +14 % across) and SC sphere arrays at 0.78 … 0.97 (c = 0.216 at 48
/// voxels per cell: −4.5 / −0.4 %; −8 … +1 % at 0.93 … 0.97); at 0.70 the cylinder errors are
/// +16 % across and −3 % along.
pub const OPEN_ABOVE_POROSITY: f64 = 0.75;

/// Equal-area throat radius (voxels) below which a throat is under about three voxels across:
/// one lattice node per voxel resolves such a throat's parabolic profile with one or two
/// nodes, and the node average overestimates the flux of a channel one node wide by 50 %
/// (plane Poiseuille sampled at the node, `lbm/tests/exact_flows.rs`).
pub const THIN_THROAT_RADIUS: f64 = 1.5;

/// Share of the throats below [`THIN_THROAT_RADIUS`] from which the one-node direct solve is
/// not a reference for the network. Measured with `poresph lbm --inlet mirror` on 1 and 2
/// lattice nodes per voxel (bench/archive/2026-12-23-converged-rock-references.md): a Ketton
/// 48³ crop with 32 % of its throats thin falls 25 % from one node to two along x, where
/// Leopard 100³ (8 % thin in its 50³ crop) falls 8.8 % (a one-node error of 10–20 % against
/// its limit). The share says how far the one-node solve is from a reference, not how far the
/// network is: against the converged limits the network's k is ×0.95 … ×1.12 on those rock
/// crops and a Finney 40³ crop (bench/archive/2026-12-25-network-body-layers.md), and against
/// the extrapolated direct solve ×0.61 … ×1.11 on six crop-axes of generated blob crops that
/// the caveat also reaches, 20–31 % of their throats thin
/// (bench/archive/2026-12-25-network-blob-throats.md).
pub const THIN_SHARE: f64 = 0.2;

/// The caveats for an image of `porosity` (pore fraction, 0…1) whose network has throats of
/// `throat_areas` (voxel²): one sentence each saying what is known and what to do, empty when
/// nothing applies.
pub fn caveats(porosity: f64, throat_areas: &[f64]) -> Vec<String> {
    let mut out: Vec<String> = open_caveat(porosity).into_iter().collect();
    out.extend(thin_throat_caveat(throat_areas));
    out
}

/// The caveat for thin throats ([`THIN_THROAT_RADIUS`], [`THIN_SHARE`]), if it applies.
fn thin_throat_caveat(throat_areas: &[f64]) -> Option<String> {
    if throat_areas.is_empty() {
        return None;
    }
    let limit = std::f64::consts::PI * THIN_THROAT_RADIUS * THIN_THROAT_RADIUS;
    let share = throat_areas.iter().filter(|&&a| a < limit).count() as f64 / throat_areas.len() as f64;
    (share >= THIN_SHARE).then(|| {
        format!(
            "{:.0} % of the throats are under {:.1} voxels across (equal-area diameter): the direct solve at one \
             lattice node per voxel overestimates their flux (by 50 % for a channel one voxel wide) and is not a \
             reference for this image; use `poresph lbm --refine 1,2,3` (or `compare --refine 1,2,3`) and read k \
             against the extrapolated value. Against such a reference the network's k was 0.95–1.12 times the \
             direct solve's on rock crops (Ketton, Leopard, Finney) but 0.61–1.11 times on generated blob crops \
             (porosity 0.3), whose wide narrowing throats it makes 0.46–0.71 times as conductive as the direct \
             solve does",
            100.0 * share,
            2.0 * THIN_THROAT_RADIUS
        )
    })
}

/// The caveat for very open images ([`OPEN_ABOVE_POROSITY`]), if it applies.
fn open_caveat(porosity: f64) -> Option<String> {
    if porosity > OPEN_ABOVE_POROSITY {
        Some(format!(
            "porosity {porosity:.3} is above {OPEN_ABOVE_POROSITY}: in pore space this open the network's conduits are short passages \
             between wide pores, and its error on the open geometries measured reaches +14 % (flow across cylinder arrays +6 … +14 % \
             at porosity 0.80 … 0.89; sphere arrays −8 … +1 % at 0.93 … 0.97, depending on where the image box cuts them): check k \
             with `poresph compare`"
        ))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_images_get_one_caveat_and_rocks_none() {
        let wide = [50.0; 4];
        assert!(caveats(0.26, &wide).is_empty());
        assert!(caveats(OPEN_ABOVE_POROSITY, &wide).is_empty());
        let c = caveats(0.875, &wide);
        assert_eq!(c.len(), 1);
        assert!(c[0].contains("0.875") && c[0].contains("poresph compare"), "{}", c[0]);
    }

    /// One throat in four of one voxel (area 1 voxel², radius 0.56) is 25 % thin: the caveat;
    /// one in ten is not; a 3 × 3 throat (radius 1.69) is not thin.
    #[test]
    fn thin_throats_get_the_refinement_caveat() {
        let c = caveats(0.2, &[1.0, 20.0, 30.0, 40.0]);
        assert_eq!(c.len(), 1);
        assert!(c[0].starts_with("25 % of the throats") && c[0].contains("--refine 1,2,3"), "{}", c[0]);
        assert!(!c[0].contains("  "), "one space between words: {}", c[0]);
        assert!(caveats(0.2, &[1.0, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0]).is_empty());
        assert!(caveats(0.2, &[9.0; 3]).is_empty());
        assert!(caveats(0.2, &[]).is_empty());
    }
}
