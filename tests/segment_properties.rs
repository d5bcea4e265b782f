//! Property tests against brute force: cube dilation, the interface set, Otsu's maximum.

use poresph::network::grid::{Dims, Grid};
use poresph::segment::agreement::{agreement, dilate, interface};
use poresph::segment::histogram::Histogram;
use poresph::segment::otsu::{between_class_variance, otsu_threshold};
use poresph::volume::Samples;
use proptest::prelude::*;

fn grid_strategy() -> impl Strategy<Value = (Dims, Vec<bool>)> {
    (1usize..6, 1usize..6, 1usize..6).prop_flat_map(|(z, y, x)| {
        let d = Dims::new(z, y, x).unwrap();
        (Just(d), proptest::collection::vec(proptest::bool::weighted(0.2), d.len()))
    })
}

proptest! {
    #[test]
    fn dilation_matches_brute_force((d, v) in grid_strategy(), t in 0usize..3) {
        let g = Grid::from_vec(d, v).unwrap();
        let fast = dilate(&g, t);
        let brute = Grid::from_fn(d, |z, y, x| {
            (0..d.len()).any(|j| {
                let (a, b, c) = d.coords(j);
                *g.as_slice().get(j).unwrap() && a.abs_diff(z) <= t && b.abs_diff(y) <= t && c.abs_diff(x) <= t
            })
        });
        prop_assert_eq!(fast, brute);
    }

    #[test]
    fn interface_matches_brute_force((d, v) in grid_strategy()) {
        let mask = Grid::from_vec(d, v.iter().map(|&b| b as u8).collect()).unwrap();
        let fast = interface(&mask);
        let brute = Grid::from_fn(d, |z, y, x| {
            let pore = |a: i64, b: i64, c: i64| {
                a >= 0 && b >= 0 && c >= 0 && (a as usize) < d.nz && (b as usize) < d.ny && (c as usize) < d.nx
                    && *mask.get(a as usize, b as usize, c as usize) == 1
            };
            let (z, y, x) = (z as i64, y as i64, x as i64);
            *mask.get(z as usize, y as usize, x as usize) == 0
                && [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
                    .iter()
                    .any(|(a, b, c)| pore(z + a, y + b, x + c))
        });
        prop_assert_eq!(fast, brute);
    }

    #[test]
    fn identical_sets_agree_perfectly((d, v) in grid_strategy()) {
        let g = Grid::from_vec(d, v).unwrap();
        prop_assume!(g.count_true() > 0);
        let a = agreement(&g, &g, 0);
        prop_assert_eq!((a.precision, a.recall, a.f1), (1.0, 1.0, 1.0));
    }

    #[test]
    fn otsu_split_maximises_between_class_variance_by_brute_force(v in proptest::collection::vec(0u8..=255, 2..200)) {
        let s = Samples::U8(Grid::from_vec(Dims::new(1, 1, v.len()).unwrap(), v.clone()).unwrap());
        let h = Histogram::of(&s);
        match otsu_threshold(&h) {
            Err(_) => prop_assert!(v.iter().all(|&x| x == v[0])),
            Ok(t) => {
                // σ_B² of the split "≤ t", computed directly from the two classes.
                let sigma = |t: f64| {
                    let (c0, c1): (Vec<f64>, Vec<f64>) = v.iter().map(|&x| x as f64).partition(|&x| x <= t);
                    if c0.is_empty() || c1.is_empty() { return 0.0; }
                    let n = v.len() as f64;
                    let m = |c: &[f64]| c.iter().sum::<f64>() / c.len() as f64;
                    (c0.len() as f64 / n) * (c1.len() as f64 / n) * (m(&c0) - m(&c1)).powi(2)
                };
                let best = (0..=255).map(|k| sigma(k as f64)).fold(0.0, f64::max);
                prop_assert!((sigma(t) - best).abs() <= 1e-9 * best.max(1.0), "t {} σ {} best {}", t, sigma(t), best);
                let table = between_class_variance(&h);
                prop_assert!((table[t as usize] - best).abs() <= 1e-9 * best.max(1.0));
            }
        }
    }
}
