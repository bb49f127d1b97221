//! Free flight (`crates/pfc-rapier/src/world/free_flight.rs`): in the steps where no aircraft can
//! reach the scene, the world moves the bodies itself instead of stepping rapier's pipeline. Each
//! test flies two worlds side by side, one with `WorldConfig::free_flight` and one without, both
//! with `FarColliders::Disable` (as `pfc.Sim` and `pfc.Fleet` fly), and compares them after every
//! step with `World::digest` (every body's pose and velocities and every signal, bit for bit). A
//! single differing bit anywhere in a run fails it.
//!
//! The runs cross the boundary both ways: a take-off from the runway (rapier) into the climb
//! (free), and a glide from 60 m (free) down to a touchdown and roll-out (rapier).

use pfc::core::trim::TrimTarget;
use pfc::math::{Real, Vec3};
use pfc::prelude::*;
use pfc::rapier::pilot::{MissionConfig, ScriptedFlight};
use pfc::rapier::rapier3d::prelude::Vector;
use pfc::rapier::world::gear_height;
mod common;

use pfc::rapier::{
    AircraftId, AircraftPose, FarColliders, Spawn, World, WorldConfig, presets, trim,
};

const HZ: usize = 120;

fn config(free_flight: bool) -> WorldConfig {
    WorldConfig {
        far_colliders: FarColliders::Disable,
        free_flight,
        seed: 3,
        ..Default::default()
    }
}

/// The world with free flight and the one without, stepped together.
struct Pair {
    free: World,
    rapier: World,
}

impl Pair {
    fn new() -> Self {
        Self {
            free: World::new(config(true)),
            rapier: World::new(config(false)),
        }
    }

    /// Run `f` on both worlds.
    fn both<T>(&mut self, mut f: impl FnMut(&mut World) -> T) -> (T, T) {
        (f(&mut self.free), f(&mut self.rapier))
    }

    /// `steps` steps of each world from the runway under its own scripted pilot (take-off and
    /// climb, `MissionConfig::default()`), checked step by step as [`Pair::step`] does. Returns,
    /// per step, whether the free world flew free, and its height above ground after the step, m.
    fn take_off(&mut self, id: AircraftId, steps: usize) -> (Vec<bool>, Vec<Real>) {
        let mut pilots = (
            ScriptedFlight::new(MissionConfig::default()),
            ScriptedFlight::new(MissionConfig::default()),
        );
        let dt = self.free.dt();
        let (mut free, mut agl) = (Vec::new(), Vec::new());
        for k in 0..steps {
            let c = pilots.0.update(self.free.signals(id).unwrap(), dt);
            self.free.set_controls(id, c).unwrap();
            let c = pilots.1.update(self.rapier.signals(id).unwrap(), dt);
            self.rapier.set_controls(id, c).unwrap();
            free.push(self.step(k));
            agl.push(self.free.agl(id).unwrap());
        }
        (free, agl)
    }

    /// One step of each; panics at the first step whose digests differ. Returns whether the
    /// free world flew this step without rapier's pipeline.
    fn step(&mut self, k: usize) -> bool {
        let before = self.free.free_substeps();
        self.both(World::step);
        let (a, b) = (self.free.digest(), self.rapier.digest());
        assert_eq!(a, b, "step {k}: the free world differs from rapier's");
        assert_eq!(self.rapier.free_substeps(), 0);
        self.free.free_substeps() > before
    }
}

/// Take-off at full throttle under the scripted pilot, then 45 s of climb: on the runway and
/// just after lift-off rapier steps (the gear is on the ground, then the aircraft is near it);
/// once the trainer is well clear (its reach box more than 10 m from the ground's), every step is
/// free; the two worlds agree bit for bit all along. The free steps start once, and stay.
#[test]
fn a_take_off_and_climb_out_gives_rapiers_bits_and_flies_free_once_clear() {
    let trainer = presets::trainer();
    let g = gear_height(&trainer);
    let mut p = Pair::new();
    let (id, _) = p.both(|w| w.spawn(trainer.clone(), &Spawn::on_runway(g)));
    let (free, agl) = p.take_off(id, 60 * HZ);
    let first = free.iter().position(|f| *f).expect("never flew free");
    // On the ground and in the first metres of the climb, rapier; from then on, free.
    assert!(free[first..].iter().all(|f| *f), "free flight stopped");
    assert!(
        (10.0..40.0).contains(&agl[first]),
        "first free step at {} m AGL",
        agl[first]
    );
    assert!(first > 10 * HZ, "free after only {first} steps");
    assert_eq!(p.free.free_substeps(), (60 * HZ - first) as u64);
}

