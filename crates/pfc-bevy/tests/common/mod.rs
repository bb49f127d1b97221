//! The headless harness of the tests: an `App` with `MinimalPlugins`, bevy_rapier3d and
//! `PfcPlugin`, no renderer, stepping exactly one physics step of `DT` per `App::update`; and
//! `pfc_rapier::World` beside it for the reference flights.

#![allow(dead_code)]

use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_rapier3d::plugin::context::{DefaultRapierContext, RapierRigidBodySet};
use bevy_rapier3d::prelude::*;
use pfc_bevy::{Aircraft, FlightSignals, PfcPlugin};
use pfc_core::math::{Real, Vec3};
use pfc_core::signals::Signals;
use pfc_rapier::{AircraftId, World, presets};

/// The World's default step, s (120 Hz).
pub const DT: Real = pfc_rapier::world::DEFAULT_DT;

/// Where the comparison flights start: 500 m up, heading 0, trimmed for 50 m/s (180 km/h).
pub const START: Vec3 = Vec3::new(0.0, 500.0, 0.0);
pub const AIRSPEED_MS: Real = 50.0;

/// Which schedule bevy_rapier and the plugin run in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sched {
    /// `PostUpdate` with `TimestepMode::Fixed`: one step of `DT` per frame.
    PostUpdate,
    /// `FixedUpdate` with a fixed tick of `DT` and a manual clock of `DT` per frame.
    Fixed,
    /// `PostUpdate` with `TimestepMode::Variable`: each frame steps the frame's time, here a
    /// manual clock of `DT` per frame (the first frame's clock has not advanced: no step).
    Variable,
}

/// A headless App in `sched`, with the World's flat ground (top at y = 0) as a fixed collider.
pub fn app(sched: Sched) -> App {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins);
    match sched {
        Sched::PostUpdate | Sched::Variable => {
            app.add_plugins((
                RapierPhysicsPlugin::<NoUserData>::default(),
                PfcPlugin::default(),
            ));
        }
        Sched::Fixed => {
            app.add_plugins((
                RapierPhysicsPlugin::<NoUserData>::default().in_fixed_schedule(),
                PfcPlugin::in_fixed_schedule(),
            ));
            let tick = Duration::from_secs_f64(f64::from(DT));
            app.insert_resource(Time::<Fixed>::from_duration(tick));
            app.insert_resource(TimeUpdateStrategy::ManualDuration(tick));
        }
    }
    if sched == Sched::Variable {
        let frame = Duration::from_secs_f64(f64::from(DT));
        app.insert_resource(TimeUpdateStrategy::ManualDuration(frame));
        app.insert_resource(TimestepMode::Variable {
            max_dt: 1.0 / 60.0,
            time_scale: 1.0,
            substeps: 1,
        });
    } else {
        app.insert_resource(TimestepMode::Fixed {
            dt: DT,
            substeps: 1,
        });
    }
    add_ground(&mut app);
    app
}

/// The World's ground slab (`pfc_bevy::spawn_ground`): top at y = 0, 40 km across.
pub fn add_ground(app: &mut App) {
    let world = app.world_mut();
    pfc_bevy::spawn_ground(&mut world.commands());
    world.flush();
}

/// Spawn the preset `name` trimmed at `position` toward `heading_deg` with gust seed `seed`.
pub fn spawn_trimmed(
    app: &mut App,
    name: &str,
    position: Vec3,
    heading_deg: Real,
    seed: Real,
) -> Entity {
    let def = presets::load(name).unwrap();
    let (spawn, _) = pfc_bevy::trimmed_spawn(&def, position, heading_deg, AIRSPEED_MS).unwrap();
    let spawn = spawn.gust_seed(seed);
    let world = app.world_mut();
    let mut commands = world.commands();
    let e = pfc_bevy::spawn_aircraft(&mut commands, def, &spawn);
    world.flush();
    e
}

/// A World with the preset trimmed at [`START`]: the reference flight, and its gust seed.
pub fn reference(name: &str) -> (World, AircraftId, Real) {
    let mut w = World::default();
    let (id, _) = w
        .spawn_trimmed(presets::load(name).unwrap(), START, 0.0, AIRSPEED_MS)
        .unwrap();
    let seed = w.flight(id).unwrap().state().wind.gust_seed;
    (w, id, seed)
}

/// The signals of entity `e` (the plugin's component).
pub fn signals(app: &App, e: Entity) -> Signals {
    app.world().get::<FlightSignals>(e).unwrap().0.clone()
}

/// The rapier body of entity `e`: (position, linear velocity, angular velocity), world frame.
pub fn body(app: &mut App, e: Entity) -> (Vec3, Vec3, Vec3) {
    let world = app.world_mut();
    let mut q = world.query_filtered::<&RapierRigidBodySet, With<DefaultRapierContext>>();
    let set = q.single(world).unwrap();
    let h = set.entity2body()[&e];
    let b = &set.bodies[h];
    let v = |x: bevy::math::Vec3| Vec3::new(x.x, x.y, x.z);
    (v(b.translation()), v(b.linvel()), v(b.angvel()))
}

/// The number of rigid bodies in bevy_rapier's set.
pub fn body_count(app: &mut App) -> usize {
    let world = app.world_mut();
    let mut q = world.query_filtered::<&RapierRigidBodySet, With<DefaultRapierContext>>();
    q.single(world).unwrap().bodies.len()
}

/// Set the controls of entity `e`.
pub fn set_controls(
    app: &mut App,
    e: Entity,
    f: impl FnOnce(&mut pfc_core::controls::ControlInputs),
) {
    let mut c = app
        .world_mut()
        .get_mut::<pfc_bevy::FlightControls>(e)
        .unwrap();
    f(&mut c.0.controls);
}

/// Whether entity `e` has its flight model yet.
pub fn flying(app: &App, e: Entity) -> bool {
    app.world()
        .get::<Aircraft>(e)
        .is_some_and(|a| a.flight().is_some())
}

/// |a − b| / |b|, or |a − b| when b is 0.
pub fn rel(a: Real, b: Real) -> Real {
    if b == 0.0 {
        (a - b).abs()
    } else {
        ((a - b) / b).abs()
    }
}
