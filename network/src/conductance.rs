//! Conduit conductances: pore₁ side – throat – pore₂ side in series, g = 1 / Σ Lᵢ/gᵢ′,
//! where gᵢ′ is a segment's conductance per unit length (voxel⁴, viscosity 1) given by the
//! chosen [`ConductanceModel`]. Boundary conduits (pore centre → image face) have one pore side
//! and the face layer.
//!
//! Segment sections. The throat segment is the interface section itself (area A_t, wetted
//! perimeter P_t, exact Stokes ∫w dA from [`section`](crate::extract::section)), one voxel
//! long (the voxel pair across the interface). That section is the plane between the pair's
//! two voxel layers, walled wherever a voxel on either side of it is solid: a window's rim is
//! no-slip whichever layer its wall belongs to. Read at one layer, a coarse staircase's rims
//! would be free-slip and its narrowing throats ×1.7 too conductive (Finney 40³, spheres 5
//! voxels in radius; bench/archive/2026-12-24-network-interface-walls.md), and so would every
//! segment below, all magnified from this section. Each pore side runs from the pore centroid to
//! that layer, a length l, in two parts (the pore-body/throat split of maximal-ball networks,
//! Valvatne & Blunt 2004):
//! - the pore body, the first min(l, r_p) with r_p the pore's inscribed radius: the throat
//!   section magnified to the pore's mean cross-section A_p = max(A_m, A_t) (the pore is at
//!   least as open as its throat, a constriction by construction); for a face contact A_p =
//!   A_m itself, smaller than the face section where the box cuts a pore at a wide place: the
//!   box cuts a pore wherever it lies, and the flow inside sees the pore's own section, not
//!   the cut's. A_m ([`Pores::mean_section`](crate::extract::Pores::mean_section)) is the
//!   pore's faces normal to the axis between two of its voxels over the planes between its
//!   layers (extent − 1): the section flow and current cross from one voxel layer to the
//!   next, as a throat's section is its interface's faces. A staircase wall's steps (voxels
//!   whose neighbour along the axis is solid) add volume but no such face, so V / extent
//!   counts them as open section where their no-slip face across the flow closes them. The
//!   coarser the staircase, the more it counts: V / extent is 1.31× A_m on Finney's packing
//!   at 5 voxels per sphere radius (volume-weighted geometric mean), 1.14× on Ketton 48³,
//!   1.05× on Leopard, 1.02× on the SC arrays at 24 voxels per cell. Charged at V / extent,
//!   the pore bodies and cones put the network's formation factor at 0.72–0.78 of the direct
//!   voxel solve's on Finney 40³ (0.81–0.87 at A_m), 0.76–0.85 on Ketton 48³ (0.80–0.87)
//!   and 0.88–0.91 on Ketton 256³ (0.93–0.97); bench/archive/2026-12-24-network-through-section.md;
//! - the neck, the remaining l − r_p outside the inscribed sphere, where the pore narrows from
//!   A_p down to A_t: taken as a cone, the section's linear size s(x) = √(A(x)/A_t) going
//!   linearly from √(A_p/A_t) to 1, so ∫ dx/g′(x) = (l − r_p) · ρ (1 + ρ + ρ²) / 3 / g′_t with
//!   ρ = √(A_t/A_p) (g′ ∝ s⁴), and (l − r_p) · ρ / A_t for the electrical conductance (∝ s²).
//!
//! Magnifying by s scales A by s², P by s and ∫w dA by s⁴, for every model, so a uniform
//! channel cut into several regions gets A_p = A_t and ρ = 1 in every segment and its
//! resistances add up to exactly L / g′_section whatever the cut. The neck carries the
//! narrowing towards a throat, most of a rock conduit's resistance; charging it at the pore's
//! mean section instead puts a network at 2× the direct solve on blobs (CHANGELOG.md,
//! 2026-12-15). In a sphere lattice the window lies inside the pores' inscribed spheres
//! (l ≤ r_p), so there the neck has length 0.
//!
//! Electrical (formation factor) conductance per unit length is the segment area A
//! (unit fluid conductivity).
//!
//! Pore bodies. [`ConductanceModel::VoxelStokesLayers`] charges the body of each side of a
//! narrowing conduit hydraulically by the pore's own voxel layers instead: its length times
//! the mean 1/S over the layers it spans along the axis, from the centroid's plane towards the
//! window, as far as the inscribed radius reaches, S each layer's solve-free lower bound and
//! the layers wider than 4 × the window left out, as the floor leaves them
//! ([`Throats::body_inverse_section`](crate::extract::Throats::body_inverse_section),
//! [`layers`](crate::extract::layers)).
//! The magnified window keeps the window's shape, and a pore is not shaped like its windows:
//! a slab-like junction pore three voxel layers thick against an image face (Leopard 50³,
//! pore 1) has windows of S_t / A_t 1.11–1.43 voxel² and body layers of S / A 1.8–3.6 voxel²;
//! the flow crosses the body through the wider section that the magnified window denies it.
//! Charged so, that pore's three throats go from ×0.58 / 0.87 / 0.85 of the extrapolated
//! direct solve to ×0.64 / 0.95 / 1.12 and Leopard 50³ x from ×0.838 to ×0.952 of its
//! converged limit (bench/archive/2026-12-25-network-body-layers.md). Electrically the body
//! stays the magnified window (the current sees no such gain: the electrical check puts
//! those throats at ×0.94–1.06), and so do the open conduits (their layers are their whole
//! charge) and the face contacts' sides.
//!
//! Oblique conduits. Every section is cut normal to a voxel axis, the throat's (the axis most
//! of its interface faces are normal to), but a conduit runs along the line between its pore
//! centroids, at an angle with cosine c to that axis. The axis-normal cut of a straight duct
//! along that line is its own section stretched by 1/c: for a circular duct of radius r an
//! ellipse of semi-axes r/c and r, whose ∫w dA is 2/(c(1 + c²)) times the duct's
//! (∫w dA = π a³b³/(4(a² + b²)) on an ellipse), and whose area is 1/c times the duct's. So a
//! segment whose length is measured along the conduit (a neck, from the pore centroid to the
//! interface) carries c(1 + c²)/2 (hydraulic) or c (electrical) of its oblique section's
//! conductance per unit length, with c its own side's cosine; a segment measured along the axis
//! (the throat's voxel layer, the layers of the floor) carries c times that again, its path
//! along the duct being 1/c per unit along the axis, with c the whole conduit's.
//!
//! The section says how oblique a duct through it can be: stretched by 1/c along the tilt, its
//! aspect across / along the line's direction in the plane, √(I_across / I_along) from its
//! second moments, is c. So c is the larger of the line's cosine and that aspect (at most 1):
//! both are c on a tilted circular duct, where the factors are exact; a window as wide along
//! the line as across it gets 1. That is the window beside a wide pore, whose centroid lies
//! off to the side, almost in the window's plane (line cosines down to 0.005 on Leopard 100³):
//! the flow crosses such a window normally and turns inside the pore, and charging it as a duct
//! along the line would cost it up to 200 times its conductance. The pore bodies, and an open
//! conduit's lubrication (its pores' own layers), are left as they are: a pore is not a duct.
//! Every factor is 1 on a conduit along a voxel axis (channels, sphere and cylinder lattices).
//! Against a direct voxel solve of the formation factor and the converged direct solves of
//! k on rock crops: bench/archive/2026-12-24-network-rock.md.
//!
//! Approach. A pore side is charged at least the resistance of its approach
//! ([`approach`](crate::extract::approach)): the pore region cut by the levels of the graph
//! distance from the window, cut k (F_k open faces, wetted perimeter P_k) at k + ½, out to the
//! side's length l, in series, Σ w_k / g′_k. Electrically g′_k = F_k, and the sum is a lower
//! bound on the resistance from the window to the level at l (Nash-Williams: each cut is a set
//! of faces all current crosses). Hydraulically g′_k is the throat section scaled to the cut's
//! area and perimeter, ∫w dA ∝ A³/P² (the shape-factor scaling κ A² G, G = A/P²): a duct
//! magnified by s has A ∝ s², P ∝ s and ∫w dA ∝ s⁴, and a slit widening in one direction
//! h³ D/12 with P ≈ 2D, so a gap opening between two cylinders is not charged as if it also
//! deepened. The body–cone model sees only the window and the pore's mean section, a cone
//! opening linearly between them; a window a few voxels across between grains in contact
//! opens along the contact's wedge, much slower than that cone, so the cone made those
//! conduits' sides two to three times too conductive (in a direct voxel solve 8–12 % of the
//! pore-to-pore drop falls across such a throat's face layer, in the body–cone network
//! 23–39 %). The cuts follow the wedge. Where a pore opens at once (a window inside its
//! inscribed sphere, a straight channel), they are at least as wide as the cone's sections
//! and the bound does not bind; every face contact's side is bounded the same way, from the
//! pore's voxels in the face layer.
//!
//! [`ConductanceModel::VoxelStokesFloor`] caps each hydraulic conduit at the lubrication
//! floor of its pores' voxel layers ([`layers`](crate::extract::layers)), where the cone neck
//! above is too short for a gap that opens slowly. The default,
//! [`ConductanceModel::VoxelStokesLayers`], charges the floor times the neck penalty of the
//! conduit's walls ([`neck`](crate::extract::neck)), and an open conduit, whose sides do not
//! narrow, by its layers alone: the series model above charges such a conduit as a duct with
//! walls where its pores have none. The layers are charged at the sections their face planes
//! share with the layers beside them: the open conduits between wide pores of a coarse
//! staircase (Finney's packing at 5 voxels per sphere radius) were over-conductive by the
//! staircase's steps, whose faces across the flow are no-slip walls the whole-layer section
//! counted as open (k −15 % there, [`layers`](crate::extract::layers)).
//!
//! Wall-free face contacts. The image box cuts a pore wherever it lies, often through the
//! open middle of a wide pore, away from the walls its throats' layers charge. Where a face
//! contact's side is open and every one of its layers from the centroid to the face has a
//! wall-free piece ([`FaceContact::wall_free`](crate::extract::FaceContact::wall_free)),
//! nothing between the centroid and the face resists at lubrication order: the pore's
//! pressure reaches the face layer. [`ConductanceModel::VoxelStokesLayers`] charges such a
//! contact as the series model charges a pore whose centroid lies in the face layer, the face
//! layer's half voxel at the contact's own section alone. The series model over the whole
//! length charged it as a duct walled round the face section where there is no wall: across
//! square cylinder arrays at porosity 0.89 / 0.80 (the box through the pores between the
//! cylinder columns) those contacts took 17–28 % of the network's pressure drop each where
//! the direct solve of the same voxels puts 3.5–3.8 % (×0.06–0.17 of its conductances), and
//! k was −43 / −33 % of the direct solve; charged so, +14 / +6 % (with the pore at the
//! face's pressure, the lubrication limit, +21 / +9 %), and SC sphere arrays at c = 0.027
//! with the box through the pore bodies −37 % → −1 % of Zick & Homsy
//! (bench/archive/2026-12-25-network-wall-free-contacts.md). None of the rock crops'
//! contacts measured is wall-free (Ketton 48³, Leopard 50³, Finney 40³). Electrically the
//! contact keeps its series: the current crosses the region's section, walls or none.

