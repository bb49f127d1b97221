//! Fly the trainer in a rapier scene of your own, without `World`: your own bodies, colliders,
//! ground and `PhysicsPipeline`, with pfc's flight model on one body.
//!
//! `cargo run --example own_scene`
//!
//! The trainer is trimmed for 50 m/s at 500 m and flies for 60 s with the trim's controls held.
//! Prints altitude and airspeed every simulated 10 s, and exits non-zero if the altitude moves
//! more than 2 m from the start. See the pfc-rapier crate docs, "Using your own rapier scene".

use std::process::ExitCode;

use pfc::math::{Real, Vec3};
use pfc::prelude::*;
use pfc::rapier::rapier3d::prelude::{
    CCDSolver, ColliderBuilder, ColliderSet, DefaultBroadPhase, ImpulseJointSet, IslandManager,
    MultibodyJointSet, NarrowPhase, PhysicsPipeline, RigidBodySet, SoftBodySet, Vector,
};
use pfc::rapier::{agl, convert, presets, scene};

/// The step, s (120 Hz).
const DT: Real = 1.0 / 120.0;
/// How long to fly, s.
const FLIGHT_S: Real = 60.0;
/// How often to print, s.
const PRINT_EVERY_S: Real = 10.0;
/// Trim airspeed, m/s, and altitude, m.
const AIRSPEED_MS: Real = 50.0;
const ALTITUDE_M: Real = 500.0;
/// The most the altitude may move from the start over the flight, m.
const MAX_DRIFT_M: Real = 2.0;

fn main() -> ExitCode {
    match fly() {
        Ok(drift) if drift <= MAX_DRIFT_M => {
            println!("held altitude within {drift:.3} m over {FLIGHT_S} s");
            ExitCode::SUCCESS
        }
        Ok(drift) => {
            eprintln!("own_scene: the altitude moved {drift:.3} m (more than {MAX_DRIFT_M} m)");
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("own_scene: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Fly the scene; the largest |altitude − start| over the flight, m.
fn fly() -> Result<Real, pfc::rapier::Error> {
    // Your scene: rapier's sets, and a ground slab whose top is y = 0.
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    colliders.insert(
        ColliderBuilder::cuboid(20_000.0, 2.0, 20_000.0).translation(Vector::new(0.0, -2.0, 0.0)),
    );
    let mut islands = IslandManager::new();
    let mut broad_phase = DefaultBroadPhase::new();
    let mut narrow_phase = NarrowPhase::new();
    let mut impulse_joints = ImpulseJointSet::new();
    let mut multibody_joints = MultibodyJointSet::new();
    let mut soft_bodies = SoftBodySet::new();
    let mut ccd = CCDSolver::new();
    let mut pipeline = PhysicsPipeline::new();
    // Speed cap lifted, one solver substep: see `scene::integration_parameters`.
    let params = scene::integration_parameters(DT);

    // The aircraft: body, massless colliders, mass computed, engines and controls in the trim.
    let (plane, trim) = scene::insert_trimmed(
        &mut bodies,
        &mut colliders,
        presets::load("trainer")?,
        Vec3::new(0.0, ALTITUDE_M, 0.0),
        0.0,
        AIRSPEED_MS,
    )?;
    let mut flight = plane.flight;
    println!(
        "trim: pitch {:.2} deg, throttle {:.3}, elevator {:.2} deg, {:.0} RPM",
        trim.pitch_deg, trim.throttle, trim.elevator_deg, trim.rpm
    );
    let mut calm = ConstantWind::calm();
    let start = bodies[flight.handle()].translation().y;
    let mut drift: Real = 0.0;
    let steps = (FLIGHT_S / DT).round() as u64;
    let print_every = (PRINT_EVERY_S / DT).round() as u64;
    println!(
        "{:>5} {:>9} {:>9} {:>10}",
        "t s", "alt m", "AGL m", "IAS km/h"
    );
    for step in 1..=steps {
        // 1. AGL (right before the first step too), 2. the flight model, 3. rapier.
        let here = convert::to_core_vec(bodies[flight.handle()].translation());
        let height = agl::height_above_ground(&bodies, &colliders, Some(flight.handle()), here);
        let mut env = Environment {
            weather: &mut calm,
            agl: height,
        };
        flight.apply(&mut bodies, &mut env, DT);
        pipeline.step(
            Vector::new(0.0, -9.81, 0.0),
            &params,
            &mut islands,
            &mut broad_phase,
            &mut narrow_phase,
            &mut bodies,
            &mut colliders,
            &mut impulse_joints,
            &mut multibody_joints,
            &mut soft_bodies,
            &mut ccd,
            &(),
            &(),
        );
        let y = bodies[flight.handle()].translation().y;
        drift = drift.max((y - start).abs());
        if step % print_every == 0 {
            let s = flight.signals();
            println!(
                "{:>5.0} {:>9.3} {:>9.3} {:>10.2}",
                step as Real * DT,
                y,
                s.altitude_agl_m,
                s.airspeed_kmh
            );
        }
    }
    Ok(drift)
}
