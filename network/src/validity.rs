//! What the network's permeability is known to miss, and what to tell the user about an
//! image where it does.
//!
//! In very open pore space a pore network's conduits are short passages between wide pores,
//! and its error grows. With the default model (BENCHMARKS.md, "Wide-open conduits") the
//! sphere arrays stay within 7 % down to porosity 0.97 where the image faces cut the spheres
//! but fall to −18 / −31 % at porosity 0.94 / 0.97 where they cut the pores, and flow across
//! cylinder arrays is −28 / −40 % at porosity 0.80 / 0.89 (along them within 3 %). Below
//! porosity 0.75 the errors have either sign and no porosity rule separates them (across
//! cylinder arrays +17 % at porosity 0.70, +3 … +9 % at 0.61 … 0.40), so no caveat is raised
//! there; `poresph compare` measures the error on the image itself.

/// Porosity above which the network's error on the open geometries measured reaches −28 …
/// −40 % (module docs): the nearest points above are cylinder arrays at 0.80 (−28 % across)
/// and sphere arrays at 0.78 (+1 … +4 %); at 0.70 the cylinder errors are +17 % across and −3 %
/// along.
pub const OPEN_ABOVE_POROSITY: f64 = 0.75;

/// The caveats for an image of `porosity` (pore fraction, 0…1): empty up to
/// [`OPEN_ABOVE_POROSITY`], else one sentence each saying what is known and what to do.
pub fn caveats(porosity: f64) -> Vec<String> {
    if porosity > OPEN_ABOVE_POROSITY {
        vec![format!(
            "porosity {porosity:.3} is above {OPEN_ABOVE_POROSITY}: in pore space this open the network's conduits are short passages \
             between wide pores and its error grows (flow across cylinder arrays −28 … −40 % at porosity 0.80 … 0.89; sphere arrays \
             +7 … −31 % at 0.97, depending on where the image box cuts them): check k with `poresph compare`"
        )]
    } else {
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_images_get_one_caveat_and_rocks_none() {
        assert!(caveats(0.26).is_empty());
        assert!(caveats(OPEN_ABOVE_POROSITY).is_empty());
        let c = caveats(0.875);
        assert_eq!(c.len(), 1);
        assert!(c[0].contains("0.875") && c[0].contains("poresph compare"), "{}", c[0]);
    }
}