use crate::extract::approach::Cut;
use crate::extract::{in_plane, FaceContact, Network, SeriesConductances};
use crate::grid::Axis;
use std::sync::Arc;

/// How a segment's hydraulic conductance per unit length follows from its section.
/// [`Default`]: [`ConductanceModel::VoxelStokesLayers`].
#[derive(Clone, Debug, PartialEq, Default)]
pub enum ConductanceModel {
    /// ∫w dA of ∇²w = −1 solved on the voxel section itself (walls where the voxel across is
    /// solid): the exact Stokes conductance of the voxelised cross-section, in the series
    /// model of the module docs, uncapped.
    VoxelStokes,
    /// `VoxelStokes` with every conduit's hydraulic conductance capped at its layer
    /// floor, 1 / Σ Δx/S over the exact sections of its pores' voxel layers
    /// ([`layers`](crate::extract::layers), a lower bound on a channel's resistance): the
    /// cure for conduits whose throat opens slowly (dense cylinder arrays across: +2 / +9 / +6 %
    /// of the direct solve where `VoxelStokes` is +29 / +44 / +66 %; Leopard y +4.5 % where it is
    /// +32 %; bench/archive/2026-12-17-layer-floor.md). Straight channels and the SC sphere lattices are left as they are.
    /// It costs 0.3 s on blobs 256³ (a solve-free bound settles most conduits). Needs
    /// [`add_layer_resistances`](crate::extract::add_layer_resistances) after extraction
    /// ([`ConductanceModel::needs_layer_resistances`]); without it no conduit is capped.
    VoxelStokesFloor,
    /// Default. The series model for the conduits that narrow (a side whose end section is
    /// below 0.75² of its pore's mean section), capped at the layer floor times the exact 3-D
    /// penalty of a hyperboloidal neck matched to the end section's radius and its walls'
    /// curvature along the flow
    /// ([`Throats::neck_penalty`](crate::extract::Throats::neck_penalty)); an open conduit,
    /// whose sides do not narrow, is charged by its own layers instead, their lubrication
    /// ([`Throats::open_lubrication`](crate::extract::Throats::open_lubrication), each layer
    /// capped at the pore's mean section, each half-layer at the section its face plane
    /// shares with the next layer: a staircase step's face across the flow is a wall) times
    /// the same penalty. The series
    /// model charges such a conduit as a duct with walls where the pore has none (SC sphere
    /// arrays −19 … −25 % at c = 0.125, Leopard x −18 %); the layers see the open pore space,
    /// and the penalty the flow turning around the grains
    /// (bench/archive/2026-12-18-wide-open-conduits.md). The narrowing conduits' pore bodies
    /// are charged by their pores' own layers, not the window magnified (module docs, "Pore
    /// bodies"), and a wall-free face contact by its face layer's half voxel alone (module
    /// docs). Needs [`add_layer_resistances`](crate::extract::add_layer_resistances);
    /// without it this is `VoxelStokes`.
    #[default]
    VoxelStokesLayers,
    /// Hagen–Poiseuille on the cylinder of equal area: g′ = π r⁴/8 = A²/(8π).
    HagenPoiseuille,
    /// Patzek & Silin 2001 / Valvatne & Blunt 2004: g′ = κ A² G with G = A/P² and
    /// κ = 0.6 (triangle, G ≤ √3/36), 0.5623 (square, G ≤ 0.07), 0.5 (circle).
    ShapeFactor,
    /// The seed's form g′ = Γ = 4 α π r_eff² r_h², r_eff² = A/π, r_h = A/P. With α = 1 this is
    /// 8× Hagen–Poiseuille for a circle (Γ = π r⁴); α is the user's calibration: one constant
    /// or α(ξ) from a table, ξ the section's shape parameter
    /// ([`section_shape`](crate::extract::section_shape)).
    Seed {
        /// Prefactor α (1 by default).
        alpha: SeedAlpha,
    },
}

