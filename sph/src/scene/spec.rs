//! The scene description a user writes (TOML in the CLI, any serde format here): box,
//! resolution, fluid, driving force, geometry, stopping rule and output cadence. Unknown keys are
//! rejected by serde (`deny_unknown_fields`); [`SceneSpec::validate`] rejects NaN, infinite,
//! negative or inconsistent values and names the offending field.

use serde::{Deserialize, Serialize};

/// A complete scene. All lengths in metres, SI throughout.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Free-form label echoed in reports.
    #[serde(default)]
    pub name: Option<String>,
    /// Spatial dimension, 2 or 3.
    pub dimension: usize,
    /// Particles across the characteristic length of the geometry (gap, diameter, side or
    /// cell side); Δx = L_char / resolution.
    pub resolution: f64,
    /// The box.
    pub domain: DomainSpec,
    /// Fluid properties.
    pub fluid: FluidSpec,
    /// What drives the flow.
    pub driving: DrivingSpec,
    /// Where the solid is.
    pub geometry: GeometrySpec,
    /// When to stop.
    #[serde(default)]
    pub run: RunSpec,
    /// What to write and how often.
    #[serde(default)]
    pub output: OutputSpec,
    /// Discretisation choices passed to the solver.
    #[serde(default)]
    pub solver: SolverSpec,
}

/// Solver choices a scene may override; the rest of [`crate::SimConfig`] keeps its defaults.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Smoothing kernel (`quintic_spline`, `wendland_c2`, `cubic_spline`, `cosine`). Default
    /// the solver's, [`DEFAULT_KERNEL`](crate::config::DEFAULT_KERNEL) (the quintic spline).
    #[serde(default = "default_kernel")]
    pub kernel: crate::KernelKind,
    /// h / Δx (default [`DEFAULT_H_OVER_DX`](crate::config::DEFAULT_H_OVER_DX), 1: support 3 Δx).
    #[serde(default = "default_h_over_dx")]
    pub h_over_dx: f64,
    /// Target density variation δ of the automatic sound speed (default 0.01).
    #[serde(default = "default_delta")]
    pub target_density_variation: f64,
    /// Artificial sound speed: `"step-matched"` (default), `"morris"`, or a number in m/s.
    #[serde(default)]
    pub sound_speed: SoundSpeedSpec,
}

/// How a scene picks the artificial sound speed c.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum SoundSpeedSpec {
    /// A fixed c (m/s).
    Fixed(f64),
    /// A rule.
    Rule(SoundSpeedRule),
}

/// Sound-speed rules.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SoundSpeedRule {
    /// Morris 1997 §2.4 only: c² = max(U²/δ, νU/(Lδ), |f|L/δ) with L = L_char and
    /// U = |f|L²/(8ν).
    Morris,
    /// The larger of Morris's c and the c at which the acoustic step equals the viscous step,
    /// c = (CFL_acoustic / CFL_viscous) ν / w (w the kernel width, h for the splines). At low Re
    /// the viscous step limits anyway, so this c costs no extra steps, while it shrinks the
    /// density variation and, in porous media, the pressure-diffusion settling time
    /// ~ ν / (k c²) that otherwise dominates the time to steady state. The default.
    #[default]
    StepMatched,
}

impl Default for SoundSpeedSpec {
    fn default() -> Self {
        SoundSpeedSpec::Rule(SoundSpeedRule::StepMatched)
    }
}

fn default_kernel() -> crate::KernelKind {
    crate::config::DEFAULT_KERNEL
}
fn default_h_over_dx() -> f64 {
    crate::config::DEFAULT_H_OVER_DX
}
fn default_delta() -> f64 {
    0.01
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            kernel: default_kernel(),
            h_over_dx: default_h_over_dx(),
            target_density_variation: default_delta(),
            sound_speed: SoundSpeedSpec::default(),
        }
    }
}

/// The box `[0, size)`; walled (non-periodic) axes are solid outside it.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Edge lengths (m), one per dimension; each a whole number of particle spacings.
    pub size: Vec<f64>,
    /// Periodic flag per axis; the flow axis x must be periodic.
    pub periodic: Vec<bool>,
}

