//! Image scene files: `[geometry] kind = "image"` names a segmented image and the run on it, the
//! flags of `poresph sph image` as TOML, so an image run is repeated from a file:
//!
//! ```toml
//! [geometry]
//! kind = "image"
//! path = "../datasets/leopard_drp317/leopard_100.raw"  # relative to the scene file
//! crop = "0:24,0:24,0:24"                             # optional, Z0:Z1,Y0:Y1,X0:X1
//!
//! [flow]            # every key optional; defaults as `poresph sph image`
//! axis = "x"
//! per_voxel = 2
//! seed = "network"  # or "rest", "ladder"
//! rest_baseline = false  # also run the set-up from rest (the JSON's seed_cost)
//! keep_blind = false
//! walls = "morris"  # or "adami"
//! pressure_drop = 1000.0  # Pa across the sample; default the network's creeping-flow driving
//! reynolds = 0.01   # peak Reynolds number of the network's driving (≈ 1 for a solute stage)
//!
//! [solid]           # every key optional; default auto with quartz grains
//! material = "auto" # "rigid", "elastic", or "auto": rigid where p/E < 1e-6
//! youngs_modulus = 10.0e6  # Pa
//! poisson_ratio = 0.3
//! density = 2000.0         # kg/m³, or per voxel from the grey scan:
//! grey = "scan_gray.raw"   # same dims as the segmented image, relative to the scene file
//! calibration = [40.0, 998.2, 200.0, 2650.0]  # pore intensity, kg/m³, mineral intensity, kg/m³
//!
//! [fluid]
//! density = 1000.0     # kg/m³
//! viscosity = 1.0e-3   # Pa·s
//!
//! [run]
//! tolerance = 1e-3        # ū's change per window, now and extrapolated
//! drift_tolerance = 1e-2  # or ū's drift between the second half's halves, at two standard errors
//! max_steps = 200000
//! ```
//!
//! The image must describe itself (raw with its JSON sidecar, or a TIFF with a voxel size).

use super::grain_density::{resolve, GreyDensity};
use super::scene_file::SceneFileError;
use crate::hybrid::crop::Crop;
use crate::hybrid::fluid::DeadEnds;
use crate::hybrid::solid::SolidParams;
use crate::hybrid::{ImageRunParams, Seed, WallModel};
use crate::segment::calibration::DensityCalibration;
use poresph_network::grid::Axis;
use poresph_sph::solid::{ElasticMaterial, ModelRequest};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A parsed, validated image scene.
#[derive(Clone, Debug)]
pub struct ImageScene {
    /// The segmented image, resolved against the scene file's folder.
    pub image: PathBuf,
    /// The sub-volume to run on, if any.
    pub crop: Option<Crop>,
    /// The run's parameters.
    pub params: ImageRunParams,
    /// Grain densities from the grey scan, when the scene gives one.
    pub grey: Option<GreyDensity>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    geometry: Geometry,
    #[serde(default)]
    flow: Flow,
    #[serde(default)]
    fluid: Fluid,
    #[serde(default)]
    run: Run,
    #[serde(default)]
    solid: Solid,
}

#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Solid {
    material: ModelRequest,
    youngs_modulus: f64,
    poisson_ratio: f64,
    density: f64,
    grey: Option<PathBuf>,
    calibration: Option<[f64; 4]>,
    permeability_check: bool,
}