/// The seed model's prefactor.
#[derive(Clone, Debug, PartialEq)]
pub enum SeedAlpha {
    /// One α for every section.
    Constant(f64),
    /// α(ξ) from the user's table.
    Table(Arc<AlphaTable>),
}

/// α(ξ) given as points (ξᵢ, αᵢ): ξ strictly increasing, α finite and positive; linear
/// between points, held at the end value outside [ξ₀, ξₙ] (count such sections with
/// [`AlphaTable::outside`] to warn about them).
#[derive(Clone, Debug, PartialEq)]
pub struct AlphaTable {
    xi: Vec<f64>,
    alpha: Vec<f64>,
    /// Where the table came from (file name), for reports.
    pub source: String,
}

/// Why points make no α(ξ) table (points numbered from 1).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AlphaTableError {
    /// No point at all.
    #[error("the α(ξ) table has no points")]
    Empty,
    /// ξ not finite, or α not finite and positive.
    #[error("point {point}: (ξ, α) = ({xi}, {alpha}): ξ must be finite and α finite and > 0")]
    BadPoint {
        /// Point number, from 1.
        point: usize,
        /// Its ξ.
        xi: f64,
        /// Its α.
        alpha: f64,
    },
    /// ξ not above the previous point's.
    #[error("point {point}: ξ = {xi} does not increase (previous {previous})")]
    NotIncreasing {
        /// Point number, from 1.
        point: usize,
        /// Its ξ.
        xi: f64,
        /// The previous point's ξ.
        previous: f64,
    },
}

impl AlphaTable {
    /// A table from `(ξ, α)` points; Err says which point breaks which rule.
    pub fn new(points: &[(f64, f64)], source: impl Into<String>) -> Result<Self, AlphaTableError> {
        if points.is_empty() {
            return Err(AlphaTableError::Empty);
        }
        for (i, &(xi, alpha)) in points.iter().enumerate() {
            if !xi.is_finite() || !alpha.is_finite() || alpha <= 0.0 {
                return Err(AlphaTableError::BadPoint { point: i + 1, xi, alpha });
            }
            if i > 0 && xi <= points[i - 1].0 {
                return Err(AlphaTableError::NotIncreasing { point: i + 1, xi, previous: points[i - 1].0 });
            }
        }
        Ok(AlphaTable {
            xi: points.iter().map(|p| p.0).collect(),
            alpha: points.iter().map(|p| p.1).collect(),
            source: source.into(),
        })
    }

