//! Reads a scene TOML file into a validated [`SceneSpec`]. Unknown keys are rejected by serde
//! with the key's name; NaN, infinite or negative numbers by [`SceneSpec::validate`] with the
//! field's dotted path. Every error names the file.

use poresph_sph::scene::{FieldError, SceneSpec};

/// Why a scene file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum SceneFileError {
    /// The file could not be read.
    #[error("{path}: {error}")]
    Read {
        /// File.
        path: String,
        /// Underlying error (part of the message, not a `source`, so `{:#}` does not print it twice).
        error: std::io::Error,
    },
    /// Not valid TOML, an unknown key, a missing key or a wrong type.
    #[error("{path}: {message}")]
    Parse {
        /// File.
        path: String,
        /// The TOML parser's message (names the key and the line).
        message: String,
    },
    /// Parsed, but a value is unusable.
    #[error("{path}: {error}")]
    Invalid {
        /// File.
        path: String,
        /// The field and its problem (part of the message, not a `source`).
        error: FieldError,
    },
}

/// Parses and validates scene TOML text; `origin` names the source in errors.
pub fn parse_scene(text: &str, origin: &str) -> Result<SceneSpec, SceneFileError> {
    let spec: SceneSpec = toml::from_str(text)
        .map_err(|e| SceneFileError::Parse { path: origin.to_string(), message: one_line(&e, text) })?;
    spec.validate().map_err(|error| SceneFileError::Invalid { path: origin.to_string(), error })?;
    Ok(spec)
}

/// The TOML parser's message on one line, prefixed with the line and column it points at (its
/// own `Display` quotes the source over several lines, which breaks the one-line error rule).
fn one_line(e: &toml::de::Error, text: &str) -> String {
    let message = e.message().trim().replace('\n', "; ");
    let Some(span) = e.span() else { return message };
    let before = text.get(..span.start).unwrap_or(text);
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = before.matches('\n').count() + 1;
    let column = before[line_start..].chars().count() + 1;
    format!("line {line}, column {column}: {message}")
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLATES: &str = r#"
dimension = 2
resolution = 10
[domain]
size = [4e-4, 1e-3]
periodic = [true, false]
[fluid]
density = 1000.0
viscosity = 1e-3
[driving]
body_force = 1e-4
[geometry]
kind = "plates"
gap = 1e-3
"#;

    #[test]
    fn parses_and_rejects_with_names() {
        let s = parse_scene(PLATES, "p.toml").unwrap();
        assert_eq!(s.resolution, 10.0);
        let unknown = PLATES.replace("gap = 1e-3", "gap = 1e-3\nwidth = 2");
        let err = parse_scene(&unknown, "p.toml").unwrap_err().to_string();
        assert!(err.contains("p.toml") && err.contains("width"), "{err}");
        let top = PLATES.replace("resolution = 10", "resolution = 10\nresolutoin = 3");
        assert!(parse_scene(&top, "p.toml").unwrap_err().to_string().contains("resolutoin"));
        let nan = PLATES.replace("viscosity = 1e-3", "viscosity = nan");
        let err = parse_scene(&nan, "p.toml").unwrap_err().to_string();
        assert!(err.contains("fluid.viscosity") && err.contains("NaN"), "{err}");
        let kind = PLATES.replace("\"plates\"", "\"plate\"");
        assert!(parse_scene(&kind, "p.toml").unwrap_err().to_string().contains("plate"));
    }

    #[test]
    fn moving_plates_parse_and_are_checked() {
        let couette = PLATES
            .replace("body_force = 1e-4", "body_force = 0.0")
            .replace("gap = 1e-3", "gap = 1e-3\ntop_velocity = [1e-5, 0.0]");
        let s = parse_scene(&couette, "c.toml").unwrap();
        assert_eq!(s.geometry.plate_velocities(), (None, Some(&[1e-5, 0.0][..])));
        let typo = couette.replace("top_velocity", "top_velocty");
        let err = parse_scene(&typo, "c.toml").unwrap_err().to_string();
        assert!(err.contains("c.toml") && err.contains("top_velocty"), "{err}");
        let normal = couette.replace("[1e-5, 0.0]", "[1e-5, 1e-6]");
        let err = parse_scene(&normal, "c.toml").unwrap_err().to_string();
        assert!(err.contains("geometry.top_velocity[1]"), "{err}");
        let still = couette.replace("[1e-5, 0.0]", "[0.0, 0.0]");
        assert!(parse_scene(&still, "c.toml").unwrap_err().to_string().contains("nothing drives the flow"));
    }
}
