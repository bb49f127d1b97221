//! Scenes shared by the root package's rapier tests (a folder, so cargo builds no test of its own).

#![allow(dead_code)] // each test binary uses its own part

use pfc::math::{Real, Vec3};
use pfc::prelude::*;
use pfc::rapier::world::gear_height;
use pfc::rapier::{AircraftId, AircraftPose, Spawn, World, presets};

/// A trainer in flight with fixed controls, in gusty wind, with a given gust seed.
pub fn flying(position: Vec3, seed: Real) -> Spawn {
    Spawn::new(AircraftPose::from_attitude(position, 30.0, 2.0, 5.0))
        .forward_speed(48.0)
        .gust_seed(seed)
        .engine_rpm(2000.0)
        .controls(ControlInputs {
            pitch: 0.05,
            roll: 0.1,
            yaw: -0.05,
            throttle: 0.6,
            flaps: 0.0,
            ..Default::default()
        })
}

/// The scene of the golden digest (`tests/rapier_determinism.rs`): an 8 m/s wind from 300°, one
/// trainer [`flying`] at 400 m with gust seed 0.3, and one on the runway at full throttle with the
/// stick a little back. Returns the two aircraft, in that order.
pub fn golden_scene(w: &mut World) -> (AircraftId, AircraftId) {
    w.set_weather(Box::new(ConstantWind::from_direction(8.0, 300.0)));
    let trainer = std::sync::Arc::new(presets::trainer());
    let g = gear_height(&trainer);
    let a = w.spawn(trainer.clone(), &flying(Vec3::new(0.0, 400.0, 0.0), 0.3));
    let b = w.spawn(
        trainer,
        &Spawn::on_runway(g).controls(ControlInputs {
            throttle: 1.0,
            pitch: 0.2,
            ..Default::default()
        }),
    );
    (a, b)
}