    /// α at `xi` (linear interpolation, constant beyond the ends).
    pub fn alpha(&self, xi: f64) -> f64 {
        let n = self.xi.len();
        if xi <= self.xi[0] {
            return self.alpha[0];
        }
        if xi >= self.xi[n - 1] {
            return self.alpha[n - 1];
        }
        let j = self.xi.partition_point(|&x| x <= xi);
        let t = (xi - self.xi[j - 1]) / (self.xi[j] - self.xi[j - 1]);
        self.alpha[j - 1] + t * (self.alpha[j] - self.alpha[j - 1])
    }

    /// How many of `xis` lie outside the table's ξ range (where α is held at an end value).
    pub fn outside(&self, xis: impl IntoIterator<Item = f64>) -> usize {
        let (lo, hi) = (self.xi[0], self.xi[self.xi.len() - 1]);
        xis.into_iter().filter(|&x| x < lo || x > hi).count()
    }
}

impl SeedAlpha {
    fn at(&self, xi: f64) -> f64 {
        match self {
            SeedAlpha::Constant(a) => *a,
            SeedAlpha::Table(t) => t.alpha(xi),
        }
    }
}

impl std::str::FromStr for ConductanceModel {
    type Err = String;
    /// Parses every model but `seed-table:FILE`, whose file the caller reads (this crate
    /// knows no file formats) before building [`SeedAlpha::Table`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "voxel-stokes" => Ok(ConductanceModel::VoxelStokes),
            "voxel-stokes-floor" => Ok(ConductanceModel::VoxelStokesFloor),
            "voxel-stokes-layers" => Ok(ConductanceModel::VoxelStokesLayers),
            "hagen-poiseuille" => Ok(ConductanceModel::HagenPoiseuille),
            "shape-factor" => Ok(ConductanceModel::ShapeFactor),
            "seed" => Ok(ConductanceModel::Seed { alpha: SeedAlpha::Constant(1.0) }),
            other => match other.strip_prefix("seed:") {
                Some(a) => match a.parse::<f64>() {
                    Ok(v) if v.is_finite() && v > 0.0 => Ok(ConductanceModel::Seed { alpha: SeedAlpha::Constant(v) }),
                    _ => Err(format!("seed:ALPHA needs a positive finite number α, got '{a}'")),
                },
                None => Err(format!(
                    "unknown conductance model '{other}' (expected voxel-stokes, voxel-stokes-floor, voxel-stokes-layers, hagen-poiseuille, shape-factor, seed, seed:ALPHA or seed-table:FILE)"
                )),
            },
        }
    }
}

impl std::fmt::Display for ConductanceModel {
    /// The model's name as `--conductance` takes it ([`ConductanceModel::name`]).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

impl ConductanceModel {
    /// True when the model uses the layer resistances (floors, open conduits) that
    /// [`add_layer_resistances`](crate::extract::add_layer_resistances) must have computed.
    pub fn needs_layer_resistances(&self) -> bool {
        matches!(self, ConductanceModel::VoxelStokesFloor | ConductanceModel::VoxelStokesLayers)
    }

    /// Name as accepted on the command line.
    pub fn name(&self) -> String {
        match self {
            ConductanceModel::VoxelStokes => "voxel-stokes".into(),
            ConductanceModel::VoxelStokesFloor => "voxel-stokes-floor".into(),
            ConductanceModel::VoxelStokesLayers => "voxel-stokes-layers".into(),
            ConductanceModel::HagenPoiseuille => "hagen-poiseuille".into(),
            ConductanceModel::ShapeFactor => "shape-factor".into(),
            ConductanceModel::Seed { alpha: SeedAlpha::Constant(a) } => format!("seed:{a}"),
            ConductanceModel::Seed { alpha: SeedAlpha::Table(t) } => format!("seed-table:{}", t.source),
        }
    }

    /// g′ (voxel⁴) of a section with area `a`, wetted perimeter `p`, Stokes integral `stokes`
    /// and shape parameter `xi`.
    pub fn per_length(&self, a: f64, p: f64, stokes: f64, xi: f64) -> f64 {
        use std::f64::consts::PI;
        if a <= 0.0 {
            return 0.0;
        }
        match self {
            ConductanceModel::VoxelStokes
            | ConductanceModel::VoxelStokesFloor
            | ConductanceModel::VoxelStokesLayers => stokes,
            ConductanceModel::HagenPoiseuille => a * a / (8.0 * PI),
            ConductanceModel::ShapeFactor => {
                let g = a / (p * p);
                let kappa = if g <= 3f64.sqrt() / 36.0 {
                    0.6
                } else if g <= 0.07 {
                    0.5623
                } else {
                    0.5
                };
                kappa * a * a * g
            }
            ConductanceModel::Seed { alpha } => {
                let rh = a / p;
                4.0 * alpha.at(xi) * PI * (a / PI) * rh * rh
            }
        }
    }
}

/// What a conductance is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transport {
    /// Viscous flow (the chosen model), voxel³ for μ = 1.
    Hydraulic,
    /// Ionic conduction, σ_fluid = 1: g′ = A, voxel units.
    Electrical,
}

/// 1/r, 0 for no resistance at all (a conduit of zero length carries nothing).
fn conductance_of(r: f64) -> f64 {
    if r > 0.0 {
        1.0 / r
    } else {
        0.0
    }
}

/// Σ l/g′ over segments; zero-length segments add nothing, one with length and no
/// conductance makes it infinite.
fn resistance(model: &ConductanceModel, kind: Transport, segs: &[Segment]) -> f64 {
    let mut r = 0.0;
    for &(l, a, p, s, xi) in segs {
        if l <= 0.0 {
            continue;
        }
        let g = per_length_for(model, kind, (a, p, s, xi));
        if g <= 0.0 {
            return f64::INFINITY;
        }
        r += l / g;
    }
    r
}