/// Newtonian fluid.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// Reference density ρ0 (kg/m³).
    pub density: f64,
    /// Dynamic viscosity μ (Pa·s).
    pub viscosity: f64,
}

/// Driving of the flow.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DrivingSpec {
    /// Body force per unit mass f (m/s²) along x; equivalent to a pressure gradient ρ0 f.
    /// Positive, or 0 when a plate moves (Couette flow).
    pub body_force: f64,
}

/// Solid geometry, centred in the box, flow along x.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum GeometrySpec {
    /// Slit of width `gap` normal to y (walls from the box faces or from solid inside a
    /// periodic box). Characteristic length: the gap.
    Plates {
        /// Gap H (m).
        gap: f64,
        /// Velocity (m/s, one entry per dimension) of the plate above the gap (larger y),
        /// sliding in its own plane (y entry 0); default at rest. A moving plate drives
        /// Couette flow, with or without a body force.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        top_velocity: Option<Vec<f64>>,
        /// As `top_velocity`, for the plate below the gap (smaller y).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        bottom_velocity: Option<Vec<f64>>,
    },
    /// Circular tube along x (3-D). Characteristic length: the diameter.
    Tube {
        /// Radius R (m).
        radius: f64,
    },
    /// Rectangular duct along x (3-D), `width` along y and `height` along z. Characteristic
    /// length: the smaller side.
    Duct {
        /// Side along y (m).
        width: f64,
        /// Side along z (m).
        height: f64,
    },
    /// Spheres on a cubic lattice (3-D, all axes periodic). Characteristic length: the cell.
    SphereArray {
        /// `sc`, `bcc` or `fcc`.
        lattice: CubicLatticeSpec,
        /// Solid volume fraction c.
        solid_fraction: f64,
        /// Cubic cell side L (m); the box holds a whole number of cells.
        cell: f64,
        /// Seed with the radius at which the lattice staircase, in whole distance shells, holds
        /// the solid fraction closest to c (default true; see `geometry::volume_matched_radius`);
        /// false uses the nominal radius.
        #[serde(default = "default_true")]
        match_volume: bool,
    },
    /// Parallel cylinders along z on a lattice in x–y (disks in 2-D), flow transverse.
    /// Characteristic length: the cell side L.
    CylinderArray {
        /// `square` or `hexagonal`.
        lattice: CylinderLatticeSpec,
        /// Solid area fraction c.
        solid_fraction: f64,
        /// Lattice spacing L (m) along x; the box holds a whole number of cells along x (and
        /// along y for square arrays; hexagonal rows of height ≈ √3 L fill the box height).
        cell: f64,
        /// As for sphere arrays: match the lattice solid fraction to c (default true).
        #[serde(default = "default_true")]
        match_volume: bool,
    },
}

/// Cubic lattices for sphere arrays.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum CubicLatticeSpec {
    /// Simple cubic.
    Sc,
    /// Body-centred cubic.
    Bcc,
    /// Face-centred cubic.
    Fcc,
}

/// Planar lattices for cylinder arrays.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum CylinderLatticeSpec {
    /// Square.
    Square,
    /// Hexagonal (triangular).
    Hexagonal,
}

/// Stopping rule: steady state, or a step or time limit, whichever comes first (without any
/// limit, [`crate::scene::simulate::DEFAULT_MAX_STEPS`]).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Stop after this many steps.
    pub max_steps: Option<u64>,
    /// Stop at this simulated time (s).
    pub max_time: Option<f64>,
    /// Steady when the mean velocity changes by less than this fraction over one window of
    /// 0.05 L_char²/ν (the solver's [`crate::SteadyRule`]); default 1e-4.
    #[serde(default = "default_steady_tolerance")]
    pub steady_tolerance: f64,
    /// Stop at steady state (default true); false runs to the step or time limit.
    #[serde(default = "default_true")]
    pub stop_at_steady: bool,
}

fn default_true() -> bool {
    true
}

fn default_steady_tolerance() -> f64 {
    1e-4
}

