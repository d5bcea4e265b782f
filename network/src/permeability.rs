//! Absolute permeability and formation factor of a pore network along one axis.
//!
//! Boundary convention (documented because users' k changes with it in other tools): the
//! image's two faces normal to the flow axis are reservoirs at p = ΔP (low face) and p = 0
//! (high face). Every pore touching a face voxel-exactly connects to it through a boundary
//! conduit from its centroid to the face plane, with the face section as its section; inlet
//! pores are *not* held at ΔP themselves. So k does not depend on where pore centres happen to
//! lie, and the domain is the image box: L = n_axis · h, A = n_j · n_k · h² (solid included),
//! both echoed in the result. The four other faces are no-flow.
//!
//! k = Q μ L / (A ΔP) (m²), reported also in mD (1 D = 9.869233e-13 m²).
//! Formation factor F = σ_w/σ_eff = A / (I L) for unit conductivity and voltage, with
//! electrical conductance ∝ area/length per segment on the same conduits.

use crate::conductance::{contact_conductance, throat_conductances, ConductanceModel, Transport};
use crate::error::{NetworkError, NoFlowPath};
use crate::extract::Network;
use crate::grid::Axis;
use crate::solve::{solve_flow, SolveFailure, SolveMethod, SolveParams};
use crate::trim::{trim, TrimReport};
use serde::Serialize;

/// One darcy in m².
pub const DARCY_M2: f64 = 9.869233e-13;

/// `m2` (m²) in millidarcy.
pub fn millidarcy(m2: f64) -> f64 {
    m2 / DARCY_M2 * 1e3
}

/// Physical inputs of the flow solve.
#[derive(Clone, Debug)]
pub struct FlowParams {
    /// Voxel edge (m). Required: there is no default.
    pub voxel_size_m: f64,
    /// Dynamic viscosity (Pa·s); k does not depend on it, Q does. Water at 20 °C: 1.0e-3.
    pub viscosity_pa_s: f64,
    /// Conduit conductance model.
    pub model: ConductanceModel,
    /// Linear solver settings.
    pub solve: SolveParams,
}

/// Permeability and formation factor along one axis.
#[derive(Clone, Debug, Serialize)]
pub struct AxisResult {
    /// Flow axis.
    pub axis: Axis,
    /// Whether a pore path connects the two faces.
    pub percolating: bool,
    /// Why not, when not percolating.
    pub reason: Option<NoFlowPath>,
    /// Permeability (m²); 0 when not percolating.
    pub m2: f64,
    /// Permeability (mD).
    #[serde(rename = "mD")]
    pub md: f64,
    /// |Q_in − Q_out| / Q_in of the hydraulic solve (0 when not percolating).
    pub flux_balance: f64,
    /// Formation factor (dimensionless); `None` when not percolating.
    pub formation_factor: Option<f64>,
    /// Domain length L used in k (m).
    pub length_m: f64,
    /// Cross-section A used in k (m²), solid included.
    pub area_m2: f64,
    /// Pressure drop applied (Pa).
    pub dp_pa: f64,
    /// Volumetric flow rate (m³/s).
    pub q_m3_s: f64,
    /// Pores touching the inlet / outlet face (after trimming).
    pub inlet_pores: usize,
    /// See `inlet_pores`.
    pub outlet_pores: usize,
    /// Linear solver used.
    pub solver: SolveMethod,
    /// What trimming removed.
    pub trimmed: TrimReport,
    /// Pressure of every pore in Pa for the applied `dp_pa` (`None` for trimmed pores and on
    /// a non-percolating axis); not part of the JSON report.
    #[serde(skip)]
    pub pore_pressure_pa: Vec<Option<f64>>,
    /// Potential of every pore in the electrical solve for a unit drop (1 at the inlet face,
    /// 0 at the outlet), `None` as for `pore_pressure_pa`; not part of the JSON report.
    #[serde(skip)]
    pub pore_potential: Vec<Option<f64>>,
}

