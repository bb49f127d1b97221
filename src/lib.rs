//! # pfc: a force-based fixed-wing flight model
//!
//! The front door of the pfc workspace. It re-exports the crates:
//!
//! - [`core`] ([`pfc_core`]): the `no_std` flight model: per-surface aerodynamics, engines, wind,
//!   guards and instrument signals, with no physics engine;
//! - [`rapier`] ([`pfc_rapier`]): the flight model on rapier rigid bodies, a ready [`rapier::World`],
//!   aircraft presets, trim and a small autopilot;
//! - [`prelude`]: the core's most used names, which coexist with `rapier3d::prelude::*` (it
//!   holds no math types);
//! - [`math`] ([`pfc_core::math`]): the core's `Vec3`, `Quat` and `Real` (nalgebra), and its math.
//!
//! ```
//! use pfc::math::Vec3;
//! use pfc::prelude::*;
//! use pfc::rapier::{AircraftPose, World, presets};
//! let mut world = World::default();
//! let id = world.add_aircraft(presets::trainer(), AircraftPose::at(Vec3::new(0.0, 300.0, 0.0)),
//!                             Vec3::new(0.0, 0.0, -50.0));
//! world.step();
//! assert!(world.signals(id).unwrap().airspeed_kmh > 170.0);
//! ```

pub use pfc_core as core;
pub use pfc_core::math;
pub use pfc_core::prelude;
pub use pfc_rapier as rapier;

/// The README's Rust examples, compiled and run as doctests so they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// The Rust examples of `docs/model.md`, run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../docs/model.md")]
pub struct ModelDocDoctests;

/// The Rust examples of `docs/reference.md`, run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../docs/reference.md")]
pub struct ReferenceDocDoctests;

/// The Rust examples of `docs/python.md` (its Python blocks run in `tests/python/test_docs.py`).
#[cfg(doctest)]
#[doc = include_str!("../docs/python.md")]
pub struct PythonDocDoctests;

/// The Rust examples of `docs/benchmarks.md`, run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../docs/benchmarks.md")]
pub struct BenchmarksDocDoctests;