impl Default for RunSpec {
    fn default() -> Self {
        RunSpec { max_steps: None, max_time: None, steady_tolerance: default_steady_tolerance(), stop_at_steady: true }
    }
}

/// Output cadence (in steps); 0 disables.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Steps between particle snapshots (first and last are always written when enabled).
    #[serde(default)]
    pub snapshot_every: u64,
    /// Steps between time-series rows.
    #[serde(default = "default_series_every")]
    pub series_every: u64,
}

fn default_series_every() -> u64 {
    100
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec { snapshot_every: 0, series_every: default_series_every() }
    }
}

/// A scene value that cannot be used, with the dotted path of the field.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("scene field `{field}`: {problem}")]
pub struct FieldError {
    /// Dotted field path, e.g. `fluid.viscosity`.
    pub field: String,
    /// What is wrong with it.
    pub problem: String,
}

fn field(field: &str, problem: impl Into<String>) -> FieldError {
    FieldError { field: field.to_string(), problem: problem.into() }
}

fn positive(name: &str, v: f64) -> Result<(), FieldError> {
    if v.is_nan() {
        Err(field(name, "is NaN"))
    } else if !v.is_finite() {
        Err(field(name, format!("must be finite, got {v}")))
    } else if v <= 0.0 {
        Err(field(name, format!("must be positive, got {v}")))
    } else {
        Ok(())
    }
}

fn non_negative(name: &str, v: f64) -> Result<(), FieldError> {
    if v == 0.0 {
        Ok(())
    } else {
        positive(name, v).map_err(|e| FieldError { problem: e.problem.replace("positive", "positive or 0"), ..e })
    }
}

/// A plate velocity: one finite entry per dimension, none across the plate (axis 1).
fn plate_velocity(name: &str, v: &[f64], dimension: usize) -> Result<(), FieldError> {
    if v.len() != dimension {
        return Err(field(name, format!("needs {dimension} entries, got {}", v.len())));
    }
    for (i, &x) in v.iter().enumerate() {
        if x.is_nan() {
            return Err(field(&format!("{name}[{i}]"), "is NaN"));
        }
        if !x.is_finite() {
            return Err(field(&format!("{name}[{i}]"), format!("must be finite, got {x}")));
        }
    }
    if v[1] != 0.0 {
        return Err(field(
            &format!("{name}[1]"),
            format!("plates slide in their own plane: the y entry must be 0, got {}", v[1]),
        ));
    }
    Ok(())
}

fn fraction(name: &str, v: f64) -> Result<(), FieldError> {
    positive(name, v)?;
    if v >= 1.0 {
        return Err(field(name, format!("must be below 1, got {v}")));
    }
    Ok(())
}

impl GeometrySpec {
    /// Whether an array geometry is seeded with the volume-matched radius.
    pub fn match_volume(&self) -> bool {
        match self {
            GeometrySpec::SphereArray { match_volume, .. } | GeometrySpec::CylinderArray { match_volume, .. } => {
                *match_volume
            }
            _ => false,
        }
    }

    /// Velocities (m/s) of the plates below and above the gap, `None` for a plate at rest or a
    /// geometry without moving walls.
    pub fn plate_velocities(&self) -> (Option<&[f64]>, Option<&[f64]>) {
        match self {
            GeometrySpec::Plates { bottom_velocity, top_velocity, .. } => {
                (bottom_velocity.as_deref(), top_velocity.as_deref())
            }
            _ => (None, None),
        }
    }

    /// Whether some wall moves (a plate with a non-zero velocity).
    pub fn has_moving_wall(&self) -> bool {
        let (bottom, top) = self.plate_velocities();
        [bottom, top].iter().flatten().any(|v| v.iter().any(|&x| x != 0.0))
    }
}

