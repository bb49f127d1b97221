//! Helpers shared by the integration tests (and, through `#[path]`, by `benches/core_bench.rs` and
//! `examples/profile_tick.rs`): tolerance checks, airflow at a given angle of attack, small
//! reference aircraft, full-throttle inputs, ticks in calm air and refused engine definitions.
//!
//! Each test binary uses a different subset, so unused helpers are expected here.
#![allow(dead_code)]

use pfc_core::aero::{AeroParams, LiftModel};
use pfc_core::aircraft::{Aircraft, AircraftDef, SurfaceDef};
use pfc_core::controls::{ControlAxis, ControlInputs};
use pfc_core::engine::EngineDef;
use pfc_core::math::{Real, Vec3};
use pfc_core::model::{BodyState, Environment, Inputs, Output, State, step};
use pfc_core::wind::{ConstantWind, WeatherSource};

/// `actual` within `tol` of `expected`, with a message naming the quantity.
#[track_caller]
pub fn assert_close(actual: Real, expected: Real, tol: Real, what: &str) {
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: got {actual}, expected {expected} ± {tol} (off by {})",
        (actual - expected).abs()
    );
}

/// Vector version of [`assert_close`] (component-wise).
#[track_caller]
pub fn assert_vec_close(actual: Vec3, expected: Vec3, tol: Real, what: &str) {
    for i in 0..3 {
        assert!(
            (actual[i] - expected[i]).abs() <= tol,
            "{what}[{i}]: got {actual:?}, expected {expected:?} ± {tol}"
        );
    }
}

/// The airflow (panel velocity relative to the air) that an unrotated panel sees at angle of attack
/// `alpha` (rad): `speed·(cos α·f − sin α·n)` with f = −Z and n = +Y, so that
/// `atan2(−v·n, v·f) = α`.
pub fn flow_at(alpha: Real, speed: Real) -> Vec3 {
    Vec3::new(0.0, -alpha.sin(), -alpha.cos()) * speed
}

/// A light aircraft with 7 panels: a mirrored wing, mirrored ailerons outboard, a mirrored
/// elevator behind the centre of mass and one fin on the centre line (normal to the right).
pub fn light_aircraft_def() -> AircraftDef {
    AircraftDef {
        surfaces: vec![
            SurfaceDef {
                name: "wing".into(),
                position: [2.5, 0.0, 0.0],
                chord: 1.5,
                span: 4.0,
                aspect_ratio_override: 7.3,
                ..Default::default()
            },
            SurfaceDef {
                name: "aileron".into(),
                position: [5.0, 0.0, 0.0],
                chord: 1.5,
                span: 1.0,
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
                ..Default::default()
            },
            SurfaceDef {
                name: "fin".into(),
                position: [0.0, 0.8, 4.6],
                rotation_deg: [0.0, 0.0, -90.0],
                mirror: false,
                chord: 1.2,
                span: 1.4,
                flap_fraction: 0.35,
                control_axis: ControlAxis::Rudder,
                ..Default::default()
            },
        ],
        ..Default::default()
    }
}

/// [`light_aircraft_def`], validated.
pub fn light_aircraft() -> Aircraft {
    light_aircraft_def()
        .validate()
        .expect("the reference aircraft validates")
}

/// The aircraft `benches/core_bench.rs` times: eight panels, one full lane batch of the tick (wing,
/// aileron and a Khan & Nahon elevator, mirrored: 6; a fin and a ventral fin), one engine.
pub fn eight_panel_aircraft() -> Aircraft {
    let a = eight_panel_aircraft_def()
        .validate()
        .expect("the bench aircraft validates");
    assert_eq!(a.panels().len(), 8);
    assert_eq!(a.engine_count(), 1);
    a
}

/// [`eight_panel_aircraft`]'s definition, to fly it with another engine model.
pub fn eight_panel_aircraft_def() -> AircraftDef {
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
    AircraftDef {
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
    }
}

