//! Files around an SPH run: scene TOML in (analytic scenes, and image scenes for `poresph sph run`), particle snapshots (VTK) and the time series (CSV)
//! out. The solver crate knows no file formats; this module is the edge.

pub mod grain_density;
pub mod image_scene;
pub mod run_report;
pub mod scene_file;
pub mod scene_load;
pub mod snapshot;
pub mod solid_snapshot;
pub mod solute_run;
pub mod time_series;

pub use grain_density::{density_field, GreyDensity, GreyDensityError};
pub use image_scene::{is_image_scene, parse_image_scene, ImageScene};
pub use run_report::{RunReport, RunTiming, M2_PER_MILLIDARCY};
pub use scene_file::{parse_scene, SceneFileError};
pub use scene_load::{load_scene_file, SceneFile};
pub use snapshot::{particles_polydata, ParticleView};
pub use solid_snapshot::solid_polydata;
pub use time_series::{SeriesRow, TimeSeries};
