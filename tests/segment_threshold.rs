//! Histograms, Otsu thresholds and global thresholding on u8, u16 and f32 volumes; denoising.

use poresph::network::grid::{Dims, Grid};
use poresph::segment::denoise::{gaussian, median3};
use poresph::segment::histogram::{Histogram, Summary};
use poresph::segment::otsu::{between_class_variance, otsu_threshold};
use poresph::segment::threshold::apply_threshold;
use poresph::segment::{PoreIs, SegmentError};
use poresph::volume::Samples;

fn line<T>(v: Vec<T>) -> Grid<T> {
    Grid::from_vec(Dims::new(1, 1, v.len()).unwrap(), v).unwrap()
}

/// Two Gaussians N(m1, s) and N(m2, s), n samples each, from a fixed-seed LCG + Box–Muller.
fn bimodal(m1: f64, m2: f64, s: f64, n: usize) -> Vec<f64> {
    let mut state: u64 = 0x2545F4914F6CDD1D;
    let mut uniform = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut out = Vec::with_capacity(2 * n);
    for k in 0..2 * n {
        let (u1, u2) = (uniform(), uniform());
        let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
        out.push(if k % 2 == 0 { m1 } else { m2 } + s * z);
    }
    out
}

#[test]
fn otsu_hand_computed_case() {
    // Values 10, 10, 20, 60, 60, 60. Splits (ω0, μ0 | ω1, μ1):
    //   {10,10} | {20,60,60,60}: σ_B² = (1/3)(2/3)(50 − 10)² = 3200/9 = 355.6
    //   {10,10,20} | {60,60,60}: σ_B² = (1/2)(1/2)(60 − 40/3)² = 4900/9 = 544.4  ← maximum
    // The maximum is flat over the empty bins 20..59; the middle of that run is 39.
    let s = Samples::U8(line(vec![10u8, 10, 20, 60, 60, 60]));
    let h = Histogram::of(&s);
    let var = between_class_variance(&h);
    assert!((var[10] - 3200.0 / 9.0).abs() < 1e-9 && (var[20] - 4900.0 / 9.0).abs() < 1e-9);
    assert!((var[59] - 4900.0 / 9.0).abs() < 1e-9 && var[60] < 1e-9);
    assert_eq!(otsu_threshold(&h).unwrap(), 39.0);
    let seg = apply_threshold(&s, 39.0, PoreIs::Dark);
    assert_eq!(seg.mask.as_slice(), [1, 1, 1, 0, 0, 0]);
    assert_eq!(apply_threshold(&s, 39.0, PoreIs::Bright).mask.as_slice(), [0, 0, 0, 1, 1, 1]);
}

#[test]
fn otsu_on_overlapping_f32_gaussians_splits_at_the_midpoint() {
    // N(80, 10) and N(120, 10), equal weights: by symmetry σ_B² peaks at 100. The estimate moves
    // with the sample's asymmetry; with 20k samples per class the class means carry noise of
    // 10/√20000 ≈ 0.07 and the bin width is ≈ 0.03, so |t − 100| < 1 is a wide bound that a
    // wrong formula (e.g. a threshold at a class mean, 20 away) cannot meet.
    let v: Vec<f32> = bimodal(80.0, 120.0, 10.0, 20_000).into_iter().map(|x| x as f32).collect();
    let s = Samples::F32(line(v));
    let t = otsu_threshold(&Histogram::of(&s)).unwrap();
    assert!((t - 100.0).abs() < 1.0, "{t}");
}

#[test]
fn otsu_on_separated_modes_takes_the_middle_of_the_gap() {
    // u16 modes at 1000 and 30 000 (σ 500): range > 4096 values, so 4096 bins of ≈ 7.3.
    // σ_B² is flat over the empty bins between the classes; the rule takes the middle of that
    // run, i.e. the midpoint of the largest class-0 value and the smallest class-1 value, to
    // within one bin.
    let v: Vec<u16> = bimodal(1000.0, 30_000.0, 500.0, 20_000).into_iter().map(|x| x.round() as u16).collect();
    let top0 = *v.iter().filter(|&&x| x < 15_000).max().unwrap() as f64;
    let bot1 = *v.iter().filter(|&&x| x > 15_000).min().unwrap() as f64;
    let s = Samples::U16(line(v));
    let h = Histogram::of(&s);
    assert!(!h.unit_bins && h.counts.len() == 4096);
    let t = otsu_threshold(&h).unwrap();
    assert!((t - (top0 + bot1) / 2.0).abs() <= 1.5 * h.width, "{t} vs gap {top0}..{bot1}");
    assert_eq!(apply_threshold(&s, t, PoreIs::Dark).pore_voxels, 20_000);
}

#[test]
fn narrow_u16_gets_exact_unit_bins() {
    let s = Samples::U16(line(vec![1000u16, 1001, 1002, 1010, 1011, 1012]));
    let h = Histogram::of(&s);
    assert!(h.unit_bins && h.lo == 1000.0 && h.counts.len() == 13);
    let t = otsu_threshold(&h).unwrap();
    assert!((1002.0..1010.0).contains(&t), "{t}");
    assert_eq!(apply_threshold(&s, t, PoreIs::Dark).pore_voxels, 3);
}