impl Default for Solid {
    fn default() -> Self {
        let d = SolidParams::default();
        Solid {
            material: d.request,
            youngs_modulus: d.material.youngs_modulus,
            poisson_ratio: d.material.poisson_ratio,
            density: d.density,
            grey: None,
            calibration: None,
            permeability_check: d.permeability_check,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Geometry {
    #[allow(dead_code, reason = "the tag that routed the file here; read by serde only")]
    kind: ImageKind,
    path: PathBuf,
    crop: Option<String>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum ImageKind {
    Image,
}

#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Flow {
    axis: Axis,
    per_voxel: usize,
    seed: Seed,
    keep_blind: bool,
    walls: WallModel,
    pressure_drop: Option<f64>,
    rest_baseline: bool,
    reynolds: f64,
}

impl Default for Flow {
    fn default() -> Self {
        let d = ImageRunParams::default();
        Flow {
            axis: d.axis,
            per_voxel: d.per_voxel,
            seed: d.seed,
            keep_blind: false,
            walls: d.walls,
            pressure_drop: d.pressure_drop,
            rest_baseline: d.rest_baseline,
            reynolds: d.reynolds,
        }
    }
}

#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Fluid {
    density: f64,
    viscosity: f64,
}

impl Default for Fluid {
    fn default() -> Self {
        let d = ImageRunParams::default();
        Fluid { density: d.density, viscosity: d.viscosity }
    }
}

#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Run {
    tolerance: f64,
    drift_tolerance: f64,
    max_steps: u64,
}

impl Default for Run {
    fn default() -> Self {
        let d = ImageRunParams::default();
        Run { tolerance: d.steady_tolerance, drift_tolerance: d.steady_drift, max_steps: d.max_steps }
    }
}

/// Whether scene text is an image scene (`[geometry] kind = "image"`). Text that is not TOML is
/// not; the analytic parser then reports its error.
pub fn is_image_scene(text: &str) -> bool {
    let Ok(value) = text.parse::<toml::Table>() else { return false };
    value.get("geometry").and_then(|g| g.get("kind")).and_then(|k| k.as_str()) == Some("image")
}

/// Parses and validates image scene text; `origin` names the file in errors and its folder
/// resolves a relative image path.
pub fn parse_image_scene(text: &str, origin: &Path) -> Result<ImageScene, SceneFileError> {
    let name = origin.display().to_string();
    let parse = |message: String| SceneFileError::Parse { path: name.clone(), message };
    let file: File = toml::from_str(text).map_err(|e| parse(e.message().trim().replace('\n', "; ")))?;
    let positive = |key: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(parse(format!("{key} must be a finite number > 0, got {v}")))
        }
    };
    let (density, viscosity) =
        (positive("fluid.density", file.fluid.density)?, positive("fluid.viscosity", file.fluid.viscosity)?);
    let tolerance = positive("run.tolerance", file.run.tolerance)?;
    let drift = positive("run.drift_tolerance", file.run.drift_tolerance)?;
    let reynolds = positive("flow.reynolds", file.flow.reynolds)?;
    let pressure_drop = file.flow.pressure_drop.map(|p| positive("flow.pressure_drop", p)).transpose()?;
    let material = ElasticMaterial::new(file.solid.youngs_modulus, file.solid.poisson_ratio)
        .map_err(|e| parse(format!("solid: {e}")))?;
    let solid = SolidParams {
        request: file.solid.material,
        material,
        density: positive("solid.density", file.solid.density)?,
        density_field: None,
        permeability_check: file.solid.permeability_check,
    };
    let grey = match (&file.solid.grey, file.solid.calibration) {
        (Some(g), Some([ip, rp, im, rm])) => Some(GreyDensity {
            grey: resolve(g, origin),
            calibration: DensityCalibration::new(ip, rp, im, rm)
                .map_err(|e| parse(format!("solid.calibration: {e}")))?,
        }),
        (None, None) => None,
        _ => return Err(parse("solid.grey and solid.calibration go together: give both or neither".into())),
    };
    if file.flow.per_voxel == 0 {
        return Err(parse("flow.per_voxel must be at least 1".into()));
    }
    let crop = match &file.geometry.crop {
        Some(c) => Some(c.parse::<Crop>().map_err(|e| parse(format!("geometry.crop: {e}")))?),
        None => None,
    };
    let image = resolve(&file.geometry.path, origin);
    let params = ImageRunParams {
        axis: file.flow.axis,
        per_voxel: file.flow.per_voxel,
        seed: file.flow.seed,
        dead_ends: if file.flow.keep_blind { DeadEnds::Keep } else { DeadEnds::Drop },
        walls: file.flow.walls,
        steady_tolerance: tolerance,
        steady_drift: drift,
        max_steps: file.run.max_steps,
        density,
        viscosity,
        pressure_drop,
        solid,
        rest_baseline: file.flow.rest_baseline,
        reynolds,
    };
    Ok(ImageScene { image, crop, params, grey })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = r#"
