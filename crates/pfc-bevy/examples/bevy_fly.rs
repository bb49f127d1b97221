//! bevy_fly: the trainer on a runway, flown with the keyboard or a gamepad.
//!
//! `cargo +nightly run --example bevy_fly --features render --release --ignore-rust-version`
//! (in crates/pfc-bevy); add the `gamepad` feature for gamepads (it needs the system's libudev,
//! Debian's `libudev-dev`). Another aircraft: `-- --aircraft path/to/plane.aircraft.toml` or a
//! preset name (`glider`, `twin`). `-- --screenshot docs/bevy.png --seconds 4` saves one frame
//! after 4 s of flight and exits (`make bevy-screenshot`).
//!
//! The keys go through `pfc_bevy::keys` (the headless circuit test flies through it too):
//!
//! | input | keyboard | gamepad |
//! |---|---|---|
//! | pitch (nose up / down) | ↓ / ↑ | left stick Y |
//! | roll | ← / → | left stick X |
//! | yaw | A / D | right stick X |
//! | throttle | W / S (hold) | right / left trigger (hold) |
//! | flaps (step down / up) | F / R | north / west |
//! | brakes | B (hold) | south (hold) |
//! | wind on / off (5 m/s from the west) | G | east |
//! | debug lines on / off | F3 | select |
//!
//! The mesh is the aircraft's own panels (every surface's corners, from the definition) and its
//! colliders, so any TOML renders. Physics: bevy_rapier in `FixedUpdate` at 120 Hz, the flight
//! model before each step (`PfcPlugin::in_fixed_schedule`).

use std::sync::Arc;
use std::time::Duration;

use bevy::asset::RenderAssetUsages;
use bevy::input::gamepad::{Gamepad, GamepadAxis, GamepadButton};
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use bevy::render::view::Tonemapping;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy_rapier3d::prelude::*;
use pfc_bevy::keys::Keys;
use pfc_bevy::{
    Aircraft, DebugDraw, FlightControls, FlightSignals, PfcDebugPlugin, PfcPlugin, Weather,
    spawn_aircraft, spawn_ground,
};
use pfc_core::aircraft::{Aircraft as Definition, ColliderKind};
use pfc_core::wind::ConstantWind;
use pfc_rapier::world::{DEFAULT_DT, RUNWAY_LENGTH_M, RUNWAY_WIDTH_M, Spawn, gear_height};

/// The wind of the wind toggle: 5 m/s from the west (toward +X), m/s.
const WIND_MS: f32 = 5.0;
/// The chase camera: this far behind and above the aircraft, m.
const CHASE_BACK_M: f32 = 22.0;
const CHASE_UP_M: f32 = 6.0;
/// How quickly the camera follows, 1/s (an exponential approach).
const CHASE_STIFFNESS_PER_S: f32 = 4.0;

#[derive(Resource)]
struct Options {
    definition: Arc<Definition>,
    screenshot: Option<(String, f32)>,
}

#[derive(Component)]
struct Hud;

#[derive(Component)]
struct ChaseCamera;

#[derive(Resource, Default)]
struct WindOn(bool);

fn main() {
    let options = parse_args();
    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title: "pfc: bevy_fly".into(),
            resolution: (1280, 720).into(),
            ..default()
        }),
        ..default()
    }))
    .add_plugins((
        RapierPhysicsPlugin::<NoUserData>::default().in_fixed_schedule(),
        PfcPlugin::in_fixed_schedule(),
        PfcDebugPlugin,
    ))
    .insert_resource(Time::<Fixed>::from_duration(Duration::from_secs_f32(
        DEFAULT_DT,
    )))
    .insert_resource(TimestepMode::Fixed {
        dt: DEFAULT_DT,
        substeps: 1,
    })
    .insert_resource(ClearColor(Color::srgb(0.55, 0.72, 0.92)))
    .insert_resource(DebugDraw(false))
    .init_resource::<WindOn>()
    .insert_resource(options)
    .add_systems(Startup, setup)
    .add_systems(Update, (controls, toggles, chase_camera, hud, screenshot));
    app.run();
}

