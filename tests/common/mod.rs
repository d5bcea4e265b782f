//! Shared set-ups for the end-to-end tests: SPH scenes and voxel samples.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Plane Poiseuille flow in bench units (ρ0 = 1 kg/m³, ν = 0.01 m²/s, f = 1e-5 m/s², gap 1 m,
/// box faces as walls), 8 particles across: a valid scene without `[run]` or `[output]`.
pub const BENCH_PLATES: &str = r#"
dimension = 2
resolution = 8
[domain]
size = [1.0, 1.0]
periodic = [true, false]
[fluid]
density = 1.0
viscosity = 0.01
[driving]
body_force = 1e-5
[geometry]
kind = "plates"
gap = 1.0
"#;

/// Writes `text` to `scene.toml` in a new temporary directory; keep the directory alive while
/// the file is used.
pub fn write_scene(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

/// Writes a raw uint8 volume (1 = pore) of dims [nz, ny, nx] with a sidecar.
pub fn write_sample(
    dir: &Path,
    name: &str,
    dims: [usize; 3],
    voxel: Option<f64>,
    f: impl Fn(usize, usize, usize) -> bool,
) -> PathBuf {
    let [nz, ny, nx] = dims;
    let mut data = Vec::with_capacity(nz * ny * nx);
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                data.push(f(z, y, x) as u8);
            }
        }
    }
    let raw = dir.join(format!("{name}.raw"));
    std::fs::write(&raw, data).unwrap();
    let side = serde_json::json!({"dims": dims, "dtype": "uint8", "voxel_size_m": voxel, "pore_value": 1});
    std::fs::write(dir.join(format!("{name}.json")), side.to_string()).unwrap();
    raw
}

/// A duct 2 × 2 voxels across and `length` voxels long along x (a 4 × 4 × `length` image with a
/// one-voxel solid frame), voxel 1 µm, written as `duct.raw` in `dir`: the thinnest channel.
pub fn duct_2x2(dir: &Path, length: usize) -> PathBuf {
    write_sample(dir, "duct", [4, 4, length], Some(1e-6), |z, y, _| (1..3).contains(&z) && (1..3).contains(&y))
}

/// Runs `poresph <args>` and checks: exit 2, one line `poresph: error: ...` on stderr that
/// contains every string of `expect`, nothing that looks like a panic.
pub fn fails(args: &[&str], expect: &[&str]) {
    let out = assert_cmd::Command::cargo_bin("poresph").unwrap().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: stderr {err}");
    assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE"), "{args:?}: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err}");
    assert!(lines[0].starts_with("poresph: error: "), "{err}");
    for e in expect {
        assert!(lines[0].contains(e), "{args:?}: '{e}' missing from: {err}");
    }
}
