//! The plugin flies as pfc-rapier's `World` flies: the trainer trimmed for a minute, in both
//! schedules; control signs; signals; despawn and respawn mid-flight; 256 aircraft in one App.

mod common;

use common::*;
use pfc_core::math::{Real, Vec3};
use pfc_rapier::world::MAX_AGL_M;

/// The trainer trimmed at 50 m/s at 500 m flies level for 60 s in the App and in the World at the
/// same dt; every second, altitude, airspeed, pitch, bank and heading agree within 1 %
/// (bank and heading, near 0, within 0.01°), and the flight stays level (within 0.5 m of 500 m
/// and 0.5 km/h of 180 km/h), so the comparison is of a real level flight.
#[test]
fn trimmed_trainer_flies_level_for_a_minute_as_the_world_does() {
    let (mut w, id, seed) = reference("trainer");
    let mut app = app(Sched::PostUpdate);
    let e = spawn_trimmed(&mut app, "trainer", START, 0.0, seed);
    let steps_per_s = (1.0 / DT).round() as usize;
    let mut worst: [Real; 5] = [0.0; 5];
    for second in 1..=60 {
        for _ in 0..steps_per_s {
            w.step();
            app.update();
        }
        let (b, r) = (signals(&app, e), w.signals(id).unwrap().clone());
        let d = [
            rel(b.altitude_m, r.altitude_m),
            rel(b.airspeed_kmh, r.airspeed_kmh),
            rel(b.pitch_deg, r.pitch_deg),
            (b.bank_deg - r.bank_deg).abs(),
            heading_gap_deg(b.heading_deg, r.heading_deg),
        ];
        for (k, x) in d.iter().enumerate() {
            worst[k] = worst[k].max(*x);
        }
        assert!(
            d[0] < 0.01 && d[1] < 0.01 && d[2] < 0.01,
            "t = {second} s: {b:?} vs {r:?}"
        );
        assert!(d[3] < 0.01 && d[4] < 0.01, "t = {second} s: {b:?} vs {r:?}");
        assert!(
            (b.altitude_m - 500.0).abs() < 0.5,
            "t = {second} s: {}",
            b.altitude_m
        );
        assert!(
            (b.airspeed_kmh - 180.0).abs() < 0.5,
            "t = {second} s: {}",
            b.airspeed_kmh
        );
    }
    println!(
        "worst: altitude {:e}, airspeed {:e}, pitch {:e} (relative), bank {:e}°, heading {:e}°",
        worst[0], worst[1], worst[2], worst[3], worst[4]
    );
    // The AGL ray through bevy_rapier's query pipeline sees the ground as the World's does.
    let (b, r) = (signals(&app, e), w.signals(id).unwrap().clone());
    assert!(
        rel(b.altitude_agl_m, r.altitude_agl_m) < 0.01,
        "{} vs {}",
        b.altitude_agl_m,
        r.altitude_agl_m
    );
    assert!(b.altitude_agl_m < MAX_AGL_M);
}

