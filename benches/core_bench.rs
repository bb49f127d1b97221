//! Criterion benchmarks of the core: one surface, and one whole tick of an 8-panel aircraft.
//!
//! Targets: `surface_force/*` ≤ 15 ns, `core_tick` ≤ 150 ns. Run with
//! `cargo bench --bench core_bench -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use pfc::core::aero::{AeroParams, LiftModel, SurfaceFrame, surface_force};
use pfc::core::aircraft::{Aircraft, AircraftDef, SurfaceDef};
use pfc::core::controls::{ControlAxis, ControlInputs};
use pfc::core::math::{Vec3, rad};
use pfc::core::model::{BodyState, Environment, Inputs, Output, State, step};
use pfc::core::wind::ConstantWind;

fn bench_surface(c: &mut Criterion) {
    let mut g = c.benchmark_group("surface_force");
    let frame = SurfaceFrame::identity();
    // 5° angle of attack at 50 m/s, with a little sideslip, and 3° of deflection.
    let a = rad(5.0);
    let flow = Vec3::new(1.0, -a.sin() * 50.0, -a.cos() * 50.0);
    for (name, model) in [
        ("spec", LiftModel::Spec),
        ("khan_nahon", LiftModel::KhanNahon),
    ] {
        let p = AeroParams {
            flap_fraction: 0.25,
            ..AeroParams::reference(model)
        };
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

/// Eight panels: wing, aileron and elevator mirrored (6), one fin and one ventral fin.
fn eight_panel_aircraft() -> Aircraft {
    let fin = |name: &str, y: f32, axis| SurfaceDef {
        name: name.into(),
        position: [0.0, y, 4.6],
        rotation_deg: [0.0, 0.0, -90.0],
        mirror: false,
        chord: 1.1,
        span: 1.2,
        flap_fraction: 0.35,
        control_axis: axis,
        ..Default::default()
    };
    let def = AircraftDef {
        surfaces: vec![
            SurfaceDef {
                name: "wing".into(),
                position: [2.2, 0.0, 0.0],
                chord: 1.5,
                span: 4.0,
                aspect_ratio_override: 7.3,
                ..Default::default()
            },
            SurfaceDef {
                name: "aileron".into(),
                position: [4.8, 0.0, 0.0],
                chord: 1.5,
                span: 1.2,
                flap_fraction: 0.25,
                aspect_ratio_override: 7.3,
                control_axis: ControlAxis::Aileron,
                ..Default::default()
            },
            SurfaceDef {
                name: "elevator".into(),
                position: [0.9, 0.0, 4.5],
                chord: 1.0,
                span: 1.8,
                flap_fraction: 0.4,
                control_axis: ControlAxis::Elevator,
                lift_model: LiftModel::KhanNahon,
                ..Default::default()
            },
            fin("fin", 0.8, ControlAxis::Rudder),
            fin("ventral", -0.4, ControlAxis::None),
        ],
        ..Default::default()
    };
    let a = def.validate().expect("the bench aircraft validates");
    assert_eq!(a.panels().len(), 8);
    assert_eq!(a.engine_count(), 1);
    a
}

fn bench_tick(c: &mut Criterion) {
    let aircraft = eight_panel_aircraft();
    let mut state = State::new(&aircraft);
    let mut out = Output::new(&aircraft);
    // A nonzero wind, so the gusts are active; read from the source at 2 Hz as in flight.
    let mut wind = ConstantWind::from_direction(8.0, 250.0);
    let body = BodyState {
        position: Vec3::new(0.0, 600.0, 0.0),
        linear_velocity: Vec3::new(0.5, -1.5, -52.0),
        angular_velocity: Vec3::new(0.02, -0.01, 0.05),
        ..Default::default()
    };
    let inputs = Inputs {
        controls: ControlInputs {
            pitch: 0.1,
            roll: -0.2,
            yaw: 0.05,
            throttle: 0.7,
            flaps: 0.0,
        },
        ..Default::default()
    };
    let dt = 1.0 / 120.0;
    c.bench_function("core_tick", |b| {
        b.iter(|| {
            let mut env = Environment {
                weather: &mut wind,
                agl: 550.0,
            };
            step(
                black_box(&aircraft),
                &mut state,
                black_box(&body),
                black_box(&inputs),
                &mut env,
                black_box(dt),
                &mut out,
            );
            black_box(&out.impulses[0]);
        })
    });
    assert!(out.ran && out.wind.norm() > 1.0 && state.signals.airspeed_kmh > 150.0);
}

criterion_group!(benches, bench_surface, bench_tick);
criterion_main!(benches);
