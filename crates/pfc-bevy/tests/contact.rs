//! Touchdown and crash messages: the trainer dropped onto the ground, beside the World doing the
//! same drop.

mod common;

use bevy::ecs::message::Messages;
use common::*;
use pfc_bevy::{Crash, Touchdown};
use pfc_core::contact::CrashCause;
use pfc_core::math::{Real, Vec3};
use pfc_rapier::world::{AircraftPose, Spawn, gear_height};
use pfc_rapier::{World, presets};

/// Drop `spawn` in the App and in the World for `steps`; the messages the App sent, and the
/// World's contact report.
fn drop(
    spawn: &Spawn,
    steps: usize,
) -> (Vec<Touchdown>, Vec<Crash>, pfc_core::contact::ContactReport) {
    let def = presets::trainer();
    let mut w = World::default();
    let id = w.spawn(def.clone(), spawn);
    let mut app = app(Sched::PostUpdate);
    let world = app.world_mut();
    let mut commands = world.commands();
    let e = pfc_bevy::spawn_aircraft(&mut commands, def, spawn);
    world.flush();
    let (mut touchdowns, mut crashes) = (Vec::new(), Vec::new());
    for _ in 0..steps {
        w.step();
        app.update();
        let world = app.world_mut();
        touchdowns.extend(world.resource_mut::<Messages<Touchdown>>().drain());
        crashes.extend(world.resource_mut::<Messages<Crash>>().drain());
    }
    assert!(touchdowns.iter().all(|t| t.entity == e) && crashes.iter().all(|c| c.entity == e));
    (touchdowns, crashes, w.contacts(id).unwrap().clone())
}

/// Released level with its wheels 0.1 m above their static compression over the runway, engine
/// off: it falls freely until the wheels touch, so the one touchdown's sink rate is g·t at the
/// touchdown's time t (1 %); the World's sink rate to 1 % and its time exactly; no crash in
/// either. (From 0.5 m, 3.1 m/s, both crash by overload at 5.4 g.)
#[test]
fn a_drop_on_the_gear_is_one_touchdown() {
    const DROP_M: Real = 0.1;
    let h = gear_height(&presets::trainer());
    let spawn = Spawn::new(AircraftPose::at(Vec3::new(0.0, h + DROP_M, 0.0)));
    let (touchdowns, crashes, reference) = drop(&spawn, 240);
    assert_eq!(touchdowns.len(), 1, "{touchdowns:?}");
    assert!(
        crashes.is_empty() && reference.crash.is_none(),
        "{crashes:?}"
    );
    let t = touchdowns[0].touchdown;
    let free_fall = 9.81 * t.time_s as Real;
    assert!(
        rel(t.sink_rate_ms, free_fall) < 0.01,
        "{t:?}, g·t = {free_fall}"
    );
    // It touched within the drop: before the 0.1 m of free fall took √(2·0.1/g) = 0.143 s.
    assert!(t.time_s < (2.0 * f64::from(DROP_M) / 9.81).sqrt(), "{t:?}");
    let r = reference.touchdown.unwrap();
    assert!(rel(t.sink_rate_ms, r.sink_rate_ms) < 0.01, "{t:?} vs {r:?}");
    assert_eq!(t.time_s, r.time_s);
}

/// Released upside down 3 m above the runway: the fuselage, not a wheel, hits the ground: one
/// crash by a collider, at the time the World's crashes.
#[test]
fn a_drop_on_the_roof_is_a_crash() {
    let upside_down = AircraftPose::from_attitude(Vec3::new(0.0, 3.0, 0.0), 0.0, 0.0, 180.0);
    let (_, crashes, reference) = drop(&Spawn::new(upside_down), 240);
    assert_eq!(crashes.len(), 1, "{crashes:?}");
    let c = crashes[0].crash;
    assert_eq!(c.cause, CrashCause::Collider);
    assert_eq!(c.time_s, reference.crash.unwrap().time_s);
}
