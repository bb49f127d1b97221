//! The core's benchmarks (`benches/core_bench.rs`) as a plain loop, for instruction counts:
//! `cargo build --release -p pfc-core --example profile_tick`, then
//!
//! ```text
//! valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*run_loop*' \
//!     target/release/examples/profile_tick tick|propeller|per_surface|spec|khan_nahon [N]
//! valgrind ... target/release/examples/profile_tick block|block_propeller K [N]
//! ```
//!
//! `tick` is `core_tick` (the 8-panel aircraft on the static engine, in gusty cruise), `propeller`
//! is `core_tick_propeller` (the same on the propeller engine, its slipstream on four panels),
//! `spec` and `khan_nahon` are `surface_force/spec` and `surface_force/khan_nahon` (one panel, one
//! call). `per_surface` has no benchmark: it is `propeller` with per-surface airflow (each panel's
//! own v + ω × r), the way the trainer preset flies. `block K` and `block_propeller K` are
//! `core_tick_block/K` and `core_tick_propeller_block/K`: K independent aircraft ticked one after the
//! other in each call (divide by N·K for one aircraft-tick). The same aircraft, flight and inputs as the
//! benchmarks, so the counts are theirs: the
//! instructions collected divided by N (default 100 000) are one call's. With
//! `CARGO_PROFILE_RELEASE_DEBUG=true` in the build, `callgrind_annotate --auto=yes` (and
//! `--dump-instr=yes` in the run) shows them line by line. Without valgrind it prints the wall
//! time per call, which on a shared machine says little.

use std::hint::black_box;

use pfc_core::aero::{LiftModel, SurfaceFrame, surface_force};
use pfc_core::aircraft::{Aircraft, AirflowMode};
use pfc_core::engine::EngineModel;
use pfc_core::math::rad;
use pfc_core::model::{Output, State};

/// The integration tests' reference aircraft, the same file the benchmark reads.
#[path = "../tests/common/mod.rs"]
mod common;

/// `n` calls of `one`, timed: prints the wall time per call, and on Linux the thread's own time
/// on the CPU per call (`/proc/thread-self/schedstat`), which leaves out the time other processes
/// had the core on a shared machine.
fn timed(n: usize, one: impl FnMut()) {
    let cpu = cpu_ns();
    let t = std::time::Instant::now();
    run_loop(n, one);
    let e = t.elapsed().as_secs_f64();
    let cpu = cpu_ns().zip(cpu).map(|(b, a)| (b - a) as f64 / n as f64);
    println!("{:.1} ns per call over {n}", e * 1e9 / n as f64);
    if let Some(c) = cpu {
        println!("{c:.1} ns of CPU time per call");
    }
}

/// `n` calls of `one`: the only code callgrind collects.
#[inline(never)]
fn run_loop(n: usize, mut one: impl FnMut()) {
    for _ in 0..n {
        one();
    }
}

/// The thread's time on the CPU so far, ns (the first field of `/proc/thread-self/schedstat`), or
/// `None` where there is no such file.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// One tick of `aircraft` in the benchmark's gusty cruise, run `n` times.
fn ticks(aircraft: &Aircraft, n: usize) {
    let mut state = State::new(aircraft);
    let mut out = Output::new(aircraft);
    let mut flight = common::bench_flight();
    timed(n, || {
        flight.tick(aircraft, &mut state, &mut out);
        black_box(&out.impulses[0]);
    });
    assert!(out.ran && state.signals.airspeed_kmh > 150.0 && state.engines[0].rpm > 0.0);
}

/// K independent ticks of `aircraft` (the bodies of `common::bench_flights`) per call, `n` calls.
fn block(aircraft: &Aircraft, k: usize, n: usize) {
    let mut flights = common::bench_flights(k);
    let mut states: Vec<State> = (0..k).map(|_| State::new(aircraft)).collect();
    let mut outs: Vec<Output> = (0..k).map(|_| Output::new(aircraft)).collect();
    timed(n, || {
        for ((flight, state), out) in flights.iter_mut().zip(&mut states).zip(&mut outs) {
            flight.tick(aircraft, state, out);
        }
        black_box(&outs[k - 1].impulses[0]);
    });
    println!("{k} aircraft per call");
    assert!(outs.iter().all(|o| o.ran) && states.iter().all(|s| s.engines[0].rpm > 0.0));
}

/// The propeller bench aircraft (`core_tick_propeller`).
fn propeller_aircraft() -> Aircraft {
    let mut def = common::eight_panel_aircraft_def();
    def.engine.model = EngineModel::Propeller;
    def.validate().expect("the propeller aircraft validates")
}

/// One call of `surface_force` on the benchmark's panel, `n` times.
fn surfaces(model: LiftModel, n: usize) {
    let frame = SurfaceFrame::identity();
    let (p, flow) = common::bench_surface(model);
    timed(n, || {
        black_box(surface_force(
            black_box(&p),
            black_box(&frame),
            black_box(flow),
            black_box(rad(3.0)),
            black_box(1.225),
        ));
    });
}

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "tick".into());
    let mut count = |what: &str, default: usize| {
        args.next().map_or(default, |a| {
            a.parse()
                .unwrap_or_else(|e| panic!("{what}: `{a}` is not a count: {e}"))
        })
    };
    let k = if name.starts_with("block") {
        count("K", 1).max(1)
    } else {
        1
    };
    let n = count("N", 100_000);
    match name.as_str() {
        "tick" => ticks(&common::eight_panel_aircraft(), n),
        "propeller" => ticks(&propeller_aircraft(), n),
        "block" => block(&common::eight_panel_aircraft(), k, n),
        "block_propeller" => block(&propeller_aircraft(), k, n),
        "per_surface" => {
            let mut def = common::eight_panel_aircraft_def();
            def.engine.model = EngineModel::Propeller;
            def.airflow = AirflowMode::PerSurface;
            ticks(
                &def.validate().expect("the per-surface aircraft validates"),
                n,
            );
        }
        "spec" => surfaces(LiftModel::Spec, n),
        "khan_nahon" => surfaces(LiftModel::KhanNahon, n),
        other => panic!(
            "`{other}`: expected tick, propeller, per_surface, block, block_propeller, spec or khan_nahon"
        ),
    }
}