/// Resistance of a pore side's approach out to the side's length `l`, from its cuts `cuts`
/// (at distance k + ½ from the face layer, [`approach`](crate::extract::approach)):
/// Σ_k w_k / g′_k, w_k the part of [k, k + 1] within [0, l]. Electrical: g′_k = F_k, the cut's
/// area (the Nash-Williams bound). Hydraulic: the section `sec`'s ∫w dA scaled from its
/// `window` (the same section counted as a cut) to the cut's area F_k and perimeter P_k,
/// ∫w dA ∝ A³/P² (module docs, "Approach"). Stops where the cuts do (the region ends nearer
/// than l).
fn approach_resistance(
    cuts: &[Cut],
    window: Cut,
    l: f64,
    sec: SectionProps,
    model: &ConductanceModel,
    kind: Transport,
) -> f64 {
    let (_, _, s, xi) = sec;
    let (a, p) = (window.area, window.perimeter);
    let mut r = 0.0;
    for (k, cut) in cuts.iter().enumerate() {
        let w = (k as f64 + 1.0).min(l) - k as f64;
        if w <= 0.0 {
            break;
        }
        let g = match kind {
            Transport::Electrical => cut.area,
            // A cut or a window without walls: nothing to scale from, no resistance charged.
            Transport::Hydraulic if cut.perimeter <= 0.0 || p <= 0.0 || a <= 0.0 => continue,
            Transport::Hydraulic => {
                let stokes = s * (cut.area / a).powi(3) * (p / cut.perimeter).powi(2);
                model.per_length(cut.area, cut.perimeter, stokes, xi)
            }
        };
        r += w / g;
    }
    r
}

/// How much a pore side of length `l`, charged `side` (its body and neck), falls short of its
/// approach's resistance (module docs, "Approach"): 0 where the body–cone model already
/// charges at least that, and for a side without cuts.
fn approach_shortfall(
    cuts: Option<&[Cut]>,
    window: Option<Cut>,
    l: f64,
    sec: SectionProps,
    side: f64,
    model: &ConductanceModel,
    kind: Transport,
) -> f64 {
    let (Some(cuts), Some(window)) = (cuts.filter(|c| !c.is_empty()), window) else { return 0.0 };
    (approach_resistance(cuts, window, l, sec, model, kind) - side).max(0.0)
}

/// g′ of a section for `kind` (voxel⁴ hydraulic, voxel² electrical).
fn per_length_for(model: &ConductanceModel, kind: Transport, sec: SectionProps) -> f64 {
    match kind {
        Transport::Hydraulic => model.per_length(sec.0, sec.1, sec.2, sec.3),
        Transport::Electrical => sec.0,
    }
}

/// A section scaled to area `ap`: `(area, perimeter, stokes)`.
fn magnified(a: f64, p: f64, stokes: f64, ap: f64) -> (f64, f64, f64) {
    let s2 = ap / a;
    (a * s2, p * s2.sqrt(), stokes * s2 * s2)
}

/// A series segment `(length, area, perimeter, stokes, ξ)`.
type Segment = (f64, f64, f64, f64, f64);

/// A section `(area, perimeter, stokes, ξ)`.
type SectionProps = (f64, f64, f64, f64);

/// What a pore side ends at.
#[derive(Clone, Copy, PartialEq)]
enum SideEnd {
    /// A throat: a constriction by construction (the watershed interface lies on a saddle of
    /// the distance map), so the pore is taken at least as open as it, A_p ≥ A_t.
    Throat,
    /// An image face: a cut through the pore wherever the box happens to lie, no
    /// constriction; the pore may be narrower inside than at the cut, and A_p is its own.
    Face,
}

/// The two segments of a pore side of length `l` ending at a section `sec`, in pore `pore`
/// with the section normal to `axis` (see module docs): the body at the section scaled to the
/// pore's mean section and the neck, a cone from there to `sec`, as its equivalent length at
/// `sec` itself. Scaling keeps the shape, so both share the section's ξ.
fn pore_side(
    net: &Network,
    pore: usize,
    axis: Axis,
    l: f64,
    sec: SectionProps,
    end: SideEnd,
    kind: Transport,
) -> [Segment; 2] {
    let (a, p, s, xi) = sec;
    let mean = net.pores.mean_section(pore, axis);
    let ap = if end == SideEnd::Throat { mean.max(a) } else { mean };
    let body = l.min(net.pores.inscribed_radius[pore]);
    let (ab, pb, sb) = magnified(a, p, s, ap);
    [(body, ab, pb, sb, xi), ((l - body) * neck_factor((a / ap).sqrt(), kind), a, p, s, xi)]
}

/// Resistance of a conical neck per unit length in units of its narrow end's (module docs):
/// (1/l) ∫ (s_t/s(x))ⁿ dx for a linear size s from s_t/ρ to s_t, n = 4 hydraulic, 2 electrical
/// (ρ > 1, a pore narrower than the face it is cut by, widens towards it).
fn neck_factor(rho: f64, kind: Transport) -> f64 {
    match kind {
        Transport::Hydraulic => rho * (1.0 + rho + rho * rho) / 3.0,
        Transport::Electrical => rho,
    }
}

/// Cosine c of the tilt of a straight duct from `a` to `b` ([x, y, z], voxels) against the
/// normal of a section it crosses, normal to `axis`, with second moments `moments` (module
/// docs, "Oblique conduits"): the larger of the line's cosine to the axis and the section's
/// aspect √(I_across / I_along) across and along the line's direction in the plane, at most 1.
/// A circular duct's oblique section is an ellipse stretched by 1/c along the tilt, so a duct
/// the section holds is tilted no further than that aspect allows: both are c for such a
/// duct, and a section as wide along the line as across it (a window the flow crosses
/// normally, whatever the pores' centroids do) gets 1. Also 1 for points less than a voxel
/// apart (no direction to speak of).
fn tilt_cosine(a: [f64; 3], b: [f64; 3], axis: Axis, moments: [f64; 3]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if n < 1.0 {
        return 1.0;
    }
    let line = d[axis.xyz_index()].abs() / n;
    let [wu, wv] = in_plane(axis, d);
    let [iuu, ivv, iuv] = moments;
    let along = wu * wu * iuu + 2.0 * wu * wv * iuv + wv * wv * ivv;
    let across = wv * wv * iuu - 2.0 * wu * wv * iuv + wu * wu * ivv;
    if along <= 0.0 {
        return 1.0;
    }
    line.max((across / along).sqrt().min(1.0))
}

