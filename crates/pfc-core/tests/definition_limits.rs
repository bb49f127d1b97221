//! Validation's magnitude limits (`aircraft::MAX_LENGTH_M` and the limits after it): every factor
//! of every force the tick computes is bounded, so that a definition that validates flies with
//! finite impulses. Without them a fuselage drag area of `f32::MAX` validated and the first tick at
//! 50 m/s handed the physics engine an infinite impulse (found by the fuzzer,
//! fuzz/regressions/model_step/).

use pfc_core::aero::LiftModel;
use pfc_core::aircraft::{
    AircraftDef, MAX_AERO_COEFFICIENT, MAX_AIR_DENSITY, MAX_ASPECT_RATIO, MAX_DENSITY_FALLOFF,
    MAX_DRAG_AREA_M2, MAX_ENGINE_RPM, MAX_LENGTH_M, MAX_PANELS, MAX_THRUST_PER_ENGINE_N,
    MIN_ASPECT_RATIO, MIN_EFFICIENCY, SurfaceDef,
};
use pfc_core::controls::{ControlAxis, ControlInputs};
use pfc_core::math::{Real, Vec3};
use pfc_core::model::{BodyState, Environment, Inputs, Output, State, step};
use pfc_core::wind::ConstantWind;

fn with_surface(s: SurfaceDef) -> AircraftDef {
    let mut def = AircraftDef::default();
    def.surfaces.push(s);
    def
}

#[track_caller]
fn rejected(def: &AircraftDef, message: &str) {
    let e = def.validate().expect_err("the definition must be rejected");
    assert_eq!(e.to_string(), message);
}

#[test]
fn the_limits_have_their_documented_values() {
    assert_eq!(MAX_LENGTH_M, 1.0e4);
    assert_eq!(MAX_DRAG_AREA_M2, 1.0e8);
    assert_eq!(MAX_AIR_DENSITY, 1.0e3);
    assert_eq!(MAX_DENSITY_FALLOFF, 1.0);
    assert_eq!(MAX_AERO_COEFFICIENT, 1.0e3);
    assert_eq!((MIN_ASPECT_RATIO, MAX_ASPECT_RATIO), (1.0e-3, 1.0e4));
    assert_eq!(MIN_EFFICIENCY, 1.0e-3);
    assert_eq!(MAX_THRUST_PER_ENGINE_N, 1.0e9);
    assert_eq!(MAX_ENGINE_RPM, 1.0e6);
}

#[test]
fn the_definition_wide_magnitudes_name_the_field_and_the_limit() {
    let mut def = AircraftDef {
        fuselage_drag_area: Real::MAX,
        ..Default::default()
    };
    rejected(
        &def,
        "fuselage_drag_area: must be at most 100000000.0, got 3.4028235e38",
    );
    def.fuselage_drag_area = MAX_DRAG_AREA_M2;
    assert!(def.validate().is_ok(), "the limit itself is allowed");

    let mut def = AircraftDef::default();
    def.center_of_mass[1] = -1.0e30;
    rejected(
        &def,
        "center_of_mass[1]: must be within ±10000.0, got -1e30",
    );

    let mut def = AircraftDef::default();
    def.atmosphere.air_density_sea_level = 1.0e4;
    rejected(
        &def,
        "atmosphere.air_density_sea_level: must be at most 1000.0, got 10000.0",
    );
    def.atmosphere.air_density_sea_level = 1.225;
    def.atmosphere.density_falloff = 2.0;
    rejected(
        &def,
        "atmosphere.density_falloff: must be at most 1.0, got 2.0",
    );

    let mut def = AircraftDef::default();
    def.engine.max_thrust_per_engine = 2.0e9;
    rejected(
        &def,
        "engine.max_thrust_per_engine: must be at most 1000000000.0, got 2000000000.0",
    );
    def.engine.max_thrust_per_engine = 2500.0;
    def.engine.mounts = vec![[0.0, 0.0, 2.0e4]];
    rejected(
        &def,
        "engine.mounts[0][2]: must be within ±10000.0, got 20000.0",
    );
}

#[test]
fn the_surface_magnitudes_name_the_field_and_the_limit() {
    let s = SurfaceDef::default;
    let cases = [
        (
            SurfaceDef {
                position: [0.0, 0.0, -1.0e5],
                ..s()
            },
            "surfaces[0].position[2]: must be within ±10000.0, got -100000.0",
        ),
        (
            SurfaceDef {
                chord: 2.0e4,
                ..s()
            },
            "surfaces[0].chord: must be at most 10000.0, got 20000.0",
        ),
        (
            SurfaceDef { span: 2.0e4, ..s() },
            "surfaces[0].span: must be at most 10000.0, got 20000.0",
        ),
        (
            SurfaceDef {
                lift_slope: 1.0e4,
                ..s()
            },
            "surfaces[0].lift_slope: must be at most 1000.0, got 10000.0",
        ),
        (
            SurfaceDef {
                skin_friction: 1.0e4,
                ..s()
            },
            "surfaces[0].skin_friction: must be at most 1000.0, got 10000.0",
        ),
        (
            SurfaceDef {
                post_stall_drag: 1.0e4,
                ..s()
            },
            "surfaces[0].post_stall_drag: must be at most 1000.0, got 10000.0",
        ),
        (
            SurfaceDef {
                efficiency: 1.0e-4,
                ..s()
            },
            "surfaces[0].efficiency: must be at least 0.001, got 0.0001",
        ),
        (
            // span/chord = 0.5/1000 = 0.0005.
            SurfaceDef {
                chord: 1000.0,
                span: 0.5,
                ..s()
            },
            "surfaces[0].span: gives an aspect ratio span/chord of 0.0005, outside [0.001, \
             10000.0]; set aspect_ratio_override",
        ),
        (
            SurfaceDef {
                aspect_ratio_override: 2.0e4,
                ..s()
            },
            "surfaces[0].aspect_ratio_override: must be 0 or in [0.001, 10000.0], got 20000.0",
        ),
    ];
    for (surface, message) in cases {
        rejected(&with_surface(surface), message);
    }
    // The same tiny aspect ratio is fine when the override gives the whole wing's.
    let split = SurfaceDef {
        chord: 1000.0,
        span: 0.5,
        aspect_ratio_override: 7.0,
        ..s()
    };
    assert!(with_surface(split).validate().is_ok());
}

