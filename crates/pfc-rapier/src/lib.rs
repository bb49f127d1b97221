//! # pfc-rapier: pfc's flight model on rapier rigid bodies
//!
//! pfc-rapier attaches the [`pfc_core`] flight model to [rapier](https://rapier.rs) rigid bodies:
//! every tick it reads the body, runs the core's guards and aerodynamics, and applies each surface's
//! impulse at the surface's world position, so the aircraft flies, turns, stalls, sits on its gear,
//! takes off and lands in a real physics world.
//!
//! ## Quick start
//!
//! ```
//! use pfc_rapier::{AircraftPose, World, presets};
//! use pfc_core::prelude::*;
//!
//! let mut world = World::default(); // flat ground with a runway, calm air, 120 Hz
//! let trainer = presets::load("trainer")?;
//! let id = world.add_aircraft(
//!     trainer,
//!     AircraftPose::at(Vec3::new(0.0, 500.0, 0.0)), // 500 m up, heading 0 (along −Z)
//!     Vec3::new(0.0, 0.0, -50.0),                   // 50 m/s forward
//! );
//! world.set_controls(id, ControlInputs { throttle: 0.7, ..Default::default() })?;
//! for _ in 0..120 {
//!     world.step(); // one second
//! }
//! let s = world.signals(id)?;
//! assert!(s.airspeed_kmh > 150.0 && s.altitude_m > 450.0);
//! assert!(s.rpm > 0.5);
//! # Ok::<(), pfc_rapier::Error>(())
//! ```
//!
//! To fly a body of your own rapier scene instead, wrap it in a [`FlightBody`] and call
//! [`FlightBody::apply`] before each rapier step.
//!
//! ## Modules
//!
//! | module | what |
//! |---|---|
//! | [`world`] | [`World`]: pipeline, ground, aircraft, AGL rays, weather, fixed step, roles |
//! | [`body`] | [`FlightBody`]: the flight model on one rigid body, the per-tick order |
//! | [`presets`] | the `trainer`, `glider` and `twin` definitions, loading TOML files |
//! | [`trim`] | elevator, throttle and attitude of steady level flight |
//! | [`pilot`] | PID attitude hold and a scripted takeoff → climb → turn mission |
//! | [`snapshot`] | [`WorldSnapshot`]: exact save and restore |
//! | [`replica`] | [`Replica`]: signals on peers that do not simulate |
//! | [`debug`] | [`DebugLine`]s: force arrows, panel extents, axes, wind, flight path |
//! | [`convert`] | every conversion between rapier's glam types and the core's nalgebra types |
//!
//! ## Features
//!
//! | feature | default | what it does |
//! |---|---|---|
//! | `enhanced-determinism` | no | rapier's cross-platform determinism (libm, no SIMD): bit-identical replays everywhere |
//!
//! ## Frames and units
//!
//! World: right-handed, +Y up, gravity −Y; heading 0 along −Z, 90° along +X. Body: +X right, +Y up,
//! −Z forward (the nose), the body origin at the centre of mass for the presets. SI units (m, s, kg,
//! N, rad) except the signals' and definitions' degrees (`_deg`) and km/h (`_kmh`).
//! rapier is f32, like the core.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod agl;
pub mod body;
pub mod convert;
pub mod debug;
pub mod error;
mod id;
pub mod pilot;
pub mod presets;
pub mod replica;
pub mod scene;
pub mod snapshot;
pub mod trim;
pub mod world;

pub use body::FlightBody;
pub use debug::DebugLine;
pub use error::Error;
pub use pfc_core;
pub use rapier3d;
pub use replica::Replica;
pub use snapshot::WorldSnapshot;
pub use trim::Trim;
pub use world::{
    AircraftId, AircraftPose, FarColliders, Ground, Role, Spawn, World, WorldConfig, attitude,
};