/// The gusty cruise in which `benches/core_bench.rs` times a tick (and `examples/profile_tick.rs`
/// counts its instructions).
pub struct BenchFlight {
    /// 600 m up at 52 m/s, sinking 1.5 m/s, with a little roll, pitch and yaw rate.
    pub body: BodyState,
    /// The stick a little off centre, 70 % throttle.
    pub inputs: Inputs,
    /// 8 m/s from 250°: a nonzero wind, so the gusts run (read from the source at 2 Hz).
    pub wind: ConstantWind,
    /// Height above the ground, m.
    pub agl: Real,
    /// Tick length, s (120 Hz).
    pub dt: Real,
}

impl BenchFlight {
    /// One tick of `aircraft` in this flight, writing `state` and `out`: what the benchmark times
    /// and `profile_tick` counts. The aircraft, the body, the inputs and dt pass through
    /// `black_box`, so that the compiler cannot fold the constant flight into the tick.
    #[inline(always)]
    pub fn tick(&mut self, aircraft: &Aircraft, state: &mut State, out: &mut Output) {
        let mut env = Environment {
            weather: &mut self.wind,
            agl: self.agl,
        };
        step(
            std::hint::black_box(aircraft),
            state,
            std::hint::black_box(&self.body),
            std::hint::black_box(&self.inputs),
            &mut env,
            std::hint::black_box(self.dt),
            out,
        );
    }
}

/// [`BenchFlight`]'s numbers.
pub fn bench_flight() -> BenchFlight {
    BenchFlight {
        body: BodyState {
            position: Vec3::new(0.0, 600.0, 0.0),
            linear_velocity: Vec3::new(0.5, -1.5, -52.0),
            angular_velocity: Vec3::new(0.02, -0.01, 0.05),
            ..Default::default()
        },
        inputs: Inputs {
            controls: ControlInputs {
                pitch: 0.1,
                roll: -0.2,
                yaw: 0.05,
                throttle: 0.7,
                flaps: 0.0,
                ..Default::default()
            },
            ..Default::default()
        },
        wind: ConstantWind::from_direction(8.0, 250.0),
        agl: 550.0,
        dt: 1.0 / 120.0,
    }
}

/// `k` copies of [`bench_flight`] with different bodies, for the block benchmarks
/// (`core_tick_block/K`): aircraft `j` flies 0.7·j m/s faster, sinks 0.2·j m/s more, banks its
/// velocity 0.3·j m/s to the side and turns 0.004·j rad/s faster about each axis, so that no two
/// of them compute the same numbers, while all stay in the same gusty cruise (the same branches of
/// the tick: attached flow, no guard tripped).
pub fn bench_flights(k: usize) -> Vec<BenchFlight> {
    (0..k)
        .map(|j| {
            let mut f = bench_flight();
            let s = j as Real;
            f.body.linear_velocity += Vec3::new(0.3 * s, -0.2 * s, -0.7 * s);
            f.body.angular_velocity += Vec3::new(0.004, -0.004, 0.004) * s;
            f
        })
        .collect()
}

/// The one panel `benches/core_bench.rs` times `surface_force` on: docs/model.md §2's reference
/// panel on `model` with a quarter of its chord moving, and its airflow, 5° angle of attack at
/// 50 m/s with 1 m/s of sideslip (it is evaluated at 3° of deflection, ρ = 1.225 kg/m³).
pub fn bench_surface(model: LiftModel) -> (AeroParams, Vec3) {
    let a = pfc_core::math::rad(5.0);
    let p = AeroParams {
        flap_fraction: 0.25,
        ..AeroParams::reference(model)
    };
    (p, Vec3::new(1.0, -a.sin() * 50.0, -a.cos() * 50.0))
}

