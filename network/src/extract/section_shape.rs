//! Shape descriptors of a planar voxel section: convexity θ, elongation γ and the seed model's
//! combined shape parameter ξ = θ^(1/3) / γ^(1/2).
//!
//! Definitions (the section is the union of its unit squares, cell `(u, v)` covering
//! [u, u+1] × [v, v+1]):
//! - θ = A / A_hull, the area over the area of its convex hull: 1 for a rectangle, < 1 for a
//!   concave (slit-like, crescent, star) section, always in (0, 1].
//! - γ = √(λ₁/λ₂), λ₁ ≥ λ₂ the principal second moments of area about the centroid: the aspect
//!   ratio w/h of a w × h rectangle, 1 for a square or a disc, always ≥ 1.
//! - ξ = θ^(1/3) / γ^(1/2) ∈ (0, 1]: 1 for compact convex sections, smaller for concave or
//!   elongated ones.
//!
//! These are the definitions poresph uses for the user's α(ξ) table in the seed conduit
//! model ([`crate::conductance`]); a table calibrated with other definitions of θ and γ must be
//! converted to these first.

use super::section::Section;

/// Convexity θ = A / A_hull (dimensionless, in (0, 1]); 0 for an empty section.
pub fn convexity(s: &Section) -> f64 {
    if s.cells.is_empty() {
        return 0.0;
    }
    let mut pts: Vec<(i64, i64)> = s
        .cells
        .iter()
        .flat_map(|&(u, v)| {
            let (u, v) = (u as i64, v as i64);
            [(u, v), (u + 1, v), (u, v + 1), (u + 1, v + 1)]
        })
        .collect();
    pts.sort_unstable();
    pts.dedup();
    let hull = convex_hull(&pts);
    // Shoelace on integer corners: twice the area, exact.
    let twice: i64 = (0..hull.len())
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum();
    s.area() / (twice.abs() as f64 / 2.0)
}

/// Elongation γ = √(λ₁/λ₂) ≥ 1 of the principal second moments of area; 1 for an empty section.
pub fn elongation(s: &Section) -> f64 {
    if s.cells.is_empty() {
        return 1.0;
    }
    let [iuu, ivv, iuv] = s.second_moments();
    let mean = 0.5 * (iuu + ivv);
    let half_gap = (0.25 * (iuu - ivv).powi(2) + iuv * iuv).sqrt();
    // λ₂ ≥ n/12 > 0: the 1/12 terms keep the tensor positive definite.
    ((mean + half_gap) / (mean - half_gap)).sqrt()
}

/// ξ = θ^(1/3) / γ^(1/2) of a section (dimensionless, in (0, 1]).
pub fn xi(s: &Section) -> f64 {
    convexity(s).cbrt() / elongation(s).sqrt()
}

/// Andrew's monotone chain on sorted, deduplicated points; counter-clockwise, no collinear points.
fn convex_hull(pts: &[(i64, i64)]) -> Vec<(i64, i64)> {
    let cross = |o: (i64, i64), a: (i64, i64), b: (i64, i64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut hull: Vec<(i64, i64)> = Vec::with_capacity(2 * pts.len());
    for chain in [pts.to_vec(), pts.iter().rev().copied().collect()] {
        let start = hull.len();
        for p in chain {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0 {
                hull.pop();
            }
            hull.push(p);
        }
        // The last point of each chain is the first of the other.
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(cells: Vec<(i32, i32)>) -> Section {
        let walls = vec![[true; 4]; cells.len()];
        Section { cells, walls, image_sides: 0 }
    }

    fn rect(w: i32, h: i32) -> Section {
        section((0..w).flat_map(|u| (0..h).map(move |v| (u, v))).collect())
    }

    #[test]
    fn rectangle_is_convex_with_its_aspect_ratio() {
        let r = rect(8, 2);
        assert!((convexity(&r) - 1.0).abs() < 1e-15);
        assert!((elongation(&r) - 4.0).abs() < 1e-12, "{}", elongation(&r));
        assert!((xi(&r) - 0.5).abs() < 1e-12);
        assert!((xi(&rect(5, 5)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn l_shape_convexity_by_hand() {
        // 3 × 3 square minus its 2 × 2 top-right corner: area 5. Hull corners (0,0) (3,0)
        // (3,1) (1,3) (0,3): area 9 − triangle (3,1)-(3,3)-(1,3) of 2 = 7.
        let l = section(vec![(0, 0), (1, 0), (2, 0), (0, 1), (0, 2)]);
        assert!((convexity(&l) - 5.0 / 7.0).abs() < 1e-15, "{}", convexity(&l));
        // Symmetric about the diagonal: principal axes along (1,1) and (1,−1), γ > 1.
        assert!(elongation(&l) > 1.0);
    }

    #[test]
    fn single_cell_and_line() {
        assert!((xi(&section(vec![(3, -2)])) - 1.0).abs() < 1e-15);
        // A 1 × n line: γ = n exactly (second moments n³/12 and n/12).
        let line = section((0..6).map(|u| (u, 0)).collect());
        assert!((elongation(&line) - 6.0).abs() < 1e-12);
    }
}
