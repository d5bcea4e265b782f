//! The D3Q19 velocity set: 19 lattice velocities cᵢ (lattice units, Δx = Δt = 1), their
//! weights wᵢ, and c_s² = 1/3. Direction 0 is rest; directions 2k − 1 and 2k (k = 1…9) are
//! opposite, so the two-relaxation-time collision works on pairs.

/// Number of lattice velocities.
pub const Q: usize = 19;

/// Lattice velocities as (x, y, z) components.
pub const C: [[i32; 3]; Q] = [
    [0, 0, 0],
    [1, 0, 0],
    [-1, 0, 0],
    [0, 1, 0],
    [0, -1, 0],
    [0, 0, 1],
    [0, 0, -1],
    [1, 1, 0],
    [-1, -1, 0],
    [1, -1, 0],
    [-1, 1, 0],
    [1, 0, 1],
    [-1, 0, -1],
    [1, 0, -1],
    [-1, 0, 1],
    [0, 1, 1],
    [0, -1, -1],
    [0, 1, -1],
    [0, -1, 1],
];

/// Weights: 1/3 at rest, 1/18 along the axes (|c|² = 1), 1/36 along the face diagonals (|c|² = 2).
pub const W: [f64; Q] = {
    let mut w = [0.0; Q];
    let mut i = 0;
    while i < Q {
        let c2 = C[i][0] * C[i][0] + C[i][1] * C[i][1] + C[i][2] * C[i][2];
        w[i] = match c2 {
            0 => 1.0 / 3.0,
            1 => 1.0 / 18.0,
            _ => 1.0 / 36.0,
        };
        i += 1;
    }
    w
};

/// The direction opposite to `i`.
pub const fn opposite(i: usize) -> usize {
    if i == 0 {
        0
    } else if i % 2 == 1 {
        i + 1
    } else {
        i - 1
    }
}

/// The direction whose velocity is cᵢ with the components flagged in `flip` ([x, y, z])
/// negated: the specular image of direction `i` in mirror planes normal to those axes.
pub fn reflected(i: usize, flip: [bool; 3]) -> usize {
    let mut c = C[i];
    for (k, f) in flip.iter().enumerate() {
        if *f {
            c[k] = -c[k];
        }
    }
    C.iter().position(|&d| d == c).expect("D3Q19 is closed under reflections")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_give_the_isotropic_moments_of_d3q19() {
        let sum: f64 = W.iter().sum();
        assert!((sum - 1.0).abs() < 1e-15);
        for a in 0..3 {
            for b in 0..3 {
                let m: f64 = (0..Q).map(|i| W[i] * (C[i][a] * C[i][b]) as f64).sum();
                let expect = if a == b { 1.0 / 3.0 } else { 0.0 };
                assert!((m - expect).abs() < 1e-15, "second moment {a}{b} = {m}");
            }
        }
    }

    #[test]
    fn opposite_pairs_and_reflections_are_consistent() {
        for i in 0..Q {
            let o = opposite(i);
            assert_eq!([-C[i][0], -C[i][1], -C[i][2]], C[o]);
            assert_eq!(reflected(i, [true, true, true]), o);
            assert_eq!(reflected(i, [false, false, false]), i);
        }
    }
}