/// Conductance per unit length of a straight duct along a direction at cosine `c` to a section
/// plane's normal, in units of that plane's oblique section's (module docs, "Oblique
/// conduits"): c(1 + c²)/2 hydraulic (exact for a circular duct, whose oblique section is an
/// ellipse of semi-axes r/c and r), c electrical (the normal section's area is c times the
/// oblique one's).
fn oblique_section(c: f64, kind: Transport) -> f64 {
    match kind {
        Transport::Hydraulic => c * (1.0 + c * c) / 2.0,
        Transport::Electrical => c,
    }
}

/// Conductance of every throat conduit (voxel units: voxel³ hydraulic for μ = 1, voxel electrical).
pub fn throat_conductances(net: &Network, model: &ConductanceModel, kind: Transport) -> Vec<f64> {
    let t = &net.throats;
    let bodies = (model == &ConductanceModel::VoxelStokesLayers).then_some(&t.body_inverse_section);
    (0..t.len())
        .map(|i| {
            let (g, layer) = throat_series(net, i, model, kind, bodies.and_then(|b| b.get(i)).copied());
            let at = |v: &Vec<f64>, none: f64| v.get(i).copied().unwrap_or(none);
            layered(
                g,
                LayerTerms {
                    floor: at(&t.layer_resistance, 0.0) / layer,
                    open: at(&t.open_lubrication, 0.0),
                    penalty: at(&t.neck_penalty, 1.0),
                },
                model,
                kind,
            )
        })
        .collect()
}

/// The uncapped hydraulic conductances (voxel³, μ = 1) of every throat conduit under
/// [`ConductanceModel::VoxelStokesLayers`] with its pore bodies charged at `bodies` (as
/// [`Throats::body_inverse_section`](crate::extract::Throats::body_inverse_section)): what
/// the layer stage decides that model's caps against before it has filled them.
pub(crate) fn body_layer_series(net: &Network, bodies: &[[f64; 2]]) -> Vec<f64> {
    let model = ConductanceModel::VoxelStokesLayers;
    (0..net.throats.len()).map(|i| throat_series(net, i, &model, Transport::Hydraulic, Some(bodies[i])).0).collect()
}

/// Throat `i`'s conduit in series, uncapped (module docs), and the throat layer's tilt
/// factor that the floor is charged at. `bodies`: the mean 1/S over each side's pore-body
/// layers (voxel⁻⁴), charged over the body's length instead of the throat section magnified,
/// hydraulically, where > 0 (module docs, "Pore bodies").
fn throat_series(
    net: &Network,
    i: usize,
    model: &ConductanceModel,
    kind: Transport,
    bodies: Option<[f64; 2]>,
) -> (f64, f64) {
    let t = &net.throats;
    let [p1, p2] = t.conns[i];
    let sec = (t.area[i], t.perimeter[i], t.stokes[i], t.xi[i]);
    let [l1, lt, l2] = t.conduit_lengths[i];
    let [b1, mut n1] = pore_side(net, p1 as usize, t.axis[i], l1, sec, SideEnd::Throat, kind);
    let [b2, mut n2] = pore_side(net, p2 as usize, t.axis[i], l2, sec, SideEnd::Throat, kind);
    // The conduit's tilt against the section normal, as far as the section's shape
    // allows it (module docs, "Oblique conduits"): the whole conduit's for the throat
    // layer and the floor's layers, each side's own for its neck, whose length is
    // already taken along the side. An open conduit's lubrication is its pores' own
    // layers, pore body, not duct: left as it is.
    let (ax, m) = (t.axis[i], t.moments[i]);
    let (c1, c2) = [p1, p2].map(|p| net.pores.centroid[p as usize]).into();
    let whole = tilt_cosine(c1, c2, ax, m);
    n1.0 /= oblique_section(tilt_cosine(c1, t.centroid[i], ax, m), kind);
    n2.0 /= oblique_section(tilt_cosine(t.centroid[i], c2, ax, m), kind);
    let layer = whole * oblique_section(whole, kind);
    let one = |seg: Segment| resistance(model, kind, &[seg]);
    let body = |seg: Segment, side: usize| match bodies.map(|b| b[side]) {
        Some(inv) if inv > 0.0 && kind == Transport::Hydraulic => seg.0 * inv,
        _ => one(seg),
    };
    let (rb1, rb2) = (body(b1, 0), body(b2, 1));
    let (rn1, rn2) = (one(n1), one(n2));
    let r = [rb1, rn1, one((lt / layer, sec.0, sec.1, sec.2, sec.3)), rn2, rb2].iter().sum::<f64>();
    // Each side at least its approach's resistance (module docs, "Approach").
    let cuts = |k: usize| t.approach.get(i).map(|a| a[k].as_slice());
    let window = t.window.get(i).copied();
    let short1 = approach_shortfall(cuts(0), window, l1, sec, rb1 + rn1, model, kind);
    let short2 = approach_shortfall(cuts(1), window, l2, sec, rb2 + rn2, model, kind);
    (conductance_of(r + short1 + short2), layer)
}

/// The uncapped series model's ([`ConductanceModel::VoxelStokes`]) hydraulic conductances of
/// every conduit of `net`: what the layer-resistance stage
/// ([`add_layer_resistances`](crate::extract::add_layer_resistances)) decides its caps against,
/// with, for each throat, the larger of this and its series with the bodies charged by their
/// layers (which that stage solves first).
pub fn series_conductances(net: &Network) -> SeriesConductances {
    let model = ConductanceModel::VoxelStokes;
    SeriesConductances {
        throats: throat_conductances(net, &model, Transport::Hydraulic),
        contacts: net.contacts.iter().map(|c| contact_conductance(net, c, &model, Transport::Hydraulic)).collect(),
    }
}