/// One flight across the boundary both ways: the take-off and 45 s of climb above, then the power
/// off and the stick centred, gliding back down to the runway until the wheels or the airframe
/// touch it (within 120 s): rapier on the runway, free in the climb and most of the glide, rapier
/// again near the ground, and the same bits in both worlds at every step.
#[test]
fn a_take_off_climb_glide_and_touchdown_cross_the_boundary_both_ways_with_rapiers_bits() {
    let trainer = presets::trainer();
    let g = gear_height(&trainer);
    let mut p = Pair::new();
    let (id, _) = p.both(|w| w.spawn(trainer.clone(), &Spawn::on_runway(g)));
    let (mut free, _) = p.take_off(id, 60 * HZ);
    let climbed = p.free.agl(id).unwrap();
    assert!(free[60 * HZ - 1], "not free at {climbed} m after the climb");
    p.both(|w| w.set_controls(id, ControlInputs::default()).unwrap());
    let mut down = None;
    for k in 60 * HZ..180 * HZ {
        free.push(p.step(k));
        if p.free.contacts(id).unwrap().airborne() {
            continue;
        }
        down = Some(k);
        break;
    }
    let down = down.unwrap_or_else(|| panic!("still at {} m", p.free.agl(id).unwrap()));
    let last_free = free.iter().rposition(|f| *f).unwrap();
    assert!(last_free > 60 * HZ, "the glide never flew free");
    assert!(
        down > last_free,
        "on the ground at step {down}, free at {last_free}"
    );
    assert_eq!(p.free.contacts(id).unwrap(), p.rapier.contacts(id).unwrap());
    println!(
        "climbed to {climbed:.0} m; rapier again {:.1} s before touching the runway",
        (down - last_free) as Real / HZ as Real
    );
}

/// The trainer trimmed on a 3° glide at 35 m/s from 60 m up (sinking 35·sin 3° = 1.83 m/s), with
/// the power cut 3 m above the runway, down to a touchdown on its wheels and 6 s of roll-out:
/// free from the second step (the first takes the new colliders into rapier's broad phase), then
/// rapier from about 5 m AGL down (the reach box 2 m from the ground's), the same bits in both worlds all the way.
#[test]
fn a_glide_down_to_touchdown_gives_rapiers_bits_and_leaves_free_flight_near_the_ground() {
    let trainer = presets::trainer();
    let mut p = Pair::new();
    let id: AircraftId = p
        .both(|w| {
            w.add_aircraft(
                trainer.clone(),
                AircraftPose::at(Vec3::new(0.0, 60.0, 0.0)),
                Vec3::zeros(),
            )
        })
        .0;
    let glide = trim::steady(
        &trainer,
        &TrimTarget {
            flight_path: (-3.0 as Real).to_radians(),
            ..TrimTarget::level(35.0, 60.0)
        },
    )
    .unwrap();
    p.both(|w| w.retrim(id, &glide).unwrap());
    let mut free = Vec::new();
    let mut k = 0;
    // About 31 s down the glide to 3 m.
    while p.free.agl(id).unwrap() > 3.0 || k == 0 {
        free.push((p.step(k), p.free.agl(id).unwrap()));
        k += 1;
        assert!(k < 60 * HZ, "still at {} m", p.free.agl(id).unwrap());
    }
    p.both(|w| w.flight_mut(id).unwrap().inputs.controls.throttle = 0.0);
    for _ in 0..6 * HZ {
        free.push((p.step(k), p.free.agl(id).unwrap()));
        k += 1;
    }
    let last_free = free.iter().rposition(|(f, _)| *f).expect("never flew free");
    // The first step after a spawn is rapier's: its broad phase has to take in the new
    // aircraft's colliders. Free from the second.
    assert!(!free[0].0, "free at the spawn");
    assert!(
        free[1..=last_free].iter().all(|(f, _)| *f),
        "not free at first"
    );
    let left_at = free[last_free].1;
    assert!(
        (3.0..20.0).contains(&left_at),
        "left free flight at {left_at} m"
    );
    let c = p.free.contacts(id).unwrap();
    let td = c.touchdown.expect("it touched down");
    assert!(!c.crashed(), "{c:?}");
    assert!((1.0..2.6).contains(&td.sink_rate_ms), "{td:?}");
    assert_eq!(c, p.rapier.contacts(id).unwrap());
}