/// Solves flow along `axis`. A non-percolating axis is a result (k = 0, reason), not an error.
pub fn permeability(net: &Network, axis: Axis, params: &FlowParams) -> Result<AxisResult, NetworkError> {
    let h = params.voxel_size_m;
    if !(h.is_finite() && h > 0.0) {
        return Err(NetworkError::InvalidVoxelSize(h));
    }
    let mu = params.viscosity_pa_s;
    if !(mu.is_finite() && mu > 0.0) {
        return Err(NetworkError::InvalidViscosity(mu));
    }
    let d = net.dims;
    let n_axis = d.extent(axis) as f64;
    let others: f64 = Axis::ALL.iter().filter(|&&a| a != axis).map(|&a| d.extent(a) as f64).product();
    let (length_m, area_m2, dp) = (n_axis * h, others * h * h, 1.0);
    let (keep, trimmed) = trim(net, axis);
    let mut out = AxisResult {
        axis,
        percolating: false,
        reason: None,
        m2: 0.0,
        md: 0.0,
        flux_balance: 0.0,
        formation_factor: None,
        length_m,
        area_m2,
        dp_pa: dp,
        q_m3_s: 0.0,
        inlet_pores: 0,
        outlet_pores: 0,
        solver: SolveMethod::None,
        trimmed,
        pore_pressure_pa: Vec::new(),
        pore_potential: Vec::new(),
    };
    if out.trimmed.pores_kept == 0 {
        out.reason = Some(if net.pores.is_empty() {
            NoFlowPath::NoPoreSpace
        } else {
            NoFlowPath::NoSpanningCluster { axis, clusters: out.trimmed.clusters }
        });
        return Ok(out);
    }
    // Compact numbering of the kept pores.
    let mut id = vec![u32::MAX; net.pores.len()];
    let mut n = 0usize;
    for (p, &k) in keep.iter().enumerate() {
        if k {
            id[p] = n as u32;
            n += 1;
        }
    }
    let solve = |kind: Transport, scale: f64| -> Result<crate::solve::FlowSolution, NetworkError> {
        let g = throat_conductances(net, &params.model, kind);
        let edges: Vec<(u32, u32, f64)> = net
            .throats
            .conns
            .iter()
            .zip(&g)
            .filter(|(c, &g)| keep[c[0] as usize] && g > 0.0)
            .map(|(c, &g)| (id[c[0] as usize], id[c[1] as usize], g * scale))
            .collect();
        let (mut gin, mut gout) = (vec![0.0; n], vec![0.0; n]);
        for c in net.contacts.iter().filter(|c| c.face.axis == axis && keep[c.pore as usize]) {
            let g = contact_conductance(net, c, &params.model, kind) * scale;
            let slot = &mut if c.face.high { &mut gout } else { &mut gin }[id[c.pore as usize] as usize];
            *slot += g;
        }
        solve_flow(n, &edges, &gin, &gout, dp, &params.solve).map_err(|reason| NetworkError::Solve { axis, reason })
    };
    // Hydraulic conductances in SI: voxel³ · h³ / μ  (m³ / (Pa·s)).
    let flow = solve(Transport::Hydraulic, h * h * h / mu)?;
    // A balance worse than 1e-3 means the solve is wrong, not merely ill-conditioned
    // (see `FlowSolution::q`); it is reported either way.
    if flow.flux_balance > 1e-3 {
        return Err(NetworkError::Solve {
            axis,
            reason: SolveFailure::FluxBalance { balance: flow.flux_balance, limit: 1e-3 },
        });
    }
    let elec = solve(Transport::Electrical, 1.0)?;
    out.percolating = true;
    out.q_m3_s = flow.q;
    out.m2 = flow.q * mu * length_m / (area_m2 * dp);
    out.md = millidarcy(out.m2);
    out.flux_balance = flow.flux_balance;
    out.formation_factor = Some(others / (elec.q * n_axis));
    out.solver = flow.method;
    let per_pore = |x: &[f64]| id.iter().map(|&i| (i != u32::MAX).then(|| x[i as usize])).collect();
    out.pore_pressure_pa = per_pore(&flow.pressure);
    out.pore_potential = per_pore(&elec.pressure);
    out.inlet_pores =
        net.contacts.iter().filter(|c| c.face.axis == axis && !c.face.high && keep[c.pore as usize]).count();
    out.outlet_pores =
        net.contacts.iter().filter(|c| c.face.axis == axis && c.face.high && keep[c.pore as usize]).count();
    Ok(out)
}