/// Conductance of the boundary conduit of a face contact (same units as [`throat_conductances`]):
/// the pore side from the centroid to the face layer (body and neck, like a throat's), then
/// the face layer's half voxel with the contact's own section. That half voxel is half of an
/// interface (a throat's segment is the voxel pair across its interface, ½ + ½); the other
/// half lies outside the image at the face's uniform pressure. Without it a pore leaving the
/// image through a few voxels would be charged the pore's mean section all the way out.
/// Under [`ConductanceModel::VoxelStokesLayers`] a wall-free contact's hydraulic conductance
/// is that half voxel's alone (module docs, "Wall-free face contacts").
pub fn contact_conductance(net: &Network, c: &FaceContact, model: &ConductanceModel, kind: Transport) -> f64 {
    let sec = (c.area, c.perimeter, c.stokes, c.xi);
    // A pore whose centroid lies in the face layer still has the half voxel to cross; so does
    // a wall-free side's, whose pressure reaches the face layer (module docs, "Wall-free
    // face contacts").
    let reaches_face = c.wall_free && kind == Transport::Hydraulic && model == &ConductanceModel::VoxelStokesLayers;
    let l = if reaches_face { 0.0 } else { (c.length - 0.5).max(0.0) };
    let [body, neck] = pore_side(net, c.pore as usize, c.face.axis, l, sec, SideEnd::Face, kind);
    let r = resistance(model, kind, &[body, neck, (0.5, c.area, c.perimeter, c.stokes, c.xi)]);
    let side = resistance(model, kind, &[body, neck]);
    let g = conductance_of(r + approach_shortfall(Some(&c.approach), Some(c.window), l, sec, side, model, kind));
    layered(g, LayerTerms { floor: c.layer_resistance, open: c.open_lubrication, penalty: c.neck_penalty }, model, kind)
}

/// Conduits `[throats, contacts]` that `model`'s layer floor caps: not open, and below the
/// uncapped [`ConductanceModel::VoxelStokes`]. Zero until
/// [`add_layer_resistances`](crate::extract::add_layer_resistances) and for models without
/// a floor.
pub fn floor_capped(net: &Network, model: &ConductanceModel) -> [usize; 2] {
    let series = ConductanceModel::VoxelStokes;
    let throats = throat_conductances(net, model, Transport::Hydraulic)
        .iter()
        .zip(throat_conductances(net, &series, Transport::Hydraulic))
        .zip(net.throats.open_lubrication.iter().chain(std::iter::repeat(&0.0)))
        .filter(|((f, s), &o)| o == 0.0 && **f < *s)
        .count();
    let contacts = net
        .contacts
        .iter()
        .filter(|c| {
            c.open_lubrication == 0.0
                && contact_conductance(net, c, model, Transport::Hydraulic)
                    < contact_conductance(net, c, &series, Transport::Hydraulic)
        })
        .count();
    [throats, contacts]
}

/// Open conduits `[throats, contacts]`: those that [`ConductanceModel::VoxelStokesLayers`]
/// charges by their layers alone, and the wall-free face contacts (whose layers resist
/// nothing: their face layer's half voxel alone, module docs). Zero until
/// [`add_layer_resistances`](crate::extract::add_layer_resistances).
pub fn open_conduits(net: &Network) -> [usize; 2] {
    let throats = net.throats.open_lubrication.iter().filter(|&&r| r > 0.0).count();
    [throats, net.contacts.iter().filter(|c| c.open_lubrication > 0.0 || c.wall_free).count()]
}

/// What the layers say about one conduit (voxel⁻³ for μ = 1; see
/// [`add_layer_resistances`](crate::extract::add_layer_resistances)): its floor (0: none),
/// its open lubrication (0: not open) and its neck penalty F ≥ 1.
struct LayerTerms {
    floor: f64,
    open: f64,
    penalty: f64,
}