/// One tick of `aircraft` from a fresh state, with the given weather source and AGL.
pub fn one_tick(
    aircraft: &Aircraft,
    body: &BodyState,
    inputs: &Inputs,
    weather: &mut dyn WeatherSource,
    agl: Real,
    dt: Real,
) -> (State, Output) {
    let mut state = State::new(aircraft);
    let mut out = Output::new(aircraft);
    let mut env = Environment { weather, agl };
    step(aircraft, &mut state, body, inputs, &mut env, dt, &mut out);
    (state, out)
}

/// One tick in calm air, 1000 m above the ground.
pub fn calm_tick(
    aircraft: &Aircraft,
    body: &BodyState,
    inputs: &Inputs,
    dt: Real,
) -> (State, Output) {
    let mut calm = ConstantWind::calm();
    one_tick(aircraft, body, inputs, &mut calm, 1000.0, dt)
}

/// One tick of `state` (not a fresh one: its engines, smoothing and clocks as the caller left
/// them) in calm air, `agl` m above the ground, into `out`.
pub fn calm_step(
    aircraft: &Aircraft,
    state: &mut State,
    body: &BodyState,
    inputs: &Inputs,
    agl: Real,
    dt: Real,
    out: &mut Output,
) {
    let mut calm = ConstantWind::calm();
    let mut env = Environment {
        weather: &mut calm,
        agl,
    };
    step(aircraft, state, body, inputs, &mut env, dt, out);
}

/// The inputs of a full-throttle tick: throttle 1, every other control centred, the hull whole.
pub fn full_throttle() -> Inputs {
    Inputs {
        controls: ControlInputs {
            throttle: 1.0,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// The message with which `validate()` refuses the default aircraft on `engine` (it must refuse).
#[track_caller]
pub fn rejected(engine: EngineDef) -> String {
    AircraftDef {
        engine,
        ..Default::default()
    }
    .validate()
    .expect_err("the definition must be rejected")
    .to_string()
}

/// The total torque the tick's impulses exert about the world point `about`, N·m (world frame):
/// Σ (point − about) × impulse / dt, plus the pure couples.
pub fn torque_about(out: &Output, about: Vec3, dt: Real) -> Vec3 {
    let mut t = out.torque_impulse;
    for i in &out.impulses {
        t += (i.point - about).cross(&i.impulse);
    }
    t / dt
}

/// A level body 1000 m up, flying along −Z at `speed` m/s with `alpha` (rad) of angle of attack.
pub fn level_body(speed: Real, alpha: Real) -> BodyState {
    BodyState {
        position: Vec3::new(0.0, 1000.0, 0.0),
        linear_velocity: flow_at(alpha, speed),
        ..Default::default()
    }
}

/// Whether one tick flags the single panel of `surface` as stalled (`SurfaceDebug::stalled`), with
/// the body pitched up by `alpha_deg` while it flies level at 50 m/s (so the panel's angle of attack
/// is `alpha_deg` plus its incidence) and the pitch input `pitch` (the elevator deflects
/// `-pitch · 25°`).
pub fn stalled_in_tick(surface: SurfaceDef, alpha_deg: Real, pitch: Real) -> bool {
    let def = AircraftDef {
        surfaces: vec![surface],
        ..Default::default()
    };
    let aircraft = def.validate().unwrap();
    let body = BodyState {
        position: Vec3::new(0.0, 1000.0, 0.0),
        orientation: pfc_core::math::Quat::from_axis_angle(&Vec3::x_axis(), alpha_deg.to_radians()),
        linear_velocity: Vec3::new(0.0, 0.0, -50.0),
        angular_velocity: Vec3::zeros(),
    };
    let inputs = Inputs {
        controls: ControlInputs {
            pitch,
            ..Default::default()
        },
        ..Default::default()
    };
    let (_, out) = calm_tick(&aircraft, &body, &inputs, 1.0 / 120.0);
    assert_eq!(out.surfaces.len(), 1);
    out.surfaces[0].stalled
}