#[test]
fn manual_threshold_on_f32_and_u16() {
    let f = Samples::F32(line(vec![-1.5f32, 0.0, 0.25, 3.0]));
    assert_eq!(apply_threshold(&f, 0.0, PoreIs::Dark).mask.as_slice(), [1, 1, 0, 0]);
    assert_eq!(apply_threshold(&f, 0.0, PoreIs::Bright).mask.as_slice(), [0, 0, 1, 1]);
    let u = Samples::U16(line(vec![100u16, 40_000, 65_535]));
    assert_eq!(apply_threshold(&u, 40_000.0, PoreIs::Dark).pore_voxels, 2);
}

#[test]
fn constant_image_has_no_otsu_threshold_and_one_phase_is_reported() {
    let s = Samples::U8(Grid::filled(Dims::new(2, 3, 4).unwrap(), 77));
    assert!(matches!(otsu_threshold(&Histogram::of(&s)), Err(SegmentError::Constant { value }) if value == 77.0));
    let seg = apply_threshold(&s, 10.0, PoreIs::Dark);
    let msg = seg.require_two_phases().unwrap_err().to_string();
    assert!(msg.contains("all solid") && msg.contains("24 voxels"), "{msg}");
    let seg = apply_threshold(&s, 100.0, PoreIs::Dark);
    assert!(seg.require_two_phases().unwrap_err().to_string().contains("all pore"));
}

#[test]
fn summary_statistics_are_exact_for_integers() {
    let s = Samples::U8(line((0..=100u8).collect()));
    let h = Histogram::of(&s);
    let sum = Summary::of(&s, &h);
    assert_eq!((sum.min, sum.max, sum.mean), (0.0, 100.0, 50.0));
    // Population std of 0..=100: sqrt((101² − 1)/12) = sqrt(850).
    assert!((sum.std - 850f64.sqrt()).abs() < 1e-9);
    assert_eq!(h.percentile(50.0), 50.0);
    assert_eq!(h.percentile(1.0), 1.0); // ceil(1.01) = 2nd value
}

#[test]
fn shipped_soil_otsu_matches_the_sidecar_record() {
    // The sidecar records a 2-class Otsu threshold of 128 with porosity 0.385115 (gray ≤ 128),
    // computed when the sample was converted. Grey values 129–133 do not occur in this scan,
    // so σ_B² is flat for thresholds 128–133; that tool took the first, we take the middle (130).
    // The segmentation, hence the porosity, must be identical.
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("datasets/soil_emsl_beanbucket/soil_100x500x500_gray.raw.gz");
    let v = poresph::io::read_volume(&p, &Default::default()).unwrap();
    let t = otsu_threshold(&Histogram::of(&v.samples)).unwrap();
    assert_eq!(t, 130.0);
    assert_eq!(apply_threshold(&v.samples, t, PoreIs::Dark).pore_voxels, 9_627_868);
    // 0.385115 × 25e6
}

#[test]
fn median_removes_an_outlier_and_keeps_a_step() {
    let d = Dims::new(5, 5, 5).unwrap();
    let mut g = Grid::from_fn(d, |_, _, x| if x < 2 { 10u8 } else { 200 });
    *g.get_mut(2, 2, 3) = 0;
    let Samples::U8(m) = median3(&Samples::U8(g)) else { panic!() };
    assert_eq!(*m.get(2, 2, 3), 200);
    assert_eq!(m, Grid::from_fn(d, |_, _, x| if x < 2 { 10u8 } else { 200 }));
}

#[test]
fn gaussian_keeps_constants_and_the_mass_of_a_bump() {
    let d = Dims::new(9, 9, 9).unwrap();
    let Samples::F32(c) = gaussian(&Samples::F32(Grid::filled(d, 5.0)), 1.2).unwrap() else { panic!() };
    assert!(c.as_slice().iter().all(|v| (v - 5.0).abs() < 1e-5));
    let mut g = Grid::filled(Dims::new(21, 21, 21).unwrap(), 0.0f32);
    *g.get_mut(10, 10, 10) = 1000.0;
    let Samples::F32(b) = gaussian(&Samples::F32(g), 1.0).unwrap() else { panic!() };
    // Normalised taps and a bump 10 voxels (> 3σ) from every border: total mass is kept.
    let total: f64 = b.as_slice().iter().map(|&v| v as f64).sum();
    assert!((total - 1000.0).abs() < 1e-2, "{total}");
    // Peak: 1000 × (centre tap)³ with taps e^{-k²/2} normalised over |k| ≤ ⌈4σ⌉ = 4 (= 63.494).
    let norm: f64 = (-4i32..=4).map(|k| (-(k * k) as f64 / 2.0).exp()).sum();
    let peak = 1000.0 / norm.powi(3);
    assert!((*b.get(10, 10, 10) as f64 - peak).abs() < 1e-3, "{} vs {peak}", b.get(10, 10, 10));
    assert!(gaussian(&Samples::F32(b), -1.0).is_err());
}