/// Every factor at its limit at once: the densest air, the largest panels with the steepest lift
/// curve and the worst induced drag (aspect ratio and efficiency at their minimum), lever arms of
/// 10 km, the strongest engines, at the 400 m/s airspeed clamp, pitched into the stall so that
/// both lift models run every branch. Every output stays finite.
#[test]
fn a_definition_at_every_limit_at_once_flies_with_finite_outputs() {
    let mut def = AircraftDef {
        fuselage_drag_area: MAX_DRAG_AREA_M2,
        ..Default::default()
    };
    def.atmosphere.air_density_sea_level = MAX_AIR_DENSITY;
    def.atmosphere.density_falloff = MAX_DENSITY_FALLOFF;
    def.center_of_mass = [-MAX_LENGTH_M; 3];
    def.engine.num_engines = pfc_core::engine::MAX_ENGINES;
    def.engine.max_thrust_per_engine = MAX_THRUST_PER_ENGINE_N;
    def.engine.mounts = vec![[MAX_LENGTH_M; 3]; def.engine.num_engines];
    for i in 0..MAX_PANELS / 2 {
        def.surfaces.push(SurfaceDef {
            position: [MAX_LENGTH_M, -MAX_LENGTH_M, MAX_LENGTH_M],
            rotation_deg: [i as Real * 7.0, 0.0, 0.0],
            control_axis: ControlAxis::Elevator,
            lift_model: if i % 2 == 0 {
                LiftModel::Spec
            } else {
                LiftModel::KhanNahon
            },
            chord: MAX_LENGTH_M,
            span: MAX_LENGTH_M * MIN_ASPECT_RATIO,
            lift_slope: MAX_AERO_COEFFICIENT,
            skin_friction: MAX_AERO_COEFFICIENT,
            flap_fraction: 0.4,
            efficiency: MIN_EFFICIENCY,
            post_stall_drag: MAX_AERO_COEFFICIENT,
            ..Default::default()
        });
    }
    let aircraft = def
        .validate()
        .expect("every value is at its limit, not past it");
    assert_eq!(aircraft.panels().len(), MAX_PANELS);
    let mut state = State::new(&aircraft);
    let mut out = Output::new(&aircraft);
    let mut calm = ConstantWind::calm();
    let inputs = Inputs {
        controls: ControlInputs {
            pitch: 1.0,
            throttle: 1.0,
            ..Default::default()
        },
        ..Default::default()
    };
    // Below the atmosphere's floor, where the linear model is densest; far out, at 450 m/s.
    let body = BodyState {
        position: Vec3::new(1.0e30, -5.0e3, -1.0e30),
        linear_velocity: Vec3::new(0.0, -200.0, -400.0),
        ..Default::default()
    };
    for _ in 0..3 {
        let mut env = Environment {
            weather: &mut calm,
            agl: 10.0,
        };
        step(
            &aircraft, &mut state, &body, &inputs, &mut env, 1.0, &mut out,
        );
        let finite = |v: &Vec3| v.iter().all(|x| x.is_finite());
        assert!(out.ran && out.guard.airspeed_clamped);
        for (k, i) in out.impulses.iter().enumerate() {
            assert!(finite(&i.impulse) && finite(&i.point), "impulse {k}: {i:?}");
        }
        assert!(finite(&out.torque_impulse), "{:?}", out.torque_impulse);
        assert!(finite(&out.aero_force), "{:?}", out.aero_force);
        assert!(out.thrust.is_finite(), "{}", out.thrust);
        // The skin friction alone drags each panel by ½·2000·400²·10⁵·1000 = 1.6·10¹⁶ N.
        assert!(out.aero_force.norm() > 1.0e18, "{:?}", out.aero_force);
    }
}

/// A deploy time of 10⁻⁴¹ s gave an infinite flap rate, and a tick of 0 s (a `refresh_signals`
/// with a negative `dt`) moved the flaps by ∞·0 = NaN degrees into the `FlapAngle` signal (found by
/// the fuzzer, fuzz/regressions/model_step/). The RPM slew is the same product; the RPM itself is
/// bounded because the tick sums it over the engines (17 engines near `f32::MAX` summed to ∞).
#[test]
fn rates_the_tick_multiplies_by_dt_must_be_finite() {
    let mut def = AircraftDef::default();
    def.flaps.flap_deploy_duration = Real::from_bits(13473);
    rejected(
        &def,
        "flaps.flap_deploy_duration: must give a finite flap rate \
         flap_deflection_deg/flap_deploy_duration, got 40.0/1.888e-41",
    );
    def.flaps.flap_deploy_duration = 1.0e-30;
    assert!(def.validate().is_ok(), "40°/10⁻³⁰ s is finite");

    let mut def = AircraftDef::default();
    def.engine.max_rpm = Real::MAX;
    rejected(
        &def,
        "engine.max_rpm: must be at most 1000000.0, got 3.4028235e38",
    );

    let mut def = AircraftDef::default();
    def.engine.rpm_rate = Real::MAX;
    rejected(
        &def,
        "engine.rpm_rate: must give a finite RPM slew rpm_rate·max_rpm, got 3.4028235e38·2700.0",
    );
}
