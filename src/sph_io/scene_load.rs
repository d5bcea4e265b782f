//! Reads a scene file of either kind: an analytic scene for the solver ([`SceneSpec`]) or an
//! image scene (`[geometry] kind = "image"`, [`ImageScene`]).

use super::image_scene::{is_image_scene, parse_image_scene, ImageScene};
use super::scene_file::{parse_scene, SceneFileError};
use poresph_sph::scene::SceneSpec;
use std::path::Path;

/// A scene file's content.
#[derive(Clone, Debug)]
pub enum SceneFile {
    /// A box scene with an analytic geometry.
    Analytic(Box<SceneSpec>),
    /// A segmented image and the run on it.
    Image(Box<ImageScene>),
}

/// Reads, parses and validates the scene file at `path`, of either kind.
pub fn load_scene_file(path: &Path) -> Result<SceneFile, SceneFileError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|error| SceneFileError::Read { path: origin.clone(), error })?;
    if is_image_scene(&text) {
        Ok(SceneFile::Image(Box::new(parse_image_scene(&text, path)?)))
    } else {
        Ok(SceneFile::Analytic(Box::new(parse_scene(&text, &origin)?)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every scene shipped in scenes/ parses and validates; image scenes name a shipped image.
    #[test]
    fn shipped_scenes_are_valid() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                if let SceneFile::Image(s) = load_scene_file(&path).unwrap_or_else(|e| panic!("{e}")) {
                    assert!(s.image.exists(), "{}: {} is missing", path.display(), s.image.display());
                }
                n += 1;
            }
        }
        assert!(n >= 7, "{n} scenes in {}", dir.display());
    }
}
