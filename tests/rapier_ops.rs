//! The world's re-placing operations: `World::retrim`, `World::teleport`, `World::respawn` and
//! `World::refresh_signals`.

use pfc::core::aircraft::Aircraft;
use pfc::core::model::BodyState;
use pfc::math::{Real, Vec3};
use pfc::prelude::*;
use pfc::rapier::world::{attitude, heading_deg};
use pfc::rapier::{AircraftPose, Spawn, World, presets, trim};

const HZ: usize = 120;

fn trainer_without_gusts() -> Aircraft {
    let mut def = presets::load_def("trainer").unwrap();
    def.wind.gust_intensity = 0.0;
    def.validate().unwrap()
}

fn steps(w: &mut World, n: usize) {
    for _ in 0..n {
        w.step();
    }
}

/// Flying at 500 m toward heading 90 with a little bank and rudder, re-trimmed for 55 m/s at
/// 800 m: level along the heading it had, at the trim's speed, height and RPM, at once.
#[test]
fn retrim_levels_the_aircraft_over_where_it_is_keeping_its_heading() {
    let trainer = trainer_without_gusts();
    let mut w = World::default();
    let spawn = Spawn::new(AircraftPose::from_attitude(
        Vec3::new(100.0, 500.0, -200.0),
        90.0,
        5.0,
        10.0,
    ))
    .forward_speed(50.0)
    .controls(ControlInputs {
        roll: 0.1,
        yaw: 0.2,
        throttle: 0.4,
        ..Default::default()
    });
    let id = w.spawn(trainer.clone(), &spawn);
    steps(&mut w, 2 * HZ);
    let before = w.body_state(id).unwrap();
    let heading = heading_deg(before.orientation);

    let t = trim::level(&trainer, 55.0, 800.0).unwrap();
    w.retrim(id, &t).unwrap();

    let after = w.body_state(id).unwrap();
    // Over the same point, at the trim's altitude.
    assert_eq!(after.position.x, before.position.x);
    assert_eq!(after.position.z, before.position.z);
    assert_eq!(after.position.y, 800.0);
    // Heading-level times the trim airspeed: no climb, 55 m/s, along the old heading.
    let level = attitude(heading, 0.0, 0.0) * -Vec3::z();
    assert!((after.linear_velocity - level * 55.0).norm() < 1e-3);
    assert!(after.linear_velocity.y.abs() < 1e-5);
    assert!((after.linear_velocity.norm() - 55.0).abs() < 1e-3);
    assert!((heading_deg(after.orientation) - heading).abs() < 1e-2);
    assert_eq!(after.angular_velocity, Vec3::zeros());
    // The trim's controls and RPM.
    let f = w.flight(id).unwrap();
    assert_eq!(f.inputs.controls, t.controls());
    assert!(!f.state().engines.is_empty());
    for e in &f.state().engines {
        assert_eq!(e.rpm, t.rpm);
    }
    // The signals show the new state before any step.
    let s = w.signals(id).unwrap();
    assert_eq!(s.altitude_m, 800.0);
    assert!(
        (s.airspeed_kmh - 55.0 * 3.6).abs() < 0.01,
        "{}",
        s.airspeed_kmh
    );

    // And it holds its altitude, hands off, for 10 s.
    let mut worst: Real = 0.0;
    for _ in 0..10 * HZ {
        w.step();
        worst = worst.max((w.signals(id).unwrap().altitude_m - 800.0).abs());
    }
    assert!(worst < 2.0, "altitude off by {worst} m");
}