/// A snapshot taken after 100 free steps, restored into a new world, continues as the original
/// does, bit for bit, for 200 more free steps, and both are still rapier's bits.
#[test]
fn a_snapshot_after_free_steps_restores_and_continues_bit_for_bit() {
    let mut p = Pair::new();
    let trainer = std::sync::Arc::new(presets::trainer());
    p.both(|w| {
        w.spawn_trimmed(trainer.clone(), Vec3::new(0.0, 800.0, 0.0), 0.0, 50.0)
            .unwrap()
    });
    // The first step after a spawn is rapier's (its broad phase takes in the new colliders).
    assert!(!p.step(0));
    for k in 1..100 {
        assert!(p.step(k), "step {k} not free at 800 m");
    }
    let snap = p.free.snapshot();
    let mut restored = World::new(config(true));
    restored.restore(&snap);
    for k in 100..300 {
        assert!(p.step(k));
        restored.step();
        assert_eq!(
            restored.digest(),
            p.free.digest(),
            "step {k} after the restore"
        );
    }
}

/// rapier's speed cap holds in free flight: with `normalized_max_linear_velocity` at 40 m/s
/// (rapier's default is 400), an aircraft trimmed at 50 m/s at 800 m ends every step at exactly
/// the cap or below, the same bits as rapier; a teleport to a height that is not a number is
/// the guards', and a force that is not a number is rapier's quarantine's, the same in both.
#[test]
fn the_speed_cap_and_a_nan_teleport_are_rapiers_in_free_flight() {
    let mut p = Pair::new();
    let trainer = std::sync::Arc::new(presets::trainer());
    let (id, _) = p.both(|w| {
        w.integration_parameters.normalized_max_linear_velocity = 40.0;
        w.spawn_trimmed(trainer.clone(), Vec3::new(0.0, 800.0, 0.0), 0.0, 50.0)
            .unwrap()
            .0
    });
    p.step(0);
    for k in 1..120 {
        assert!(p.step(k));
        let v = p.free.body(id).unwrap().linvel().length();
        assert!(
            v <= 40.0 * (1.0 + 1e-6),
            "step {k}: {v} m/s over the 40 m/s cap"
        );
    }
    // A teleport to a height that is not a number: the guards put the aircraft back before its
    // flight model's tick, in both worlds alike.
    let mut state = p.free.body_state(id).unwrap();
    state.position.y = Real::NAN;
    p.both(|w| w.set_body_state(id, &state).unwrap());
    p.step(120);
    assert!(p.free.body_state(id).unwrap().position.y.is_finite());
    // A force of the user's that is not a number reaches the integration: that step is rapier's
    // (its quarantine decides), the same in both worlds.
    let h = p.free.body_handle(id).unwrap();
    p.both(|w| w.bodies[h].add_force(Vector::new(0.0, Real::NAN, 0.0), true));
    assert!(!p.step(121), "a force that is not a number flew free");
    p.both(|w| w.bodies[h].reset_forces(true));
    for k in 122..240 {
        p.step(k);
    }
}

/// The golden-digest run of `tests/rapier_determinism.rs` (one trainer at 400 m in gusts and an
/// 8 m/s wind, one taking off at full throttle) with the aircraft colliders off while far: 10 000 steps, free
/// and not, the same digest at every step; the free world flies free once the second aircraft is
/// clear of the runway.
#[test]
fn two_aircraft_ten_thousand_steps_in_gusts_give_rapiers_bits() {
    let mut p = Pair::new();
    p.both(common::golden_scene);
    let mut free = 0;
    for k in 0..10_000 {
        free += usize::from(p.step(k));
    }
    assert!(free > 1000, "only {free} free steps");
}

/// With two world substeps a step, and a roll under way, the free world still gives rapier's
/// bits (and flies free in both substeps of every step after the first); a world that keeps its
/// aircraft colliders (`FarColliders::Keep`, the default) never flies free.
#[test]
fn two_substeps_give_rapiers_bits_and_kept_colliders_never_fly_free() {
    let two = |free_flight| {
        World::new(WorldConfig {
            substeps: 2,
            ..config(free_flight)
        })
    };
    let mut p = Pair {
        free: two(true),
        rapier: two(false),
    };
    let mut kept = World::default();
    let trainer = std::sync::Arc::new(presets::trainer());
    let (id, _) = p.both(|w| {
        w.spawn_trimmed(trainer.clone(), Vec3::new(0.0, 800.0, 0.0), 0.0, 50.0)
            .unwrap()
            .0
    });
    kept.spawn_trimmed(trainer.clone(), Vec3::new(0.0, 800.0, 0.0), 0.0, 50.0)
        .unwrap();
    p.both(|w| w.flight_mut(id).unwrap().inputs.controls.roll = 0.3);
    for k in 0..600 {
        p.step(k);
        kept.step();
    }
    // The first step's first substep takes the new colliders into rapier's broad phase.
    assert_eq!(p.free.free_substeps(), 2 * 600 - 1);
    assert_eq!(kept.free_substeps(), 0);
}
