use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use pfc_bevy::{FlightSignals, PfcPlugin, spawn_trimmed};
use pfc_core::math::Vec3;

fn main() {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, RapierPhysicsPlugin::<NoUserData>::default()))
        .add_plugins(PfcPlugin::default()) // the flight model, before each bevy_rapier step
        .insert_resource(TimestepMode::Fixed {
            dt: 1.0 / 120.0,
            substeps: 1,
        });
    // The trainer, 500 m up, heading 0 (along −Z), trimmed for level flight at 50 m/s.
    let trainer = pfc_rapier::presets::load("trainer").unwrap();
    let mut commands = app.world_mut().commands();
    let (plane, _trim) = spawn_trimmed(
        &mut commands,
        trainer,
        Vec3::new(0.0, 500.0, 0.0),
        0.0,
        50.0,
    )
    .unwrap();
    app.world_mut().flush();
    for _ in 0..600 {
        app.update(); // one frame, one physics step of 1/120 s
    }
    let s = &app.world().get::<FlightSignals>(plane).unwrap().0;
    println!(
        "after 5 s: {:.1} m, {:.1} km/h",
        s.altitude_m, s.airspeed_kmh
    );
    assert!((s.altitude_m - 500.0).abs() < 0.5 && (s.airspeed_kmh - 180.0).abs() < 0.5);
}
