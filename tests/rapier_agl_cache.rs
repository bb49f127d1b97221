//! AGL without a ray every tick (`crates/pfc-rapier/src/world/agl_cache.rs`): the AGL the world
//! fed to each tick, [`World::agl`], against a fresh ray cast from where the aircraft was when the
//! tick began ([`World::height_above_ground`]), bit for bit, over flat ground, over a raised
//! block and a ball hill with their edges, and down to a touchdown on the gear.
//!
//! Bit equality tick by tick means the cache changes nothing in a run: the only input of the
//! flight model it touches is the AGL, so a world with it flies exactly as one that casts every
//! tick. The gear's strut rays are cast every tick either way.

use pfc::core::trim::TrimTarget;
use pfc::math::{Real, Vec3};
use pfc::rapier::rapier3d::prelude::{ColliderBuilder, Vector};
use pfc::rapier::{AircraftId, World, presets, trim};

/// Step `w` `steps` times; before each step note where the aircraft is, after it compare the AGL
/// the step used with a fresh ray from there. Returns each step's starting point and AGL, m.
fn fly_and_compare(w: &mut World, id: AircraftId, steps: usize) -> Vec<(Vec3, Real)> {
    let mut agls = Vec::with_capacity(steps);
    for k in 0..steps {
        let from = w.body_state(id).unwrap().position;
        w.step();
        let used = w.agl(id).unwrap();
        let ray = w.height_above_ground(from);
        assert_eq!(
            used.to_bits(),
            ray.to_bits(),
            "step {k} at {from:?}: the step used {used} m, the ray reads {ray} m"
        );
        agls.push((from, used));
    }
    agls
}

/// 5 s of a roll and a pull over the default ground (its top at y = 0) from 300 m: every tick's
/// AGL is the ray's, and it is the altitude itself (the origin's height over the top at 0).
#[test]
fn over_flat_ground_the_agl_is_the_rays_every_tick() {
    let mut w = World::default();
    let (id, _) = w
        .spawn_trimmed(presets::trainer(), Vec3::new(0.0, 300.0, 0.0), 30.0, 50.0)
        .unwrap();
    w.flight_mut(id).unwrap().inputs.controls.roll = 0.3;
    let mut agls = fly_and_compare(&mut w, id, 300);
    w.flight_mut(id).unwrap().inputs.controls.roll = 0.0;
    w.flight_mut(id).unwrap().inputs.controls.pitch = 0.3;
    agls.extend(fly_and_compare(&mut w, id, 300));
    // The ground's top is y = 0: the AGL is the origin's height, to the rounding of the slab's
    // centre (y = −2) and half thickness (2) in the ray's arithmetic.
    for (from, agl) in agls {
        assert!(
            (agl - from.y).abs() < 1.0e-4,
            "AGL {agl} m at y = {} m",
            from.y
        );
    }
}

/// A 40 m block (100 m × 100 m) and a ball hill (radius 150 m, its top at y = 50 m) on the
/// runway's line, flown over at about 100 m: over the ground beside them, across each of the
/// block's edges (where the cached square ends and the ray is cast again), over its top and
/// over the hill (cast every tick, its top is not flat), each tick's AGL is the ray's. The block
/// and the hill show as about 60 m and at least 50 m of AGL.
#[test]
fn over_a_block_and_a_hill_the_agl_is_the_rays_every_tick() {
    let mut w = World::default();
    w.colliders.insert(
        ColliderBuilder::cuboid(50.0, 20.0, 50.0)
            .translation(Vector::new(0.0, 20.0, -400.0))
            .build(),
    );
    w.colliders.insert(
        ColliderBuilder::ball(150.0)
            .translation(Vector::new(0.0, -100.0, -750.0))
            .build(),
    );
    let (id, _) = w
        .spawn_trimmed(presets::trainer(), Vec3::new(0.0, 100.0, -150.0), 0.0, 55.0)
        .unwrap();
    // 55 m/s along −Z for 14 s: from z = −150 m past the hill's far side at −900 m.
    let agls = fly_and_compare(&mut w, id, 1680);
    let (mut over_block, mut over_summit) = (0, 0);
    for (from, agl) in agls {
        if (from.z + 400.0).abs() < 45.0 {
            // The block's top is y = 40.
            over_block += 1;
            assert!(
                (agl - (from.y - 40.0)).abs() < 1.0e-3,
                "{agl} m at {from:?}"
            );
        }
        if (from.z + 750.0).abs() < 1.0 {
            // The ball's summit is y = 50; 1 m off it, the sphere is 1/(2·150) m lower at most.
            over_summit += 1;
            assert!((agl - (from.y - 50.0)).abs() < 0.01, "{agl} m at {from:?}");
        }
    }
    // 90 m and 2 m at 55 m/s, 1/120 s a tick: about 196 and 4 ticks.
    assert!(
        (190..=200).contains(&over_block),
        "{over_block} ticks over the block"
    );
    assert!(
        (3..=5).contains(&over_summit),
        "{over_summit} ticks over the summit"
    );
}

/// The trainer trimmed on a 3° glide path at 35 m/s from 10 m up (sinking 35·sin 3° = 1.8 m/s),
/// held on it for 4 s, then power off until the wheels meet the runway and it rolls: through the
/// flare in ground effect, the touchdown (the strut
/// rays find the runway) and the rollout every tick's AGL is the ray's, and the trainer touches
/// down on its wheels, sinking at about the glide's 1.8 m/s, without a crash.
#[test]
fn down_to_touchdown_the_agl_is_the_rays_and_the_gear_lands() {
    let mut w = World::default();
    let trainer = presets::trainer();
    let id = w.add_aircraft(
        trainer.clone(),
        pfc::rapier::AircraftPose::at(Vec3::new(0.0, 10.0, 0.0)),
        Vec3::zeros(),
    );
    let glide = trim::steady(
        &trainer,
        &TrimTarget {
            flight_path: (-3.0 as Real).to_radians(),
            ..TrimTarget::level(35.0, 10.0)
        },
    )
    .unwrap();
    w.retrim(id, &glide).unwrap();
    let mut agls = fly_and_compare(&mut w, id, 480);
    // 4 s down the glide, about 2 m above the runway: power off, and it settles on its wheels.
    w.flight_mut(id).unwrap().inputs.controls.throttle = 0.0;
    agls.extend(fly_and_compare(&mut w, id, 720));
    let c = w.contacts(id).unwrap();
    let td = c.touchdown.expect("it touched down");
    assert!(!c.crashed(), "{c:?}");
    assert!((1.0..2.6).contains(&td.sink_rate_ms), "{td:?}");
    // On the wheels, the origin stands about 1.3 m above the runway (the wheels' bottom).
    let (_, last) = *agls.last().unwrap();
    assert!((0.8..1.8).contains(&last), "AGL on the ground {last} m");
}