/// The layers' say over a conduit's hydraulic conductance `g` (the series model's):
/// [`ConductanceModel::VoxelStokesFloor`] caps it at 1/R_floor;
/// [`ConductanceModel::VoxelStokesLayers`] gives an open conduit 1/(L_open F) and caps the
/// others at 1/(R_floor F). Zero terms leave `g`, as do every other model and the electrical
/// conductance.
fn layered(g: f64, t: LayerTerms, model: &ConductanceModel, kind: Transport) -> f64 {
    if kind != Transport::Hydraulic {
        return g;
    }
    match model {
        ConductanceModel::VoxelStokesFloor if t.floor > 0.0 => g.min(1.0 / t.floor),
        ConductanceModel::VoxelStokesLayers if t.open > 0.0 => 1.0 / (t.open * t.penalty),
        ConductanceModel::VoxelStokesLayers if t.floor > 0.0 => g.min(1.0 / (t.floor * t.penalty)),
        _ => g,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn models_agree_on_a_circle_where_they_should() {
        use std::f64::consts::PI;
        let r: f64 = 3.0;
        let (a, p) = (PI * r * r, 2.0 * PI * r);
        let hp = PI * r.powi(4) / 8.0;
        assert!((ConductanceModel::HagenPoiseuille.per_length(a, p, 0.0, 1.0) / hp - 1.0).abs() < 1e-12);
        // Shape factor of a circle is 1/(4π) > 0.07 → κ = 1/2, which is Hagen–Poiseuille.
        assert!((ConductanceModel::ShapeFactor.per_length(a, p, 0.0, 1.0) / hp - 1.0).abs() < 1e-12);
        // Seed with α = 1 is 8× HP on a circle (documented).
        assert!(
            (ConductanceModel::Seed { alpha: SeedAlpha::Constant(1.0) }.per_length(a, p, 0.0, 1.0) / hp - 8.0).abs()
                < 1e-12
        );
    }

    #[test]
    fn neck_factor_is_the_integral_over_the_cone() {
        for rho in [1.0, 0.8, 0.5, 0.2, 1.5] {
            // Midpoint rule on the linear size s(x) = 1/ρ + (1 − 1/ρ) x over x ∈ [0, 1].
            let n = 200_000;
            let (mut hyd, mut el) = (0.0, 0.0);
            for k in 0..n {
                let x = (k as f64 + 0.5) / n as f64;
                let size = 1.0 / rho + (1.0 - 1.0 / rho) * x;
                hyd += size.powi(-4) / n as f64;
                el += size.powi(-2) / n as f64;
            }
            assert!((neck_factor(rho, Transport::Hydraulic) / hyd - 1.0).abs() < 1e-8, "ρ = {rho}");
            assert!((neck_factor(rho, Transport::Electrical) / el - 1.0).abs() < 1e-8, "ρ = {rho}");
        }
    }

    #[test]
    fn tilt_is_the_ducts_on_its_own_oblique_section_and_none_on_a_window() {
        use std::f64::consts::PI;
        let r: f64 = 4.0;
        for c in [1.0f64, 0.9, 0.6, 0.3] {
            let sn = (1.0 - c * c).sqrt();
            // A circular duct along (c, sn, 0) cut normal to x: an ellipse of semi-axes r/c
            // along y (the line's direction in the plane, in-plane v) and r along z (u).
            let (a, b) = (r / c, r);
            let ellipse = [PI * a * b.powi(3) / 4.0, PI * a.powi(3) * b / 4.0, 0.0];
            let got = tilt_cosine([0.0; 3], [10.0 * c, 10.0 * sn, 0.0], Axis::X, ellipse);
            assert!((got - c).abs() < 1e-12, "c = {c}: {got}");
            // The same duct turned by 45° about x: the ellipse's axes and the line turn with it.
            let (cu, cv) = (PI * a * b.powi(3) / 4.0, PI * a.powi(3) * b / 4.0);
            let turned = [(cu + cv) / 2.0, (cu + cv) / 2.0, (cv - cu) / 2.0];
            let h = sn / 2f64.sqrt();
            let got = tilt_cosine([0.0; 3], [10.0 * c, 10.0 * h, 10.0 * h], Axis::X, turned);
            assert!((got - c).abs() < 1e-12, "turned, c = {c}: {got}");
            // A round window: the line's tilt says nothing of the flow through it.
            let disc = [PI * r.powi(4) / 4.0, PI * r.powi(4) / 4.0, 0.0];
            assert_eq!(tilt_cosine([0.0; 3], [10.0 * c, 10.0 * sn, 0.0], Axis::X, disc), 1.0);
        }
        // Points less than a voxel apart, and an empty section: no tilt.
        assert_eq!(tilt_cosine([0.0; 3], [0.1, 0.5, 0.0], Axis::X, [1.0, 9.0, 0.0]), 1.0);
        assert_eq!(tilt_cosine([0.0; 3], [1.0, 5.0, 0.0], Axis::X, [0.0; 3]), 1.0);
    }

    #[test]
    fn series_of_equal_segments_is_length_over_g() {
        let g = conductance_of(resistance(
            &ConductanceModel::VoxelStokes,
            Transport::Hydraulic,
            &[(2.0, 4.0, 8.0, 3.0, 1.0), (1.0, 4.0, 8.0, 3.0, 1.0), (5.0, 4.0, 8.0, 3.0, 1.0)],
        ));
        assert!((g - 3.0 / 8.0).abs() < 1e-15);
    }

    #[test]
    fn parses_names() {
        assert_eq!(
            "seed:0.125".parse::<ConductanceModel>().unwrap(),
            ConductanceModel::Seed { alpha: SeedAlpha::Constant(0.125) }
        );
        assert!("poiseuille".parse::<ConductanceModel>().is_err());
        let floor = "voxel-stokes-floor".parse::<ConductanceModel>().unwrap();
        assert_eq!(floor, ConductanceModel::VoxelStokesFloor);
        assert_eq!(floor.name(), "voxel-stokes-floor");
        // Regression: a bad α was reported as an unknown model name.
        for bad in ["seed:nan", "seed:-1", "seed:0", "seed:x"] {
            let e = bad.parse::<ConductanceModel>().unwrap_err();
            assert!(e.contains("seed:ALPHA needs a positive finite number"), "{bad}: {e}");
        }
    }

    #[test]
    fn alpha_table_interpolates_and_holds_its_ends() {
        let t = AlphaTable::new(&[(0.2, 0.05), (0.6, 0.09), (1.0, 0.125)], "test").unwrap();
        assert!((t.alpha(0.4) - 0.07).abs() < 1e-15);
        assert!((t.alpha(0.8) - 0.1075).abs() < 1e-15);
        assert_eq!(t.alpha(0.6), 0.09);
        assert_eq!(t.alpha(0.0), 0.05);
        assert_eq!(t.alpha(3.0), 0.125);
        assert_eq!(t.outside([0.1, 0.5, 1.0, 1.2]), 2);
    }

    #[test]
    fn alpha_table_rejects_bad_points() {
        assert_eq!(AlphaTable::new(&[], "t"), Err(AlphaTableError::Empty));
        assert_eq!(
            AlphaTable::new(&[(0.5, 0.1), (0.5, 0.2)], "t"),
            Err(AlphaTableError::NotIncreasing { point: 2, xi: 0.5, previous: 0.5 })
        );
        assert_eq!(
            AlphaTable::new(&[(0.5, -0.1)], "t"),
            Err(AlphaTableError::BadPoint { point: 1, xi: 0.5, alpha: -0.1 })
        );
        assert!(AlphaTable::new(&[(f64::NAN, 0.1)], "t").unwrap_err().to_string().contains("point 1"));
    }

    #[test]
    fn table_of_one_alpha_is_the_constant_model() {
        let table = AlphaTable::new(&[(0.1, 0.3), (1.0, 0.3)], "t").unwrap();
        let table = ConductanceModel::Seed { alpha: SeedAlpha::Table(Arc::new(table)) };
        let constant = ConductanceModel::Seed { alpha: SeedAlpha::Constant(0.3) };
        for xi in [0.05, 0.5, 1.0] {
            assert_eq!(table.per_length(10.0, 14.0, 0.0, xi), constant.per_length(10.0, 14.0, 0.0, xi));
        }
    }
}
