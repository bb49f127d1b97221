//! Bit-identity: run twice, many aircraft against one alone, snapshot and restore, and (with the
//! `enhanced-determinism` feature) a golden digest.

use pfc::math::{Real, Vec3};
use pfc::prelude::*;
use pfc::rapier::{AircraftId, AircraftPose, Spawn, World, WorldConfig, presets};

mod common;
use common::flying;

/// The bits of an aircraft's body state and signals.
fn bits(world: &World, id: AircraftId) -> Vec<u32> {
    let b = world.body_state(id).unwrap();
    let s = world.signals(id).unwrap();
    let mut v: Vec<u32> = [b.position, b.linear_velocity, b.angular_velocity]
        .iter()
        .flat_map(|x| x.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
        .collect();
    v.extend(b.orientation.coords.iter().map(|c| c.to_bits()));
    v.extend(s.values().iter().map(|x| x.to_bits()));
    v
}

fn windy() -> Box<ConstantWind> {
    Box::new(ConstantWind::from_direction(8.0, 300.0))
}

#[test]
fn two_runs_with_the_same_seed_are_bit_identical() {
    let run = || {
        let mut w = World::new(WorldConfig {
            seed: 7,
            ..Default::default()
        });
        w.set_weather(windy());
        let trainer = std::sync::Arc::new(presets::trainer());
        let a = w.spawn(trainer.clone(), &flying(Vec3::new(0.0, 400.0, 0.0), 1.0));
        let g = pfc::rapier::world::gear_height(&trainer);
        let b = w.spawn(
            trainer,
            &Spawn::on_runway(g).controls(ControlInputs {
                throttle: 1.0,
                ..Default::default()
            }),
        );
        for _ in 0..2000 {
            w.step();
        }
        (bits(&w, a), bits(&w, b), w.digest())
    };
    assert_eq!(run(), run());
}

#[test]
fn an_aircraft_among_seven_others_evolves_exactly_as_alone() {
    let trainer = std::sync::Arc::new(presets::trainer());
    let here = Vec3::new(0.0, 600.0, 0.0);
    let mut alone = World::default();
    alone.set_weather(windy());
    let a = alone.spawn(trainer.clone(), &flying(here, 0.7));

    let mut crowd = World::default();
    crowd.set_weather(windy());
    let twin = std::sync::Arc::new(presets::load("twin").unwrap());
    // Three before it, four after it: far apart, in flight, different types and controls.
    for k in 0..3 {
        let p = Vec3::new(
            2000.0 * (k as Real + 1.0),
            500.0 + 50.0 * k as Real,
            -1000.0,
        );
        crowd.spawn(twin.clone(), &flying(p, k as Real));
    }
    let c = crowd.spawn(trainer.clone(), &flying(here, 0.7));
    for k in 0..4 {
        let p = Vec3::new(-2000.0 * (k as Real + 1.0), 700.0, 1500.0 * k as Real);
        let mut s = flying(p, 3.0 + k as Real);
        s.inputs.controls.roll = -0.3;
        crowd.spawn(trainer.clone(), &s);
    }
    assert_eq!(crowd.aircraft_count(), 8);
    for step in 0..600 {
        alone.step();
        crowd.step();
        assert_eq!(bits(&alone, a), bits(&crowd, c), "diverged at step {step}");
    }
}

/// The same with company on the runway: rapier then solves the world in two groups, the
/// aircraft on the ground in all its substeps, the one in flight in one.
#[test]
fn an_aircraft_in_flight_evolves_as_alone_while_others_roll_on_the_runway() {
    let trainer = std::sync::Arc::new(presets::trainer());
    let g = pfc::rapier::world::gear_height(&trainer);
    let here = Vec3::new(0.0, 600.0, 0.0);
    let mut alone = World::default();
    alone.set_weather(windy());
    let a = alone.spawn(trainer.clone(), &flying(here, 0.7));

    let mut crowd = World::default();
    crowd.set_weather(windy());
    let rolling = |x: Real| {
        Spawn::new(AircraftPose::at(Vec3::new(x, g, 0.0))).controls(ControlInputs {
            throttle: 1.0,
            pitch: 0.2,
            ..Default::default()
        })
    };
    crowd.spawn(trainer.clone(), &rolling(-100.0));
    let c = crowd.spawn(trainer.clone(), &flying(here, 0.7));
    crowd.spawn(trainer.clone(), &rolling(100.0));
    for step in 0..600 {
        alone.step();
        crowd.step();
        assert_eq!(bits(&alone, a), bits(&crowd, c), "diverged at step {step}");
    }
}

#[test]
fn a_restored_snapshot_replays_bit_identically_through_ground_contact() {
    let trainer = presets::trainer();
    let g = pfc::rapier::world::gear_height(&trainer);
    let mut w = World::default();
    w.set_weather(windy());
    // Dropped from 0.5 m above its gear, full throttle: bounces, settles, rolls.
    let id = w.spawn(
        trainer,
        &Spawn::on_runway(g + 0.5).controls(ControlInputs {
            throttle: 1.0,
            ..Default::default()
        }),
    );
    for _ in 0..30 {
        w.step();
    }
    let snap = w.snapshot();
    let mut trace = Vec::new();
    for _ in 0..500 {
        w.step();
        trace.push(bits(&w, id));
    }
    // The trainer stands on its [[gear]]: ray-cast struts, not rapier contacts.
    assert!(
        w.flight(id).unwrap().gear().iter().any(|x| x.contact),
        "no ground contact"
    );
    w.restore(&snap);
    assert_eq!(w.steps(), snap.steps());
    for (k, expected) in trace.iter().enumerate() {
        w.step();
        assert_eq!(
            &bits(&w, id),
            expected,
            "diverged at step {k} after restore"
        );
    }
}

/// With rapier's `enhanced-determinism`: 10 000 steps, twice, bit-identical, and a golden digest.
///
/// Run with
/// `cargo test -p pfc --features enhanced-determinism --test rapier_determinism --target-dir target/det`.
#[cfg(feature = "enhanced-determinism")]
#[test]
fn golden_digest_after_ten_thousand_steps() {
    let run = || {
        let mut w = World::new(WorldConfig {
            seed: 42,
            ..Default::default()
        });
        common::golden_scene(&mut w);
        for _ in 0..10_000 {
            w.step();
        }
        w.digest()
    };
    let d = run();
    assert_eq!(d, run(), "two runs differ");
    // Update deliberately when the numbers change on purpose; print with --nocapture.
    println!("golden digest: {d:#018x}");
    assert_eq!(d, GOLDEN_DIGEST, "the numbers changed: {d:#018x}");
}

#[cfg(feature = "enhanced-determinism")]
const GOLDEN_DIGEST: u64 = 0x1df9_20aa_c1e3_48a1;
