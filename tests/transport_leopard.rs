//! Tracer transport through the network of the shipped Leopard sandstone crop (100³,
//! 2.25 µm voxels): the flux-weighted mean arrival time equals the pore volume the tracer
//! reaches over the flow rate (an exact balance for any steady flow through a closed sample,
//! ground-truth.md §10) within the 3 %, in every regime, by the ADE and by the walk;
//! and the stiff cases stay bounded.
//!
//! Expected deviations: the curve's truncation (the run stops when less than 1e-5 of the
//! tracer is missing, or at 1e4 V/Q) and the O(Δt²) remainder of the implicit step's moment
//! correction, below 1e-3; the walk's sampling error σ/(t̄√N) ≈ 0.2 % at 1e5 particles, but
//! more where rare excursions into dead ends carry the mean (measured −1.4 % at Pe = 1e4,
//! where the walk's variance is 89 % below the ADE's: 1e5 walkers seldom diffuse into a dead
//! end, and each that does stays ~1e4 V/Q). The 3 % bound is the issue's.

use poresph::breakthrough::{DispersionRelation, Injection};
use poresph::io::{read_volume, ReadOptions};
use poresph::network::extract::Network;
use poresph::network::grid::Axis;
use poresph::network::permeability::{permeability, AxisResult, FlowParams};
use poresph::network::pipeline::{extract_network, LayerResistances};
use poresph::network::transport::{transport, Drive, TransportParams, WalkParams};
use poresph::network::watershed::WatershedParams;
use poresph::report::network::ImageSummary;
use poresph::report::transport::{TransportContext, TransportReport};
use std::collections::BTreeMap;
use std::path::Path;

fn leopard() -> (Network, FlowParams, AxisResult) {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/leopard_drp317/leopard_100.raw");
    let vol = read_volume(&p, &ReadOptions::default()).unwrap();
    let h = vol.voxel_size_m.unwrap();
    let mask = vol.pore_mask().unwrap();
    let params =
        FlowParams { voxel_size_m: h, viscosity_pa_s: 1e-3, model: Default::default(), solve: Default::default() };
    let ex = extract_network(&mask, &WatershedParams::default(), LayerResistances::Add).unwrap();
    let flow = permeability(&ex.network, Axis::X, &params).unwrap();
    (ex.network, params, flow)
}

fn report(
    net: &Network,
    params: &FlowParams,
    flow: &AxisResult,
    drive: Drive,
    tp: &TransportParams,
    injection: Injection,
) -> TransportReport {
    let run = transport(net, Axis::X, params, flow, drive, tp).unwrap();
    let ctx = TransportContext {
        image: ImageSummary {
            path: "leopard_100".into(),
            dims: [100; 3],
            voxel_size_m: params.voxel_size_m,
            porosity: 0.26,
            pore_components: 1,
        },
        axis: Axis::X,
        network_size: (net.pores.len(), net.throats.len()),
        conductance: "default".into(),
        permeability_m2: flow.m2,
        diffusivity_m2_s: tp.diffusivity_m2_s,
        injection,
        scheme: tp.scheme,
        inlet: tp.inlet,
        outlet: tp.outlet,
        relation: DispersionRelation::ClosedVessel,
        seed: 23,
        timing_s: BTreeMap::new(),
    };
    TransportReport::new(&run, ctx).unwrap()
}

#[test]
fn mean_arrival_is_pore_volume_over_flow_rate_in_every_regime() {
    let (net, params, flow) = leopard();
    let dm = 1e-9;
    let both = TransportParams { diffusivity_m2_s: dm, walk: Some(WalkParams::default()), ..Default::default() };
    // (label, drive, params, injection, check the walk)
    let cases: Vec<(&str, Drive, TransportParams, Injection)> = vec![
        ("Pe 10, ADE and walk", Drive::Peclet(10.0), both.clone(), Injection::Step),
        // The dead ends fill by diffusion over more than 1e4 V/Q at Pe = 1e4: 4e4 pore volumes.
        ("Pe 1e4", Drive::Peclet(1e4), TransportParams { max_pore_volumes: 4e4, ..both.clone() }, Injection::Step),
        (
            "Pe 1e-3",
            Drive::Peclet(1e-3),
            TransportParams { diffusivity_m2_s: dm, ..Default::default() },
            Injection::Step,
        ),
        (
            "D_m = 0, ADE and walk",
            Drive::PressureDrop(10.0),
            TransportParams { diffusivity_m2_s: 0.0, walk: Some(WalkParams::default()), ..Default::default() },
            Injection::Step,
        ),
        (
            "pulse of 1e-9 s, far shorter than a step",
            Drive::Peclet(10.0),
            TransportParams { diffusivity_m2_s: dm, pulse_s: Some(1e-9), ..Default::default() },
            Injection::Pulse { duration_s: 1e-9 },
        ),
    ];
    for (label, drive, tp, injection) in cases {
        let r = report(&net, &params, &flow, drive, &tp, injection);
        eprintln!("{label}:\n{}", r.summary_text());
        let ade = r.ade.as_ref().unwrap();
        // The step matrix is an M-matrix, so 0 ≤ c ≤ 1 holds exactly; what is left is the
        // factorised solve's round-off, of order κ ε with κ the matrix's condition number, which
        // the tail's long steps at Pe = 1e4 raise to ~1e4 (overshoot 3.7e-12 measured).
        assert!(ade.c_range[0] >= -1e-10 && ade.c_range[1] <= 1.0 + 1e-10, "{label}: {:?}", ade.c_range);
        // At Pe = 1e4 the dead ends fill by diffusion over more than 1e4 V/Q: the run stops at
        // the pore-volume limit, and what it left bounds the mean's shortfall exactly.
        assert!(ade.complete || ade.remaining < 1e-3, "{label}: the ADE left {}", ade.remaining);
        for (m, b) in r.curves() {
            assert!(b.arrival_balance.abs() < 0.03, "{label} {m}: t̄/(V/Q) − 1 = {}", b.arrival_balance);
            assert!(b.unrecovered.abs() < 1e-3, "{label} {m}: unrecovered {}", b.unrecovered);
        }
        if let Some(w) = &r.walk {
            assert_eq!(w.arrived, w.particles, "{label}");
        }
        if tp.diffusivity_m2_s == 0.0 {
            assert!(
                r.network.reached_pores < r.network.kept_pores,
                "{label}: dead ends are not reached without diffusion"
            );
        } else {
            assert_eq!(r.network.reached_pores, r.network.kept_pores, "{label}");
        }
    }
}