/// A teleport to 1234 m at 60 m/s toward heading 45: the altitude and airspeed signals read the
/// new state at once, and the engines are untouched.
#[test]
fn teleport_shows_the_new_state_in_the_signals_at_once() {
    let mut w = World::default();
    let (id, _) = w
        .spawn_trimmed(presets::trainer(), Vec3::new(0.0, 300.0, 0.0), 0.0, 50.0)
        .unwrap();
    steps(&mut w, HZ);
    let rpm_before: Vec<Real> = w
        .flight(id)
        .unwrap()
        .state()
        .engines
        .iter()
        .map(|e| e.rpm)
        .collect();
    let q = attitude(45.0, 0.0, 0.0);
    let target = BodyState {
        position: Vec3::new(500.0, 1234.0, -700.0),
        orientation: q,
        linear_velocity: q * -Vec3::z() * 60.0,
        angular_velocity: Vec3::zeros(),
    };
    w.teleport(id, &target).unwrap();

    assert_eq!(w.body_state(id).unwrap().position, target.position);
    let s = w.signals(id).unwrap();
    assert_eq!(s.altitude_m, 1234.0);
    assert!((s.airspeed_kmh - 216.0).abs() < 0.01, "{}", s.airspeed_kmh);
    assert!((s.heading_deg - 45.0).abs() < 0.01, "{}", s.heading_deg);
    // The smoothed AGL restarts at the new height (flat ground at y = 0) instead of gliding to it.
    assert!(
        (s.altitude_agl_m - 1234.0).abs() < 0.01,
        "{}",
        s.altitude_agl_m
    );
    let rpm_after: Vec<Real> = w
        .flight(id)
        .unwrap()
        .state()
        .engines
        .iter()
        .map(|e| e.rpm)
        .collect();
    assert_eq!(rpm_after, rpm_before);
}

/// `refresh_signals` alone, after `set_body_state`: the signals follow the body without a step.
#[test]
fn refresh_signals_reads_the_body_as_it_is_now() {
    let mut w = World::default();
    let (id, _) = w
        .spawn_trimmed(presets::trainer(), Vec3::new(0.0, 300.0, 0.0), 0.0, 50.0)
        .unwrap();
    steps(&mut w, 10);
    let mut s = w.body_state(id).unwrap();
    s.position.y = 650.0;
    w.set_body_state(id, &s).unwrap();
    assert!((w.signals(id).unwrap().altitude_m - 300.0).abs() < 1.0);
    w.refresh_signals(id).unwrap();
    assert_eq!(w.signals(id).unwrap().altitude_m, 650.0);
    assert_eq!(w.body_state(id).unwrap(), s);
}

/// After flying two seconds and being respawned, an aircraft is exactly as a freshly spawned
/// one: same body state, inputs and flight-model state, and the next second flies the same bits.
#[test]
fn respawn_starts_over_exactly_as_spawn() {
    let trainer = presets::trainer();
    let spawn = Spawn::new(AircraftPose::from_attitude(
        Vec3::new(0.0, 400.0, 0.0),
        30.0,
        2.0,
        0.0,
    ))
    .forward_speed(50.0)
    .gust_seed(1.25)
    .engine_rpm(2000.0)
    .controls(ControlInputs {
        throttle: 0.6,
        ..Default::default()
    });

    let mut flown = World::default();
    let id = flown.spawn(trainer.clone(), &spawn);
    flown
        .set_controls(
            id,
            ControlInputs {
                pitch: 0.3,
                roll: -0.5,
                throttle: 1.0,
                ..Default::default()
            },
        )
        .unwrap();
    steps(&mut flown, 2 * HZ);
    flown.respawn(id, &spawn).unwrap();

    let mut fresh = World::default();
    let fid = fresh.spawn(trainer, &spawn);

    let b = flown.body_state(id).unwrap();
    assert_eq!(b.position, spawn.pose.position);
    assert_eq!(b.orientation, spawn.pose.orientation);
    assert_eq!(b.linear_velocity, spawn.velocity);
    assert_eq!(b.angular_velocity, spawn.angular_velocity);
    assert_eq!(flown.inputs(id).unwrap(), fresh.inputs(fid).unwrap());
    assert_eq!(
        flown.flight(id).unwrap().state(),
        fresh.flight(fid).unwrap().state()
    );
    for e in &flown.flight(id).unwrap().state().engines {
        assert_eq!(e.rpm, 2000.0);
    }

    steps(&mut flown, HZ);
    steps(&mut fresh, HZ);
    assert_eq!(
        flown.body_state(id).unwrap(),
        fresh.body_state(fid).unwrap()
    );
    assert_eq!(flown.signals(id).unwrap(), fresh.signals(fid).unwrap());
}