[geometry]
kind = "image"
path = "leopard.raw"
crop = "0:8,0:8,0:8"
[flow]
axis = "z"
per_voxel = 3
seed = "rest"
"#;

    #[test]
    fn reads_the_flags_and_resolves_the_path() {
        assert!(is_image_scene(SCENE));
        let s = parse_image_scene(SCENE, Path::new("scenes/a.toml")).unwrap();
        assert_eq!(s.image, Path::new("scenes/leopard.raw"));
        assert_eq!(s.crop.unwrap().to_string(), "0:8,0:8,0:8");
        assert_eq!((s.params.axis, s.params.per_voxel, s.params.seed), (Axis::Z, 3, Seed::Rest));
        assert_eq!(s.params.walls, WallModel::Morris);
        assert_eq!(s.params.max_steps, ImageRunParams::default().max_steps);
    }

    #[test]
    fn refuses_unknown_keys_and_bad_values() {
        let unknown = SCENE.replace("per_voxel", "per_voxels");
        assert!(parse_image_scene(&unknown, Path::new("a.toml")).unwrap_err().to_string().contains("per_voxels"));
        let bad = format!("{SCENE}[fluid]\ndensity = 1000.0\nviscosity = -1.0\n");
        let e = parse_image_scene(&bad, Path::new("a.toml")).unwrap_err().to_string();
        assert!(e.starts_with("a.toml: fluid.viscosity"), "{e}");
        let crop = SCENE.replace("0:8,0:8,0:8", "0:8");
        assert!(parse_image_scene(&crop, Path::new("a.toml")).unwrap_err().to_string().contains("geometry.crop"));
        assert!(!is_image_scene("[geometry]\nkind = \"plates\"\n"));
        let soft = format!("{SCENE}[solid]\nmaterial = \"elastic\"\npoisson_ratio = 0.5\n");
        let e = parse_image_scene(&soft, Path::new("a.toml")).unwrap_err().to_string();
        assert!(e.starts_with("a.toml: solid: invalid solid material: Poisson's ratio"), "{e}");
        let bad = format!("{SCENE}[solid]\nmaterial = \"soft\"\n");
        assert!(parse_image_scene(&bad, Path::new("a.toml")).unwrap_err().to_string().contains("soft"));
    }

    /// The flags a run near Re 1 needs (`--reynolds`, `--drift-tolerance`) are scene keys too,
    /// defaulting as the flags do.
    #[test]
    fn reads_the_driving_and_the_drift_test() {
        let d = ImageRunParams::default();
        let s = parse_image_scene(SCENE, Path::new("a.toml")).unwrap();
        assert_eq!((s.params.reynolds, s.params.steady_drift), (d.reynolds, d.steady_drift));
        let near_one = format!("{SCENE}reynolds = 1.0\n[run]\ndrift_tolerance = 0.02\n");
        let p = parse_image_scene(&near_one, Path::new("a.toml")).unwrap().params;
        assert_eq!((p.reynolds, p.steady_drift), (1.0, 0.02));
        let e = parse_image_scene(&format!("{SCENE}reynolds = 0.0\n"), Path::new("a.toml")).unwrap_err().to_string();
        assert!(e.starts_with("a.toml: flow.reynolds must be a finite number > 0"), "{e}");
        let e = parse_image_scene(&format!("{SCENE}[run]\ndrift_tolerance = -1.0\n"), Path::new("a.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("a.toml: run.drift_tolerance"), "{e}");
    }

    #[test]
    fn reads_the_solid_section() {
        let s = parse_image_scene(SCENE, Path::new("a.toml")).unwrap();
        assert_eq!(s.params.solid, SolidParams::default());
        let soft = format!(
            "{SCENE}[solid]\nmaterial = \"elastic\"\nyoungs_modulus = 1e7\npoisson_ratio = 0.3\ndensity = 2000.0\n\
             permeability_check = true\n"
        );
        let p = parse_image_scene(&soft, Path::new("a.toml")).unwrap().params;
        assert_eq!(p.solid.request, ModelRequest::Elastic);
        assert_eq!(
            (p.solid.material.youngs_modulus, p.solid.material.poisson_ratio, p.solid.density),
            (1e7, 0.3, 2000.0)
        );
        assert!(p.solid.permeability_check);
    }
}
