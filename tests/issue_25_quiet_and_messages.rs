//! Regressions of issue 25: `--quiet` prints nothing but errors in every subcommand (it used
//! to leave the tables of `pores` and `network` and the lines of `segment`), and messages fit
//! the input (a TIFF has no sidecar; "1 pore component"); every subcommand names a missing or bad file.

mod common;

use assert_cmd::Command;
use common::{fails, write_sample};
use std::path::Path;

fn poresph(args: &[&str]) -> assert_cmd::assert::Assert {
    Command::cargo_bin("poresph").unwrap().args(args).assert()
}

/// Runs `args` with `--quiet` and asserts success with empty stdout and stderr.
fn silent(args: &[&str]) {
    let out = poresph(&[&["--quiet"], args].concat()).success().get_output().clone();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(stdout.is_empty() && stderr.is_empty(), "{args:?} printed\n{stdout}\n{stderr}");
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A tube of radius 3 voxels along x in a 12 × 12 × 16 box, 1 µm voxels.
fn tube(dir: &Path) -> std::path::PathBuf {
    write_sample(dir, "tube", [12, 12, 16], Some(1e-6), |z, y, _| {
        let (dz, dy) = (z as f64 - 5.5, y as f64 - 5.5);
        dz * dz + dy * dy <= 9.0
    })
}

#[test]
fn quiet_silences_every_subcommand_but_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let img = tube(d);
    let json = d.join("out.json");
    silent(&["info", s(&img), "--json", s(&json)]);
    silent(&["pores", s(&img), "--json", s(&json)]);
    silent(&["network", s(&img), "--json", s(&json)]);
    silent(&["lbm", s(&img), "--axis", "x", "--max-steps", "200", "--json", s(&json)]);
    silent(&["generate", "tube", "--dims", "8,8,8", "--radius", "3", "-o", s(&d.join("gen.raw"))]);
    // A grayscale volume: 0 … 255 in a ramp, no pore value.
    let gray: Vec<u8> = (0..8 * 8 * 8).map(|i| (i % 256) as u8).collect();
    std::fs::write(d.join("gray.raw"), gray).unwrap();
    std::fs::write(d.join("gray.json"), r#"{"dims": [8, 8, 8], "dtype": "uint8"}"#).unwrap();
    silent(&["segment", s(&d.join("gray.raw")), "-o", s(&d.join("seg.tif")), "--json", s(&json)]);
    let (_scene_dir, scene) = common::write_scene(common::BENCH_PLATES);
    silent(&["sph", "run", s(&scene), "--json", s(&json)]);
    silent(&["sph", "bench", "poiseuille-2d", "--resolution", "8", "--json", s(&json)]);
    silent(&["sph", "image", s(&img), "--axis", "x", "--per-voxel", "1", "--max-steps", "100", "--json", s(&json)]);
    silent(&["compare", s(&img), "--axis", "x", "--models", "network", "--json", s(&json)]);
    silent(&["transport", s(&img), "--axis", "x", "--diffusivity", "1e-9", "--peclet", "1", "--json", s(&json)]);
    // Errors still print, once, with the file.
    let err = poresph(&["--quiet", "pores", s(&d.join("nothere.raw"))]).code(2).get_output().stderr.clone();
    let err = String::from_utf8_lossy(&err);
    assert!(err.starts_with("poresph: error: ") && err.contains("nothere.raw"), "{err}");
}

#[test]
fn a_tiff_without_voxel_size_is_told_about_its_tags_not_a_sidecar() {
    let dir = tempfile::tempdir().unwrap();
    let tif = dir.path().join("tube.tif");
    let mask = poresph_network::grid::Grid::from_fn(poresph_network::grid::Dims::new(6, 6, 6).unwrap(), |_, y, _| {
        (2..4).contains(&y) as u8
    });
    poresph::io::tiff::write_stack(&tif, &mask, &Default::default()).unwrap();
    let err = poresph(&["network", s(&tif), "--pore-value", "1"]).code(2).get_output().stderr.clone();
    let err = String::from_utf8_lossy(&err);
    assert!(err.contains("tube.tif") && err.contains("TIFF") && err.contains("--voxel-size"), "{err}");
    assert!(!err.contains("sidecar"), "{err}");
}

#[test]
fn one_component_is_singular() {
    let dir = tempfile::tempdir().unwrap();
    let img = tube(dir.path());
    let out = poresph(&["network", s(&img), "--axis", "x"]).success().get_output().stdout.clone();
    let out = String::from_utf8_lossy(&out);
    assert!(out.contains(", 1 pore component\n"), "{out}");
}

#[test]
fn a_missing_scene_is_named() {
    let err = poresph(&["sph", "run", "nothere.toml"]).code(2).get_output().stderr.clone();
    let err = String::from_utf8_lossy(&err);
    assert!(err.starts_with("poresph: error: nothere.toml: "), "{err}");
}

/// Every subcommand that reads or writes a file names it when it is missing, unreadable or
/// unwritable: one line, exit 2, no panic.
#[test]
fn every_subcommand_names_a_missing_or_bad_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let img = tube(d);
    let missing = d.join("nothere.raw");
    let m = s(&missing);
    let seg = d.join("seg.tif");
    for args in [
        vec!["info", m],
        vec!["pores", m],
        vec!["segment", m, "-o", s(&seg)],
        vec!["network", m],
        vec!["lbm", m],
        vec!["compare", m],
        vec!["transport", m, "--diffusivity", "1e-9", "--peclet", "1"],
        vec!["sph", "image", m],
    ] {
        fails(&args, &["nothere.raw"]);
    }
    fails(&["sph", "run", s(&d.join("nothere.toml"))], &["nothere.toml"]);
    std::fs::write(d.join("bad.toml"), "dimension = [").unwrap();
    fails(&["sph", "run", s(&d.join("bad.toml"))], &["bad.toml"]);
    // A sidecar that is not JSON.
    std::fs::write(d.join("junk.raw"), [0u8; 8]).unwrap();
    std::fs::write(d.join("junk.json"), "{").unwrap();
    fails(&["network", s(&d.join("junk.raw"))], &["junk.json"]);
    fails(&["network", s(&img), "--conductance", &format!("seed-table:{}", s(&d.join("alpha.csv")))], &["alpha.csv"]);
    // Outputs into a directory that does not exist.
    let gone = d.join("gone");
    let out = |name: &str| gone.join(name).to_str().unwrap().to_string();
    let (json, raw) = (out("out.json"), out("gen.raw"));
    fails(&["generate", "tube", "--dims", "8,8,8", "--radius", "3", "-o", &raw], &["gen.raw"]);
    fails(&["network", s(&img), "--json", &json], &["out.json"]);
    fails(&["sph", "bench", "poiseuille-2d", "--resolution", "8", "--json", &json], &["out.json"]);
    let plot = d.join("plot");
    let transport = ["transport", s(&img), "--diffusivity", "1e-9", "--peclet", "1", "--png", s(&plot)];
    fails(&transport, &["plot", "must end in .png"]);
}