/// A trimmed spawn in a 5 m/s wind from the west (blowing toward +X, across an aircraft heading
/// 0) is trimmed against the air: its ground velocity is the trim airspeed along the nose plus
/// the wind, (5, 0, −50) m/s, so it has no sideslip, keeps heading 0 and holds its height.
/// Trimmed against calm air instead it would start with a 5.7° sideslip (atan 5/50) and
/// weathervane west.
#[test]
fn a_trimmed_spawn_in_a_crosswind_holds_heading_and_height() {
    let mut w = World::default();
    // At 500 m the gradient factor is 1: the whole 5 m/s.
    w.set_weather(Box::new(ConstantWind::from_direction(5.0, 270.0)));
    let (id, t) = w
        .spawn_trimmed(
            trainer_without_gusts(),
            Vec3::new(0.0, 500.0, 0.0),
            0.0,
            50.0,
        )
        .unwrap();
    let v = w.body_state(id).unwrap().linear_velocity;
    assert!(
        (v - Vec3::new(5.0, 0.0, -t.airspeed_ms)).norm() < 1e-4,
        "{v:?}"
    );
    let mut worst_heading: Real = 0.0;
    let mut worst_alt: Real = 0.0;
    for _ in 0..10 * HZ {
        w.step();
        let s = w.signals(id).unwrap();
        worst_heading = worst_heading.max(pfc::core::math::wrap_180(s.heading_deg).abs());
        worst_alt = worst_alt.max((s.altitude_m - 500.0).abs());
    }
    assert!(worst_heading < 0.5, "heading drifted by {worst_heading}°");
    assert!(worst_alt < 2.0, "altitude drifted by {worst_alt} m");
    assert!(w.signals(id).unwrap().sideslip_deg.abs() < 0.2);
}

/// A re-trim in wind does the same from wherever the aircraft is: the trim airspeed along its
/// heading (90°, east) plus the steady wind (5 m/s from the south, so blowing toward −Z), which
/// becomes the wind the aircraft last read.
#[test]
fn retrim_in_wind_adds_the_steady_wind_at_the_new_place() {
    let mut w = World::default();
    w.set_weather(Box::new(ConstantWind::from_direction(5.0, 180.0)));
    let spawn = Spawn::new(AircraftPose::from_attitude(
        Vec3::new(0.0, 300.0, 0.0),
        90.0,
        0.0,
        0.0,
    ))
    .forward_speed(40.0);
    let id = w.spawn(trainer_without_gusts(), &spawn);
    steps(&mut w, HZ);
    let t = trim::level(&trainer_without_gusts(), 50.0, 800.0).unwrap();
    w.retrim(id, &t).unwrap();
    let b = w.body_state(id).unwrap();
    let expected = attitude(heading_deg(b.orientation), 0.0, 0.0) * -Vec3::z() * 50.0
        + Vec3::new(0.0, 0.0, -5.0);
    assert!(
        (b.linear_velocity - expected).norm() < 1e-3,
        "{:?}",
        b.linear_velocity
    );
    // The wind read for the trim is the aircraft's steady wind; the next read is 0.5 s away.
    let wind = &w.flight(id).unwrap().state().wind;
    assert!((wind.steady() - Vec3::new(0.0, 0.0, -5.0)).norm() < 1e-5);
    assert_eq!(wind.timer(), pfc::core::wind::WIND_SAMPLE_INTERVAL);
    let reads = wind.reads();
    w.step();
    assert_eq!(w.flight(id).unwrap().state().wind.reads(), reads);
}
