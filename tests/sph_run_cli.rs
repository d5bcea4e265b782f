//! `poresph sph run` end to end: the JSON report's keys, and particle snapshots that do not
//! change the run (regression: snapshots used to split the run into chunks, each restarting
//! the steady-state detector, so a run with `--vtk` took other steps than one without).

use assert_cmd::Command;
use std::path::Path;

mod common;

/// The bench-units plate scene (steady after a few hundred steps, a window of 0.05 H²/ν being
/// ~25 steps), with a snapshot and a series row every 10 steps.
fn plates() -> String {
    format!("{}[output]\nsnapshot_every = 10\nseries_every = 10\n", common::BENCH_PLATES)
}

fn run(scene: &Path, extra: &[&str]) -> serde_json::Value {
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .env("RAYON_NUM_THREADS", "2")
        .args(["sph", "run"])
        .arg(scene)
        .args(["--quiet", "--json", "-"])
        .args(extra)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn report_has_the_documented_keys() {
    let (_dir, scene) = common::write_scene(&plates());
    let j = run(&scene, &[]);
    let mut keys: Vec<&str> = j.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut expected = vec![
        "scene",
        "name",
        "dimension",
        "resolution",
        "spacing_m",
        "fluid_particles",
        "wall_particles",
        "lattice_porosity",
        "steps",
        "t_final_s",
        "steady",
        "wall_s",
        "setup_s",
        "sound_speed",
        "max_density_deviation",
        "mean_velocity_m_per_s",
        "superficial_velocity_m_per_s",
        "permeability_m2",
        "permeability_mD",
        "reference_m2",
        "reference_source",
        "rel_error",
        "snapshots",
        "particle_steps_per_s",
    ];
    expected.sort_unstable();
    assert_eq!(keys, expected);
    assert_eq!(j["dimension"], 2);
    assert_eq!(j["fluid_particles"], 64);
    assert_eq!(j["snapshots"], 0);
    assert_eq!(j["mean_velocity_m_per_s"].as_array().unwrap().len(), 2);
    // One spelling with `sph image`: c and the bound that set it.
    let c = &j["sound_speed"];
    assert_eq!(c.as_object().unwrap().len(), 2, "{c}");
    assert!(c["m_per_s"].as_f64().unwrap() > 0.0, "{c}");
    assert!(["morris", "viscous-free", "pressure-drop", "fixed"].contains(&c["limit"].as_str().unwrap()), "{c}");
    let (k, md) = (j["permeability_m2"].as_f64().unwrap(), j["permeability_mD"].as_f64().unwrap());
    // 1 mD = 9.869233e-16 m².
    assert!((k / (md * 9.869_233e-16) - 1.0).abs() < 1e-6, "{k} m² vs {md} mD");
}

#[test]
fn snapshots_do_not_change_the_run() {
    let (dir, scene) = common::write_scene(&plates());
    let plain = run(&scene, &[]);
    let vtk = dir.path().join("vtk");
    let snap = run(&scene, &["--vtk", vtk.to_str().unwrap()]);
    assert_eq!(plain["steady"], true);
    assert_eq!(snap["steady"], true);
    // Same thread count, same steps: bit-identical results.
    for key in ["steps", "t_final_s", "permeability_m2", "mean_velocity_m_per_s", "max_density_deviation"] {
        assert_eq!(plain[key], snap[key], "{key}");
    }
    let steps = snap["steps"].as_u64().unwrap();
    // Frame 0, one every 10 steps, and the final state unless the last periodic frame is it.
    let expected = 1 + steps / 10 + u64::from(!steps.is_multiple_of(10));
    assert_eq!(snap["snapshots"].as_u64().unwrap(), expected);
    let files = std::fs::read_dir(&vtk)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "vtp"))
        .count();
    assert_eq!(files as u64, expected);
    assert!(vtk.join("series.csv").exists());
}

/// An image scene file (`[geometry] kind = "image"`) runs as `poresph sph image` does with the
/// same settings: same particles, steps and k (both runs are deterministic for 2 threads).
#[test]
fn an_image_scene_repeats_the_image_run() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("duct.raw");
    let gen = Command::cargo_bin("poresph")
        .unwrap()
        .args(["generate", "duct", "--dims", "6,6,4", "--side", "4", "--axis", "x", "-q", "-o"])
        .arg(&raw)
        .output()
        .unwrap();
    assert!(gen.status.success(), "{}", String::from_utf8_lossy(&gen.stderr));
    let scene = dir.path().join("duct.toml");
    let text = "[geometry]\nkind = \"image\"\npath = \"duct.raw\"\n[flow]\naxis = \"x\"\nper_voxel = 1\n\
                [run]\nmax_steps = 300\n";
    std::fs::write(&scene, text).unwrap();
    let from_file = run(&scene, &[]);
    let out = Command::cargo_bin("poresph")
        .unwrap()
        .env("RAYON_NUM_THREADS", "2")
        .args(["sph", "image"])
        .arg(&raw)
        .args(["--axis", "x", "--per-voxel", "1", "--max-steps", "300", "--quiet", "--json", "-"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let from_flags: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["particles", "steps", "permeability", "boundary", "per_voxel", "seed"] {
        assert_eq!(from_file[key], from_flags[key], "{key}");
    }
    assert_eq!(from_file["network"]["m2"], from_flags["network"]["m2"]);
    assert!(from_file["permeability"]["m2"].as_f64().unwrap() > 0.0);
}