/// `--aircraft NAME|FILE`, `--screenshot PATH`, `--seconds S`.
fn parse_args() -> Options {
    let mut args = std::env::args().skip(1);
    let (mut aircraft, mut shot, mut seconds) = ("trainer".to_string(), None, 4.0);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| panic!("{a} needs a value"));
        match a.as_str() {
            "--aircraft" => aircraft = value(),
            "--screenshot" => shot = Some(value()),
            "--seconds" => seconds = value().parse().expect("--seconds: a number of seconds"),
            other => panic!("unknown argument {other}; see the example's docs"),
        }
    }
    let definition = if aircraft.ends_with(".toml") {
        pfc_rapier::presets::load_file(&aircraft)
    } else {
        pfc_rapier::presets::load(&aircraft)
    }
    .unwrap_or_else(|e| {
        eprintln!("bevy_fly: {e}");
        std::process::exit(2)
    });
    Options {
        definition: Arc::new(definition),
        screenshot: shot.map(|p| (p, seconds)),
    }
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    options: Res<Options>,
) {
    // The ground: the World's slab (top at y = 0), and the runway drawn on it from the threshold
    // at the origin toward −Z.
    spawn_ground(&mut commands);
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(8_000.0, 8_000.0))),
        MeshMaterial3d(materials.add(Color::srgb(0.32, 0.52, 0.25))),
    ));
    commands.spawn((
        Mesh3d(meshes.add(Cuboid::new(RUNWAY_WIDTH_M, 0.02, RUNWAY_LENGTH_M))),
        MeshMaterial3d(materials.add(Color::srgb(0.25, 0.25, 0.27))),
        Transform::from_xyz(0.0, 0.01, -RUNWAY_LENGTH_M / 2.0),
    ));
    for k in 0..20 {
        commands.spawn((
            Mesh3d(meshes.add(Cuboid::new(1.0, 0.03, 30.0))),
            MeshMaterial3d(materials.add(Color::srgb(0.9, 0.9, 0.9))),
            Transform::from_xyz(0.0, 0.02, -50.0 - k as f32 * 100.0),
        ));
    }
    commands.spawn((
        DirectionalLight {
            illuminance: 8_000.0,
            ..default()
        },
        Transform::from_xyz(300.0, 800.0, 200.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.insert_resource(GlobalAmbientLight {
        brightness: 600.0,
        ..default()
    });
    // The aircraft, at rest on its gear at the threshold, and its mesh as a child.
    let def = options.definition.clone();
    let spawn = Spawn::on_runway(gear_height(&def));
    let plane = spawn_aircraft(&mut commands, def.clone(), &spawn);
    // Visible, so that its mesh children are drawn.
    commands.entity(plane).insert(Visibility::default());
    let skin = materials.add(StandardMaterial {
        base_color: Color::srgb(0.95, 0.95, 0.98),
        double_sided: true,
        cull_mode: None,
        ..default()
    });
    let trim = materials.add(Color::srgb(0.8, 0.15, 0.1));
    commands.spawn((
        Mesh3d(meshes.add(panel_mesh(&def))),
        MeshMaterial3d(skin),
        Transform::default(),
        ChildOf(plane),
    ));
    for c in &def.def().colliders {
        let mesh = match c.kind {
            ColliderKind::Cuboid => {
                let [x, y, z] = c.half_extents;
                meshes.add(Cuboid::new(2.0 * x, 2.0 * y, 2.0 * z))
            }
            ColliderKind::Ball => meshes.add(Sphere::new(c.radius)),
            ColliderKind::Capsule => meshes.add(Capsule3d::new(c.radius, 2.0 * c.half_height)),
        };
        let [x, y, z] = c.position;
        let mut t = Transform::from_xyz(x, y, z);
        if c.kind == ColliderKind::Capsule {
            // Bevy's capsule runs along Y, rapier's capsule_z along Z.
            t.rotation = Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
        }
        commands.spawn((
            Mesh3d(mesh),
            MeshMaterial3d(trim.clone()),
            t,
            ChildOf(plane),
        ));
    }
    commands.spawn((
        Camera3d::default(),
        Tonemapping::Reinhard,
        ChaseCamera,
        Transform::from_xyz(-12.0, 5.0, 18.0).looking_at(Vec3::new(0.0, 1.0, 0.0), Vec3::Y),
    ));
    commands.spawn((
        Text::new(""),
        TextFont {
            font_size: FontSize::Px(18.0),
            ..default()
        },
        TextColor(Color::BLACK),
        Node {
            position_type: PositionType::Absolute,
            top: Val::Px(10.0),
            left: Val::Px(10.0),
            ..default()
        },
        Hud,
    ));
}

/// Both faces of every panel: a quad from its centre ± half chord ± half span (body frame).
fn panel_mesh(def: &Definition) -> Mesh {
    let (mut positions, mut normals, mut indices) = (Vec::new(), Vec::new(), Vec::new());
    for p in def.panels() {
        let (c, hc, hs) = (p.position, p.half_chord, p.half_span);
        let corners = [c + hc + hs, c + hc - hs, c - hc - hs, c - hc + hs];
        let n = hc.cross(&hs).try_normalize(1e-9).unwrap_or_default();
        for side in [1.0_f32, -1.0] {
            let base = positions.len() as u32;
            for k in corners {
                positions.push([k.x, k.y, k.z]);
                normals.push([n.x * side, n.y * side, n.z * side]);
            }
            let quad = if side > 0.0 {
                [0, 1, 2, 0, 2, 3]
            } else {
                [0, 2, 1, 0, 3, 2]
            };
            indices.extend(quad.map(|i| base + i));
        }
    }
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
    .with_inserted_indices(Indices::U32(indices))
}

/// Keyboard and gamepad into the aircraft's FlightControls: the keys through `pfc_bevy::keys`
/// (what the headless circuit test presses too), a gamepad's sticks over them.
fn controls(
    keys: Res<ButtonInput<KeyCode>>,
    gamepads: Query<&Gamepad>,
    time: Res<Time>,
    mut planes: Query<&mut FlightControls, With<Aircraft>>,
) {
    let held = Keys {
        nose_up: keys.pressed(KeyCode::ArrowDown),
        nose_down: keys.pressed(KeyCode::ArrowUp),
        roll_left: keys.pressed(KeyCode::ArrowLeft),
        roll_right: keys.pressed(KeyCode::ArrowRight),
        yaw_left: keys.pressed(KeyCode::KeyA),
        yaw_right: keys.pressed(KeyCode::KeyD),
        throttle_up: keys.pressed(KeyCode::KeyW),
        throttle_down: keys.pressed(KeyCode::KeyS),
        flaps_down: keys.just_pressed(KeyCode::KeyF),
        flaps_up: keys.just_pressed(KeyCode::KeyR),
        brakes: keys.pressed(KeyCode::KeyB),
    };
    let mut input = held.input();
    for g in &gamepads {
        let stick = g.left_stick();
        if stick.length() > 0.1 {
            input.pitch = -stick.y;
            input.roll = stick.x;
        }
        let yaw = g.get(GamepadAxis::RightStickX).unwrap_or(0.0);
        if yaw.abs() > 0.1 {
            input.yaw = yaw;
        }
        input.throttle_rate += g.get(GamepadButton::RightTrigger2).unwrap_or(0.0)
            - g.get(GamepadButton::LeftTrigger2).unwrap_or(0.0);
        if g.pressed(GamepadButton::South) {
            input.brake = 1.0;
        }
        input.flap_steps += g.just_pressed(GamepadButton::North) as i32
            - g.just_pressed(GamepadButton::West) as i32;
    }
    for mut c in &mut planes {
        input.apply(time.delta_secs(), &mut c.0.controls);
    }
}

/// G (or the gamepad's east button): wind on and off. The debug lines toggle on F3 in
/// PfcDebugPlugin; the gamepad's select button toggles them here.
fn toggles(
    keys: Res<ButtonInput<KeyCode>>,
    gamepads: Query<&Gamepad>,
    mut wind: ResMut<WindOn>,
    mut weather: ResMut<Weather>,
    mut debug: ResMut<DebugDraw>,
) {
    let pad = |b: GamepadButton| gamepads.iter().any(|g| g.just_pressed(b));
    if keys.just_pressed(KeyCode::KeyG) || pad(GamepadButton::East) {
        wind.0 = !wind.0;
        let v = if wind.0 { WIND_MS } else { 0.0 };
        *weather = Weather::new(ConstantWind(pfc_core::math::Vec3::new(v, 0.0, 0.0)));
    }
    if pad(GamepadButton::Select) {
        debug.0 = !debug.0;
    }
}

/// Behind and above the aircraft, looking at it, following smoothly.
fn chase_camera(
    time: Res<Time>,
    planes: Query<&Transform, (With<Aircraft>, Without<ChaseCamera>)>,
    mut cameras: Query<&mut Transform, With<ChaseCamera>>,
) {
    let (Ok(plane), Ok(mut cam)) = (planes.single(), cameras.single_mut()) else {
        return;
    };
    let forward = plane.rotation * Vec3::NEG_Z;
    let level = Vec3::new(forward.x, 0.0, forward.z).normalize_or(Vec3::NEG_Z);
    let goal = plane.translation - level * CHASE_BACK_M + Vec3::Y * CHASE_UP_M;
    let k = 1.0 - (-CHASE_STIFFNESS_PER_S * time.delta_secs()).exp();
    cam.translation = cam.translation.lerp(goal, k);
    cam.look_at(plane.translation + Vec3::Y, Vec3::Y);
}

fn hud(
    planes: Query<(&FlightSignals, &FlightControls)>,
    wind: Res<WindOn>,
    mut text: Query<&mut Text, With<Hud>>,
) {
    let (Ok((s, c)), Ok(mut text)) = (planes.single(), text.single_mut()) else {
        return;
    };
    let s = &s.0;
    let c = &c.0.controls;
    text.0 = format!(
        "airspeed {:5.0} km/h\naltitude {:5.0} m (AGL {:.0} m)\nheading  {:5.0} deg\nRPM      {:5.0} %\nthrottle {:5.0} %\nflaps    {:5.0} %\nwind {} (G)   debug lines (F3)",
        s.airspeed_kmh,
        s.altitude_m,
        s.altitude_agl_m,
        s.heading_deg,
        s.rpm * 100.0,
        c.throttle * 100.0,
        c.flaps * 100.0,
        if wind.0 {
            "5 m/s from the west"
        } else {
            "calm"
        },
    );
}

/// `--screenshot PATH --seconds S`: at S s, full throttle from the start to have something to
/// show, then the frame saved to PATH, then exit.
fn screenshot(
    mut commands: Commands,
    options: Res<Options>,
    time: Res<Time>,
    mut planes: Query<&mut FlightControls>,
    mut state: Local<u32>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some((path, seconds)) = &options.screenshot else {
        return;
    };
    for mut c in &mut planes {
        c.0.controls.throttle = 1.0;
    }
    let t = time.elapsed_secs();
    if *state == 0 && t >= *seconds {
        commands
            .spawn(Screenshot::primary_window())
            .observe(save_to_disk(path.clone()));
        *state = 1;
    } else if *state > 0 {
        *state += 1;
        // A few frames for the capture to reach the disk.
        if *state > 30 {
            exit.write(AppExit::Success);
        }
    }
}