impl SceneSpec {
    /// Checks every number and the consistency of dimension, axes and geometry.
    pub fn validate(&self) -> Result<(), FieldError> {
        let d = self.dimension;
        if d != 2 && d != 3 {
            return Err(field("dimension", format!("must be 2 or 3, got {d}")));
        }
        positive("resolution", self.resolution)?;
        if self.resolution < 2.0 {
            return Err(field("resolution", format!("must be at least 2 particles, got {}", self.resolution)));
        }
        if self.domain.size.len() != d {
            return Err(field("domain.size", format!("needs {d} entries, got {}", self.domain.size.len())));
        }
        for (i, &s) in self.domain.size.iter().enumerate() {
            positive(&format!("domain.size[{i}]"), s)?;
        }
        if self.domain.periodic.len() != d {
            return Err(field("domain.periodic", format!("needs {d} entries, got {}", self.domain.periodic.len())));
        }
        if !self.domain.periodic[0] {
            return Err(field("domain.periodic[0]", "the flow axis x must be periodic"));
        }
        positive("fluid.density", self.fluid.density)?;
        positive("fluid.viscosity", self.fluid.viscosity)?;
        non_negative("driving.body_force", self.driving.body_force)?;
        match &self.geometry {
            GeometrySpec::Plates { gap, top_velocity, bottom_velocity } => {
                positive("geometry.gap", *gap)?;
                if let Some(v) = top_velocity {
                    plate_velocity("geometry.top_velocity", v, d)?;
                }
                if let Some(v) = bottom_velocity {
                    plate_velocity("geometry.bottom_velocity", v, d)?;
                }
            }
            GeometrySpec::Tube { radius } => {
                positive("geometry.radius", *radius)?;
                self.need_3d("tube")?;
            }
            GeometrySpec::Duct { width, height } => {
                positive("geometry.width", *width)?;
                positive("geometry.height", *height)?;
                self.need_3d("duct")?;
            }
            GeometrySpec::SphereArray { solid_fraction, cell, .. } => {
                fraction("geometry.solid_fraction", *solid_fraction)?;
                positive("geometry.cell", *cell)?;
                self.need_3d("sphere-array")?;
            }
            GeometrySpec::CylinderArray { solid_fraction, cell, .. } => {
                fraction("geometry.solid_fraction", *solid_fraction)?;
                positive("geometry.cell", *cell)?;
            }
        }
        if self.driving.body_force == 0.0 && !self.geometry.has_moving_wall() {
            return Err(field("driving.body_force", "is 0 and no plate moves: nothing drives the flow"));
        }
        if self.run.max_steps == Some(0) {
            return Err(field("run.max_steps", "must be at least 1 step"));
        }
        if let Some(t) = self.run.max_time {
            positive("run.max_time", t)?;
        }
        positive("run.steady_tolerance", self.run.steady_tolerance)?;
        positive("solver.h_over_dx", self.solver.h_over_dx)?;
        self.solver
            .kernel
            .check_h_over_dx(self.solver.h_over_dx)
            .map_err(|problem| field("solver.h_over_dx", problem.to_string()))?;
        fraction("solver.target_density_variation", self.solver.target_density_variation)?;
        if let SoundSpeedSpec::Fixed(c) = self.solver.sound_speed {
            positive("solver.sound_speed", c)?;
        }
        if self.output.series_every == 0 {
            return Err(field("output.series_every", "must be at least 1 step"));
        }
        Ok(())
    }

    fn need_3d(&self, kind: &str) -> Result<(), FieldError> {
        if self.dimension == 3 {
            Ok(())
        } else {
            Err(field("geometry.kind", format!("`{kind}` needs dimension = 3, got {}", self.dimension)))
        }
    }

    /// Characteristic length L_char (m) that `resolution` divides.
    pub fn characteristic_length(&self) -> f64 {
        match &self.geometry {
            GeometrySpec::Plates { gap, .. } => *gap,
            GeometrySpec::Tube { radius } => 2.0 * radius,
            GeometrySpec::Duct { width, height } => width.min(*height),
            GeometrySpec::SphereArray { cell, .. } | GeometrySpec::CylinderArray { cell, .. } => *cell,
        }
    }

    /// Particle spacing Δx = L_char / resolution (m).
    pub fn spacing(&self) -> f64 {
        self.characteristic_length() / self.resolution
    }
}
