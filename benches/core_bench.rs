//! Criterion benchmarks of the core: one surface, and one whole tick of an 8-panel aircraft, with
//! the static engine (`core_tick`) and with the propeller engine (`core_tick_propeller`, whose
//! slipstream washes four of the eight panels: the elevators and both fins).
//!
//! Targets (issue 12): `surface_force/spec` ≤ 15 ns, `surface_force/khan_nahon` ≤ 25 ns,
//! `core_tick` ≤ 150 ns, `core_tick_propeller` ≤ 200 ns (and ≤ 1.3 × `core_tick`). Run with
//! `cargo bench --bench core_bench -- --warm-up-time 1 --measurement-time 3`; the same four cases
//! run in a plain loop for instruction counts in `crates/pfc-core/examples/profile_tick.rs`
//! (docs/benchmarks.md).
//!
//! `core_tick_block/K` and `core_tick_propeller_block/K` tick K independent aircraft (the same
//! definition, K different bodies from `common::bench_flights`) one after the other in each
//! iteration, reported per aircraft-tick (criterion's throughput in elements): whether the
//! processor overlaps independent ticks better than the one aircraft's successive ticks, which
//! share their state (docs/benchmarks.md, "Several aircraft side by side (measured)"). `K = 1` is
//! the plain tick, measured in the same group for the comparison.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pfc::core::aero::{LiftModel, SurfaceFrame, surface_force};
use pfc::core::aircraft::Aircraft;
use pfc::core::engine::EngineModel;
use pfc::core::math::rad;
use pfc::core::model::{Output, State};

/// The core's test helpers, for the 8-panel aircraft, the flight and the panel measured here
/// (written once, there).
#[path = "../crates/pfc-core/tests/common/mod.rs"]
mod common;

fn bench_surface(c: &mut Criterion) {
    let mut g = c.benchmark_group("surface_force");
    let frame = SurfaceFrame::identity();
    for (name, model) in [
        ("spec", LiftModel::Spec),
        ("khan_nahon", LiftModel::KhanNahon),
    ] {
        // 5° angle of attack at 50 m/s, with a little sideslip, and 3° of deflection.
        let (p, flow) = common::bench_surface(model);
        g.bench_function(name, |b| {
            b.iter(|| {
                surface_force(
                    black_box(&p),
                    black_box(&frame),
                    black_box(flow),
                    black_box(rad(3.0)),
                    black_box(1.225),
                )
            })
        });
    }
    g.finish();
}

fn bench_tick(c: &mut Criterion) {
    bench_tick_of(c, "core_tick", common::eight_panel_aircraft());
    let mut def = common::eight_panel_aircraft_def();
    def.engine.model = EngineModel::Propeller;
    let propeller = def
        .validate()
        .expect("the propeller bench aircraft validates");
    bench_tick_of(c, "core_tick_propeller", propeller.clone());
    bench_block_of(c, "core_tick_block", &common::eight_panel_aircraft());
    bench_block_of(c, "core_tick_propeller_block", &propeller);
}

/// The block sizes timed: one aircraft (the plain tick), and blocks of 2, 4 and 8 (a vector of
/// eight `f32` is AVX's width; four, SSE2's).
const BLOCKS: [usize; 4] = [1, 2, 4, 8];

/// K independent ticks of `aircraft` per iteration, for each K of [`BLOCKS`], timed as `name/K`
/// per aircraft-tick.
fn bench_block_of(c: &mut Criterion, name: &str, aircraft: &Aircraft) {
    let mut g = c.benchmark_group(name);
    for k in BLOCKS {
        let mut flights = common::bench_flights(k);
        let mut states: Vec<State> = (0..k).map(|_| State::new(aircraft)).collect();
        let mut outs: Vec<Output> = (0..k).map(|_| Output::new(aircraft)).collect();
        tick_block(aircraft, &mut flights, &mut states, &mut outs);
        // Every aircraft of the block ran, and no two computed the same force.
        assert!(outs.iter().all(|o| o.ran && o.aero_force.norm() > 1.0));
        assert!(outs.windows(2).all(|w| w[0].aero_force != w[1].aero_force));
        g.throughput(Throughput::Elements(k as u64));
        g.bench_function(k.to_string(), |b| {
            b.iter(|| tick_block(aircraft, &mut flights, &mut states, &mut outs))
        });
    }
    g.finish();
}

/// One tick of `aircraft` in gusty cruise, timed as `name`.
fn bench_tick_of(c: &mut Criterion, name: &str, aircraft: Aircraft) {
    let mut state = State::new(&aircraft);
    let mut out = Output::new(&aircraft);
    let mut flight = common::bench_flight();
    let mut run = |state: &mut State, out: &mut Output| {
        flight.tick(&aircraft, state, out);
        black_box(&out.impulses[0]);
    };
    // One tick first, checked here, so that a filter that skips this bench skips the check too.
    run(&mut state, &mut out);
    assert!(out.ran && out.wind.norm() > 1.0 && state.signals.airspeed_kmh > 150.0);
    assert!(state.engines[0].rpm > 0.0, "{name}: the engine turns");
    c.bench_function(name, |b| b.iter(|| run(&mut state, &mut out)));
}

/// One tick of each aircraft of a block, one after the other.
fn tick_block(
    aircraft: &Aircraft,
    flights: &mut [common::BenchFlight],
    states: &mut [State],
    outs: &mut [Output],
) {
    for ((flight, state), out) in flights.iter_mut().zip(states).zip(outs.iter_mut()) {
        flight.tick(aircraft, state, out);
    }
    black_box(&outs[outs.len() - 1].impulses[0]);
}

criterion_group!(benches, bench_surface, bench_tick);
criterion_main!(benches);
