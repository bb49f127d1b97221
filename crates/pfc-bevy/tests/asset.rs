//! Aircraft from `.aircraft.toml` assets through the plugin's `AssetLoader`: the trainer's file
//! flies exactly as the preset does; a broken file fails with the field's path.

mod common;

use std::path::PathBuf;

use bevy::asset::AssetPlugin;
use bevy::ecs::message::Messages;
use bevy::prelude::*;
use common::*;
use pfc_bevy::{AircraftFromAsset, AircraftLoadFailed};
use pfc_rapier::presets;

/// Most frames to wait for the asset server's IO task; loading a 3 kB file takes a few.
const MAX_LOAD_FRAMES: usize = 10_000;

/// A folder of asset files for test `name`, with `files` (name, text) written in it.
fn asset_dir(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("pfc-bevy-assets-{name}"));
    std::fs::create_dir_all(&dir).unwrap();
    for (file, text) in files {
        std::fs::write(dir.join(file), text).unwrap();
    }
    dir
}

/// A headless App like the others, with an `AssetPlugin` reading `dir`.
fn asset_app(dir: &std::path::Path) -> App {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins).add_plugins(AssetPlugin {
        file_path: dir.display().to_string(),
        ..Default::default()
    });
    app.add_plugins((
        bevy_rapier3d::prelude::RapierPhysicsPlugin::<bevy_rapier3d::prelude::NoUserData>::default(
        ),
        pfc_bevy::PfcPlugin::default(),
    ));
    app.insert_resource(bevy_rapier3d::prelude::TimestepMode::Fixed {
        dt: DT,
        substeps: 1,
    });
    add_ground(&mut app);
    app
}

/// Spawn an entity waiting for `file`, trimmed at [`START`].
fn wait_for(app: &mut App, file: &str) -> Entity {
    let def = presets::trainer();
    let (spawn, _) = pfc_bevy::trimmed_spawn(&def, START, 0.0, AIRSPEED_MS).unwrap();
    let handle = app.world().resource::<AssetServer>().load(file.to_string());
    app.world_mut()
        .spawn(AircraftFromAsset { handle, spawn })
        .id()
}

/// `trainer.aircraft.toml`, the preset's own text: once loaded it becomes an aircraft that flies
/// its first second exactly as the preset spawned directly does.
#[test]
fn an_aircraft_from_a_toml_asset_flies_as_the_preset() {
    let dir = asset_dir(
        "good",
        &[("trainer.aircraft.toml", presets::source("trainer").unwrap())],
    );
    let mut app = asset_app(&dir);
    let e = wait_for(&mut app, "trainer.aircraft.toml");
    let mut frames = 0;
    while !flying(&app, e) {
        assert!(frames < MAX_LOAD_FRAMES, "the asset did not load");
        app.update();
        frames += 1;
        std::thread::yield_now();
    }
    let mut preset = common::app(Sched::PostUpdate);
    let p = spawn_trimmed(&mut preset, "trainer", START, 0.0, 0.0);
    preset.update();
    assert_eq!(
        body(&mut app, e),
        body(&mut preset, p),
        "after the first step"
    );
    for _ in 0..120 {
        app.update();
        preset.update();
    }
    assert_eq!(body(&mut app, e), body(&mut preset, p));
    assert_eq!(signals(&app, e), signals(&preset, p));
}

/// The trainer with its first surface's chord set to −1: the load fails, the message names the
/// file and the field (`surfaces[0].chord`), and no aircraft is made.
#[test]
fn a_broken_toml_asset_names_the_field() {
    let text = presets::source("trainer").unwrap();
    assert!(text.contains("chord = 1.4727"));
    let broken = text.replacen("chord = 1.4727", "chord = -1.0", 1);
    let dir = asset_dir("broken", &[("broken.aircraft.toml", &broken)]);
    let mut app = asset_app(&dir);
    let e = wait_for(&mut app, "broken.aircraft.toml");
    let mut failures = Vec::new();
    let mut frames = 0;
    while failures.is_empty() {
        assert!(frames < MAX_LOAD_FRAMES, "no load failure reported");
        app.update();
        failures.extend(
            app.world_mut()
                .resource_mut::<Messages<AircraftLoadFailed>>()
                .drain(),
        );
        frames += 1;
        std::thread::yield_now();
    }
    assert_eq!(failures.len(), 1);
    let f = &failures[0];
    assert_eq!(f.entity, e);
    assert!(f.error.contains("broken.aircraft.toml"), "{}", f.error);
    assert!(f.error.contains("surfaces[0].chord"), "{}", f.error);
    assert!(f.error.contains("-1"), "{}", f.error);
    assert!(app.world().get::<pfc_bevy::Aircraft>(e).is_none());
    assert!(app.world().get::<AircraftFromAsset>(e).is_none());
}