/// The angle between two headings, degrees: 359.99997° and 0° are 0.00003° apart, not 360°.
fn heading_gap_deg(a: Real, b: Real) -> Real {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// The same flight in `FixedUpdate` (a fixed tick of dt, a manual clock of dt a frame) and in
/// `PostUpdate` (`TimestepMode::Fixed`): the same rapier steps with the same flight model
/// before each, so the same bits, for 600 steps (5 s). (`FixedUpdate` runs no tick in the first
/// frame, whose clock has not advanced, so it is one frame behind.)
#[test]
fn fixed_and_frame_schedules_fly_the_same_bits() {
    let mut post = app(Sched::PostUpdate);
    let mut fixed = app(Sched::Fixed);
    let a = spawn_trimmed(&mut post, "trainer", START, 30.0, 0.0);
    let b = spawn_trimmed(&mut fixed, "trainer", START, 30.0, 0.0);
    for app in [&mut post, &mut fixed] {
        while app.world().resource::<pfc_bevy::FlightClock>().steps < 600 {
            app.update();
        }
    }
    assert_eq!(body(&mut post, a), body(&mut fixed, b));
    assert_eq!(signals(&post, a), signals(&fixed, b));
    // 5 s at 50 m/s toward heading 30°: 250 m along (sin 30°, 0, −cos 30°), within 1 m.
    let (p, _, _) = body(&mut post, a);
    let expect = Vec3::new(125.0, 500.0, -216.5);
    assert!((p - expect).norm() < 1.0, "{p:?}");
}

/// `TimestepMode::Variable` with frames of dt (a manual clock): the step is the frame's time,
/// the same dt to within its rounding to whole nanoseconds (8 333 333 ns for 1/120 s), so 600
/// steps fly the same track as `TimestepMode::Fixed` to 10⁻⁵ of the 250 m flown.
#[test]
fn variable_timestep_flies_as_fixed() {
    let mut fixed = app(Sched::PostUpdate);
    let mut variable = app(Sched::Variable);
    let a = spawn_trimmed(&mut fixed, "trainer", START, 0.0, 0.0);
    let b = spawn_trimmed(&mut variable, "trainer", START, 0.0, 0.0);
    for app in [&mut fixed, &mut variable] {
        while app.world().resource::<pfc_bevy::FlightClock>().steps < 600 {
            app.update();
        }
    }
    let ((p, v, _), (q, u, _)) = (body(&mut fixed, a), body(&mut variable, b));
    assert!((p - q).norm() < 2.5e-3, "{p:?} vs {q:?}");
    assert!((v - u).norm() < 1e-3, "{v:?} vs {u:?}");
    let t = variable.world().resource::<pfc_bevy::FlightClock>().time_s;
    assert!((t - 5.0).abs() < 1e-4, "{t}");
}

/// Control signs, each held 1 s from the trim at 500 m in the App and the World side by side:
/// pitch +0.3 raises the nose, roll +0.3 banks right (positive bank), yaw +0.3 turns the nose
/// right (heading grows), throttle 1 speeds the propeller up; each within 1 % of the World's
/// change.
#[test]
fn controls_move_the_aircraft_the_right_way() {
    type Set = fn(&mut pfc_core::controls::ControlInputs);
    type Read = fn(&pfc_core::signals::Signals) -> Real;
    let cases: [(&str, Set, Read); 4] = [
        ("pitch up → nose up", |c| c.pitch = 0.3, |s| s.pitch_deg),
        ("roll right → right bank", |c| c.roll = 0.3, |s| s.bank_deg),
        (
            "yaw right → heading grows",
            |c| c.yaw = 0.3,
            |s| {
                // Heading near 0 wraps to 359.x when the nose goes left: unwrap to (−180, 180].
                if s.heading_deg > 180.0 {
                    s.heading_deg - 360.0
                } else {
                    s.heading_deg
                }
            },
        ),
        ("throttle up → RPM up", |c| c.throttle = 1.0, |s| s.rpm),
    ];
    for (what, set, read) in cases {
        let (mut w, id, seed) = reference("trainer");
        let mut app = app(Sched::PostUpdate);
        let e = spawn_trimmed(&mut app, "trainer", START, 0.0, seed);
        w.step();
        app.update();
        let (b0, r0) = (read(&signals(&app, e)), read(w.signals(id).unwrap()));
        set_controls(&mut app, e, set);
        let mut c = w.inputs(id).unwrap().controls;
        set(&mut c);
        w.set_controls(id, c).unwrap();
        for _ in 0..120 {
            w.step();
            app.update();
        }
        let (db, dr) = (
            read(&signals(&app, e)) - b0,
            read(w.signals(id).unwrap()) - r0,
        );
        assert!(db > 0.0, "{what}: changed by {db}");
        assert!(
            rel(db, dr) < 0.01,
            "{what}: {db} in the App, {dr} in the World"
        );
        println!("{what}: {db} (World {dr})");
    }
}

/// FlightSignals is written at every physics step: the altitude follows the body's own height,
/// step by step (the signal is the body origin's y), the airspeed reads the trim's 180 km/h, and
/// the component equals the flight model's own signals.
#[test]
fn signals_are_updated_every_step() {
    let mut app = app(Sched::PostUpdate);
    let e = spawn_trimmed(&mut app, "trainer", START, 0.0, 0.0);
    // Pitch up so that the altitude changes every step.
    set_controls(&mut app, e, |c| c.pitch = 0.5);
    app.update(); // the first step (before it, bevy_rapier has no context yet)
    let mut last = Real::NAN;
    for k in 1..240 {
        let (before, _, _) = body(&mut app, e);
        app.update();
        let s = signals(&app, e);
        // The signals of a step are read at its start, before rapier moves the body.
        assert_eq!(s.altitude_m, before.y, "step {k}");
        assert_ne!(s.altitude_m, last, "step {k}");
        last = s.altitude_m;
        let a = app.world().get::<pfc_bevy::Aircraft>(e).unwrap();
        assert_eq!(&s, a.flight().unwrap().signals());
    }
    let clock = app.world().resource::<pfc_bevy::FlightClock>();
    assert_eq!(clock.steps, 240);
    assert!((clock.time_s - 2.0).abs() < 1e-5, "{}", clock.time_s);
}

/// Two trainers 200 m apart; after 1 s the first is despawned, its rigid body leaves
/// bevy_rapier's set, and the second flies on exactly as it flies alone (aircraft never touch);
/// a new trainer spawned at 2 s flies its first second exactly as a trainer in a fresh App does.
#[test]
fn despawn_and_respawn_mid_flight() {
    let second = Vec3::new(200.0, 500.0, 0.0);
    let mut alone = app(Sched::PostUpdate);
    let solo = spawn_trimmed(&mut alone, "trainer", second, 0.0, 0.0);
    let mut app = app(Sched::PostUpdate);
    let a = spawn_trimmed(&mut app, "trainer", START, 0.0, 0.0);
    let b = spawn_trimmed(&mut app, "trainer", second, 0.0, 0.0);
    for _ in 0..120 {
        app.update();
        alone.update();
    }
    assert_eq!(body_count(&mut app), 2);
    app.world_mut().entity_mut(a).despawn();
    for _ in 0..120 {
        app.update();
        alone.update();
    }
    assert_eq!(body_count(&mut app), 1);
    assert_eq!(body(&mut app, b), body(&mut alone, solo));
    // A new one where the first started, beside the one still flying.
    let c = spawn_trimmed(&mut app, "trainer", START, 0.0, 0.0);
    let mut fresh = common::app(Sched::PostUpdate);
    let f = spawn_trimmed(&mut fresh, "trainer", START, 0.0, 0.0);
    for _ in 0..120 {
        app.update();
        fresh.update();
        alone.update();
    }
    assert_eq!(body_count(&mut app), 2);
    assert!(flying(&app, c));
    assert_eq!(body(&mut app, c), body(&mut fresh, f));
    assert_eq!(signals(&app, c), signals(&fresh, f));
    assert_eq!(body(&mut app, b), body(&mut alone, solo));
}

/// 256 trainers in one App, a 16 × 16 grid 100 m apart, trimmed at 500 m, for 10 s: every one
/// flies level (within 0.5 m of 500 m, 0.5 km/h of 180 km/h) and has its own signals.
#[test]
fn two_hundred_fifty_six_aircraft_in_one_app() {
    let mut app = app(Sched::PostUpdate);
    let entities: Vec<_> = (0..256)
        .map(|i| {
            let p = Vec3::new((i % 16) as Real * 100.0, 500.0, (i / 16) as Real * 100.0);
            spawn_trimmed(&mut app, "trainer", p, 0.0, 0.0)
        })
        .collect();
    for _ in 0..1200 {
        app.update();
    }
    assert_eq!(body_count(&mut app), 256);
    for (i, e) in entities.iter().enumerate() {
        let s = signals(&app, *e);
        assert!(
            (s.altitude_m - 500.0).abs() < 0.5,
            "aircraft {i}: {}",
            s.altitude_m
        );
        assert!(
            (s.airspeed_kmh - 180.0).abs() < 0.5,
            "aircraft {i}: {}",
            s.airspeed_kmh
        );
        let (p, _, _) = body(&mut app, *e);
        assert!(
            (p.x - (i % 16) as Real * 100.0).abs() < 0.5,
            "aircraft {i}: {p:?}"
        );
    }
}

/// A 5 m/s westerly as the `Weather` resource and as the World's weather, on the same start
/// (trimmed against calm air, so the wind arrives as a crosswind gust): the App's track matches
/// the World's within 1 % after 5 s, and differs from the calm flight's by more than 1 m.
#[test]
fn the_weather_resource_blows_the_aircraft_as_the_worlds_weather() {
    use pfc_core::wind::ConstantWind;
    let wind = Vec3::new(5.0, 0.0, 0.0);
    let def = pfc_rapier::presets::trainer();
    let (spawn, _) = pfc_bevy::trimmed_spawn(&def, START, 0.0, AIRSPEED_MS).unwrap();
    let fly = |wind: Vec3| {
        let mut w = pfc_rapier::World::default();
        let id = w.spawn(def.clone(), &spawn.gust_seed(0.0));
        w.set_weather(Box::new(ConstantWind(wind)));
        let mut app = app(Sched::PostUpdate);
        app.insert_resource(pfc_bevy::Weather::new(ConstantWind(wind)));
        let e = spawn_trimmed(&mut app, "trainer", START, 0.0, 0.0);
        for _ in 0..600 {
            w.step();
            app.update();
        }
        (body(&mut app, e).0, w.body_state(id).unwrap().position)
    };
    let (p, r) = fly(wind);
    let (calm, _) = fly(Vec3::zeros());
    assert!((p - calm).norm() > 1.0, "{p:?} vs calm {calm:?}");
    assert!((p - r).norm() < 0.01 * (r - START).norm(), "{p:?} vs {r:?}");
    println!("wind: App {p:?}, World {r:?}, calm {calm:?}");
}

/// A preset by name, an unknown name (the error lists the valid ones), and an `AircraftDef`
/// with a broken field (the error names it, and nothing is spawned).
#[test]
fn presets_and_definitions_by_name_and_with_errors() {
    let mut app = app(Sched::PostUpdate);
    let spawn = pfc_rapier::Spawn::new(pfc_rapier::AircraftPose::at(START));
    let world = app.world_mut();
    let mut commands = world.commands();
    let glider = pfc_bevy::spawn_preset(&mut commands, "glider", &spawn).unwrap();
    let unknown = pfc_bevy::spawn_preset(&mut commands, "zeppelin", &spawn).unwrap_err();
    let mut def = pfc_rapier::presets::load_def("trainer").unwrap();
    def.surfaces[0].chord = -1.0;
    let broken = pfc_bevy::spawn_definition(&mut commands, &def, &spawn).unwrap_err();
    world.flush();
    assert!(
        unknown.to_string().contains("trainer, glider, twin"),
        "{unknown}"
    );
    assert!(broken.to_string().contains("surfaces[0].chord"), "{broken}");
    app.update();
    assert!(flying(&app, glider));
    assert_eq!(body_count(&mut app), 1);
}

/// Aircraft spawned without a gust seed get the seeds pfc_rapier::World gives its first slots
/// (`default_gust_seed(0, n)` for the n-th, bit for bit, three different phases), in spawn order;
/// a spawn's own seed is kept and takes no default.
#[test]
fn default_gust_seeds_differ_per_aircraft_as_the_worlds() {
    let mut w = pfc_rapier::World::default();
    let mut app = app(Sched::PostUpdate);
    let trainer = std::sync::Arc::new(pfc_rapier::presets::trainer());
    let (mut world_seeds, mut entities) = (Vec::new(), Vec::new());
    for k in 0..3 {
        let at = Vec3::new(k as Real * 100.0, 500.0, 0.0);
        let (id, _) = w
            .spawn_trimmed(trainer.clone(), at, 0.0, AIRSPEED_MS)
            .unwrap();
        world_seeds.push(w.flight(id).unwrap().state().wind.gust_seed);
        let world = app.world_mut();
        let mut commands = world.commands();
        let (e, _) =
            pfc_bevy::spawn_trimmed(&mut commands, trainer.clone(), at, 0.0, AIRSPEED_MS).unwrap();
        world.flush();
        entities.push(e);
    }
    let own = spawn_trimmed(&mut app, "trainer", Vec3::new(0.0, 600.0, 0.0), 0.0, 1.5);
    app.update();
    let seed = |e| {
        let a = app.world().get::<pfc_bevy::Aircraft>(e).unwrap();
        a.flight().unwrap().state().wind.gust_seed
    };
    let seeds: Vec<Real> = entities.iter().map(|e| seed(*e)).collect();
    let expected: Vec<Real> = (0..3)
        .map(|n| pfc_rapier::world::default_gust_seed(0, n))
        .collect();
    assert_eq!(seeds, expected);
    assert_eq!(seeds, world_seeds);
    assert!(seeds[0] != seeds[1] && seeds[1] != seeds[2] && seeds[0] != seeds[2]);
    assert_eq!(seed(own), 1.5);
    assert_eq!(
        app.world().resource::<pfc_bevy::GustSeeds>().handed_out(),
        3
    );
}

/// A second rapier context (bevy_rapier's multiple contexts): an aircraft linked to it flies
/// there, over that context's own ground, bit for bit as the same aircraft flies alone in the
/// default context of another App, while a twin in the default context beside it flies the
/// same; each context holds its one aircraft body.
#[test]
fn an_aircraft_in_a_second_context_flies_as_in_the_default_one() {
    use bevy_rapier3d::plugin::context::{
        RapierContextEntityLink, RapierContextSimulation, RapierRigidBodySet,
    };
    let mut alone = app(Sched::PostUpdate);
    let a = spawn_trimmed(&mut alone, "trainer", START, 0.0, 0.0);
    let mut two = app(Sched::PostUpdate);
    let second = two
        .world_mut()
        .spawn(RapierContextSimulation::default())
        .id();
    let ground = {
        let world = two.world_mut();
        let g = pfc_bevy::spawn_ground(&mut world.commands());
        world.flush();
        g
    };
    two.world_mut()
        .entity_mut(ground)
        .insert(RapierContextEntityLink(second));
    let first = spawn_trimmed(&mut two, "trainer", START, 0.0, 0.0);
    let linked = spawn_trimmed(&mut two, "trainer", START, 0.0, 0.0);
    two.world_mut()
        .entity_mut(linked)
        .insert(RapierContextEntityLink(second));
    for _ in 0..1200 {
        alone.update();
        two.update();
    }
    let reference = signals(&alone, a);
    assert!(reference.altitude_m > 490.0 && reference.airspeed_kmh > 170.0);
    assert_eq!(signals(&two, linked), reference);
    assert_eq!(signals(&two, first), reference);
    let world = two.world_mut();
    let mut sets = world.query::<(bevy::prelude::Entity, &RapierRigidBodySet)>();
    let mut counts: Vec<(bool, usize)> = sets
        .iter(world)
        .map(|(e, s)| (e == second, s.bodies.len()))
        .collect();
    counts.sort();
    assert_eq!(counts, [(false, 1), (true, 1)]);
}
