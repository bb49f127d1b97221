//! # pfc-bevy: pfc's flight model as a Bevy plugin on bevy_rapier3d
//!
//! [`PfcPlugin`] flies every aircraft entity with pfc's force-based fixed-wing model
//! (`pfc_rapier::FlightBody`) inside bevy_rapier's own physics: its rigid-body set, its
//! entity↔handle map, its query pipeline for the AGL rays. There is no second physics world.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy_rapier3d::prelude::*;
//! use pfc_bevy::{PfcPlugin, spawn_trimmed};
//! use pfc_core::math::Vec3;
//!
//! App::new()
//!     .add_plugins((MinimalPlugins, RapierPhysicsPlugin::<NoUserData>::default()))
//!     .add_plugins(PfcPlugin::default()) // the flight model, in bevy_rapier's schedule
//!     .insert_resource(TimestepMode::Fixed { dt: 1.0 / 120.0, substeps: 1 })
//!     .add_systems(Startup, |mut commands: Commands| {
//!         let trainer = pfc_rapier::presets::load("trainer").unwrap();
//!         // 500 m up, heading 0 (along −Z), trimmed for 50 m/s.
//!         spawn_trimmed(&mut commands, trainer, Vec3::new(0.0, 500.0, 0.0), 0.0, 50.0).unwrap();
//!     })
//!     .run();
//! ```
//!
//! ## Schedules
//!
//! Give [`PfcPlugin`] the schedule bevy_rapier runs in: `PfcPlugin::default()` for
//! `RapierPhysicsPlugin::default()` (`PostUpdate`, one rapier step per frame), and
//! [`PfcPlugin::in_fixed_schedule`] for `RapierPhysicsPlugin::in_fixed_schedule()`
//! (`FixedUpdate`, one step per fixed tick). Either way the flight model runs once before each
//! rapier step, with the step's `dt` taken from bevy_rapier's `TimestepMode` ([`step`] lists the
//! modes: `Fixed` and `Variable` work, `Interpolated` is refused). The headless tests fly both
//! schedules to the same bits.
//!
//! ## What an aircraft entity has
//!
//! | item | what |
//! |---|---|
//! | [`Aircraft`] | the definition (from a preset name, an `AircraftDef`, or a `.aircraft.toml` asset) and the flight model |
//! | [`FlightControls`] | the core's inputs, read at every physics step |
//! | [`FlightSignals`] | the instruments, written at every physics step |
//! | bevy_rapier components | [`spawn_aircraft`]'s rigid body, massless colliders (one compound collider on the entity itself where the definition's share one material), mass properties, no sleeping |
//!
//! Resources and messages: [`Weather`] (any `WeatherSource`, calm by default), [`FlightClock`]
//! (simulation time), [`GustSeeds`] (each aircraft's default gust seed, as `pfc_rapier::World`
//! seeds its slots), [`Touchdown`] and [`Crash`] (from `pfc_core::contact`), and
//! [`AircraftLoadFailed`] for a definition file that did not load.
//!
//! Definitions: [`spawn_preset`] takes a preset name, [`spawn_definition`] an `AircraftDef`
//! (validated first; an error names the field), [`spawn_aircraft`] any validated
//! `pfc_core::aircraft::Aircraft`; an [`AircraftFromAsset`] entity waits for a
//! `.aircraft.toml` asset ([`asset`]).
//!
//! [`keys`] is what the `bevy_fly` example's keyboard does to [`FlightControls`], as plain data,
//! so that a scripted pilot (the headless circuit test) presses the same keys a person does.
//!
//! ## Scope and limits
//!
//! - Every rapier context is flown (bevy_rapier's multiple contexts): an aircraft flies in the
//!   context its `RapierContextEntityLink` names, over that context's colliders, or without a link
//!   in the `DefaultRapierContext`. All contexts step with the one `TimestepMode`.
//! - The plugin sets the context's integration parameters to what the flight model needs (speed
//!   cap lifted, one solver substep) and gives each aircraft within [`NEAR_SCENE_AGL_M`] of the
//!   ground rapier's contact substeps back; other dynamic bodies of your scene that stack or touch
//!   want `AdditionalSolverIterations(3)`.
//!
//! ## Features
//!
//! | feature | default | what it adds |
//! |---|---|---|
//! | `debug-gizmos` | no | `PfcDebugPlugin`: pfc-rapier's debug lines (force arrows, panel outlines, axes, wind, flight path) as Bevy gizmos, toggled with F3 |
//! | `render` | no | what the `bevy_fly` example needs: a window, PBR rendering, UI text, gamepads (`debug-gizmos` included) |
//!
//! Without features the plugin uses Bevy's app, ecs, transform and asset parts only (what
//! bevy_rapier3d itself needs), so a headless server or a test builds no renderer.
//!
//! ## Examples
//!
//! - `quick_start`: the README's quick start, headless: 5 s of level flight, printed.
//! - `bevy_fly` (`--features render`): a window with the runway and the trainer on it, a mesh
//!   built from the aircraft's own panels (any TOML renders), a chase camera, keyboard and
//!   gamepad controls, a HUD (airspeed, altitude, heading, RPM, throttle), wind and debug-line
//!   toggles. Its doc comment lists the keys.
//!
//! ## Toolchain
//!
//! bevy 0.20 declares `rust-version = 1.97.1`. Until stable Rust 1.97.1 is the machine's
//! toolchain, this crate is its own workspace (excluded from pfc's, like `fuzz/`) and builds with
//! `cargo +nightly ... --ignore-rust-version` (`make test-bevy`). It depends on pfc-rapier by
//! path and resolves to the same rapier3d (0.36.1) as bevy_rapier3d 0.37, so one rapier is
//! compiled.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod asset;
pub mod components;
pub mod convert;
#[cfg(feature = "debug-gizmos")]
pub mod debug;
pub mod events;
pub mod keys;
pub mod spawn;
pub mod step;

