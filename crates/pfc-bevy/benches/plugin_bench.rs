//! The plugin against pfc-rapier's `World` at 256 aircraft: one physics step of 256 trimmed
//! trainers (a 16 × 16 grid 100 m apart, 500 m up, over the World's flat ground, `pfc_bevy::spawn_ground` in the App), per step.
//! `App::update` is the whole frame of a headless App (`MinimalPlugins`, bevy_rapier3d in
//! `PostUpdate` with `TimestepMode::Fixed`, `PfcPlugin`): bevy_rapier's sync and writeback
//! systems, the flight models, one rapier step. `World::step` is the flight models and one rapier
//! step. Numbers: docs/benchmarks.md (`make bench-bevy`).

use std::hint::black_box;

use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use criterion::{Criterion, criterion_group, criterion_main};
use pfc_core::math::{Real, Vec3};
use pfc_rapier::world::DEFAULT_DT;
use pfc_rapier::{World, presets};

const AIRCRAFT: usize = 256;
/// Steps flown before measuring, so that both run their steady state (broad phase built).
const WARM_STEPS: usize = 120;

fn position(i: usize) -> Vec3 {
    Vec3::new((i % 16) as Real * 100.0, 500.0, (i / 16) as Real * 100.0)
}

fn world() -> World {
    let mut w = World::default();
    for i in 0..AIRCRAFT {
        w.spawn_trimmed(presets::trainer(), position(i), 0.0, 50.0)
            .unwrap();
    }
    for _ in 0..WARM_STEPS {
        w.step();
    }
    w
}

fn app() -> App {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins).add_plugins((
        RapierPhysicsPlugin::<NoUserData>::default(),
        pfc_bevy::PfcPlugin::default(),
    ));
    app.insert_resource(TimestepMode::Fixed {
        dt: DEFAULT_DT,
        substeps: 1,
    });
    let trainer = std::sync::Arc::new(presets::trainer());
    let world = app.world_mut();
    let mut commands = world.commands();
    pfc_bevy::spawn_ground(&mut commands);
    for i in 0..AIRCRAFT {
        pfc_bevy::spawn_trimmed(&mut commands, trainer.clone(), position(i), 0.0, 50.0).unwrap();
    }
    world.flush();
    for _ in 0..WARM_STEPS {
        app.update();
    }
    app
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("256 aircraft, one step");
    let mut w = world();
    g.bench_function("World::step", |b| b.iter(|| black_box(&mut w).step()));
    let mut a = app();
    g.bench_function("PfcPlugin App::update", |b| {
        b.iter(|| black_box(&mut a).update())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