use bevy::app::{App, Plugin};
use bevy::asset::AssetApp;
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;
use bevy_rapier3d::prelude::PhysicsSet;

pub use asset::{AircraftAsset, AircraftFromAsset, AircraftLoadFailed, AircraftLoader};
pub use components::{Aircraft, FlightControls, FlightSignals, GustSeeds, Weather};
#[cfg(feature = "debug-gizmos")]
pub use debug::{DebugDraw, PfcDebugPlugin};
pub use events::{Crash, Touchdown};
pub use spawn::{
    on_runway, spawn_aircraft, spawn_definition, spawn_ground, spawn_preset, spawn_trimmed,
    trimmed_spawn,
};
pub use step::{FlightClock, NEAR_SCENE_AGL_M};

/// The flight model for every [`Aircraft`] entity, in bevy_rapier's schedule (see the crate
/// docs). Add it after `RapierPhysicsPlugin`, with the same schedule.
pub struct PfcPlugin {
    schedule: Interned<dyn ScheduleLabel>,
}

impl Default for PfcPlugin {
    /// In `PostUpdate`, bevy_rapier's default schedule.
    fn default() -> Self {
        Self {
            schedule: PostUpdate.intern(),
        }
    }
}

impl PfcPlugin {
    /// In `FixedUpdate`, for `RapierPhysicsPlugin::in_fixed_schedule()`.
    pub fn in_fixed_schedule() -> Self {
        Self::in_schedule(FixedUpdate)
    }

    /// In `schedule`, the one given to `RapierPhysicsPlugin::in_schedule`.
    pub fn in_schedule(schedule: impl ScheduleLabel) -> Self {
        Self {
            schedule: schedule.intern(),
        }
    }
}

impl Plugin for PfcPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<Weather>()
            .init_resource::<FlightClock>()
            .init_resource::<GustSeeds>()
            .add_message::<Touchdown>()
            .add_message::<Crash>()
            .add_message::<AircraftLoadFailed>();
        if app.is_plugin_added::<bevy::asset::AssetPlugin>() {
            app.init_asset::<AircraftAsset>()
                .init_asset_loader::<AircraftLoader>()
                .add_systems(PreUpdate, asset::spawn_from_assets);
        }
        app.add_systems(
            self.schedule,
            (
                (step::configure_contexts, step::apply_flight_models)
                    .chain()
                    .after(PhysicsSet::SyncBackend)
                    .before(PhysicsSet::StepSimulation),
                step::observe_contacts
                    .after(PhysicsSet::StepSimulation)
                    .before(PhysicsSet::Writeback),
            ),
        );
    }
}
