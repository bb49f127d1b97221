//! [`World`]: a ready rapier world that flies any number of aircraft.
//!
//! The world owns rapier's pipeline and sets and runs the step loop. Every [`World::step`] advances
//! one fixed step of [`WorldConfig::dt`] seconds in [`WorldConfig::substeps`] equal substeps; each
//! substep runs every aircraft's flight model ([`crate::FlightBody::apply`]) and then one rapier
//! step. [`World::advance`] accumulates a variable frame time into fixed steps.
//!
//! # What the world takes care of
//!
//! - **Ground**: by default a flat ground whose top is the plane y = 0, 40 km across, with a
//!   2 km × 60 m runway region along −Z from the origin ([`RUNWAY_LENGTH_M`], [`RUNWAY_WIDTH_M`]).
//!   Add any colliders of your own to [`World::colliders`]: they are the scene.
//! - **AGL**: a ray cast straight down from each aircraft's origin, up to [`MAX_AGL_M`], into the
//!   scene colliders. The aircraft itself, and every other aircraft, are excluded: terrain and
//!   buildings under the aircraft count, a wingman flying below does not. Nothing hit reads as
//!   [`MAX_AGL_M`]. Over the flat top of an axis-aligned box (the default ground is one), the
//!   world computes the ray's answer without casting it, bit for bit, as long as the aircraft
//!   stays in a square the last ray certified clear (the rule is in `world/agl_cache.rs`, and
//!   [`AGL_TIE_MARGIN_M`] its one margin).
//! - **Landing gear**: each substep, after an aircraft's flight model, one ray per `[[gear]]` wheel
//!   down its strut into the scene (the same colliders as the AGL ray), and the core's wheel forces
//!   applied at the contact points ([`crate::gear`]). In a small fixed scene, an aircraft whose
//!   sphere of strut rays (about its centre of mass, grown by 0.1 m) meets no scene collider's box
//!   casts none: they could hit nothing, and the wheels read "no contact" exactly as the rays
//!   would have.
//! - **Touchdown and crash events**: after each rapier substep, which wheels and colliders of each
//!   aircraft touch the scene, its first touchdown's sink rate and ground speed, and whether it
//!   crashed ([`World::contacts`], [`crate::contact`]).
//! - **Aircraft never collide with each other**: their colliders are in [`AIRCRAFT_GROUP`] and
//!   interact only with the scene. Keep [`AIRCRAFT_GROUP`] out of your own colliders' memberships.
//! - **rapier's traps**: the 400 m/s speed cap is lifted
//!   (`normalized_max_linear_velocity = Real::MAX`) so that pfc's guards set the limits; the mass
//!   properties come from the definition (mass, principal inertia, centre of mass) through
//!   `additional_mass_properties`, the colliders are massless (with mass properties that are
//!   exactly zero in the body frame, so the body's are exactly the definition's), and the mass is valid
//!   before the first step (`recompute_mass_properties_from_colliders` right after insertion); the
//!   bodies never sleep; the flight model applies impulses, so no force piles up between steps.
//!   The aircraft bodies are built by [`crate::scene::insert_aircraft`]'s code, which you can use
//!   in a scene of your own; the AGL ray is [`crate::agl`]'s.
//! - **Work only where it matters**: rapier's CCD runs only in the steps where an aircraft can
//!   reach a scene collider ([`WorldConfig::ccd`]); when the world holds no bodies but the
//!   aircraft, an aircraft far from the scene is solved in one substep instead of
//!   `num_solver_iterations` (those are for contacts); and with [`FarColliders::Disable`] it
//!   leaves rapier's broad phase altogether. The world sets the aircraft bodies'
//!   `additional_solver_iterations` itself. With [`FarColliders::Disable`] in a small fixed
//!   scene, a step in which no aircraft can reach the scene does not call rapier's pipeline at
//!   all: the world moves the bodies with rapier's own arithmetic for a body without contacts,
//!   the same bits ([`WorldConfig::free_flight`], `free_flight.rs`).
//! - **Weather**: one [`WeatherSource`](pfc_core::wind::WeatherSource) for the whole world, calm
//!   by default, plus any steady wind of an aircraft's own on top of it
//!   ([`World::set_aircraft_wind`]).
//! - **Gusts**: each aircraft's gust phase seed can be given at spawn ([`Spawn::gust_seed`]);
//!   by default it is derived from [`WorldConfig::seed`] and the aircraft's index.
//!
//! # Roles
//!
//! An [`Role::Authority`] world computes wind and forces. A [`Role::Replica`] world applies no
//! aerodynamics: its aircraft are kinematic bodies the game moves with
//! [`World::set_replicated_pose`], their signals come from the authority's
//! [`World::encode_signals`] through [`World::receive_signals`], and propeller angles advance
//! locally.
//!
//! # Frames and units
//!
//! World: +Y up, gravity −Y, heading 0 along −Z and 90° along +X. Body: +X right, +Y up, −Z
//! forward. Positions m, velocities m/s, angular velocities rad/s (world frame), time s.
//!
//! # Where the parts live
//!
//! | file | what |
//! |---|---|
//! | `config.rs` | [`WorldConfig`], [`Role`], [`Ground`], [`FarColliders`], the world's constants and the aircraft's collision groups |
//! | `spawn.rs` | [`AircraftPose`], [`Spawn`], [`attitude`] and [`heading_deg`], [`gear_height`], [`default_gust_seed`] |
//! | `state.rs` | the [`World`] struct, its construction and its per-aircraft accessors |
//! | `aircraft.rs` | adding, removing, re-trimming, teleporting and respawning aircraft; each one's own steady wind |
//! | `step.rs` | the fixed step and its planner: CCD, solver substeps, far colliders |
//! | `agl.rs` | the AGL rays into the scene |
//! | `agl_cache.rs` | AGL without a ray every tick: a flat top and an obstacle-free square, certified by the last ray |
//! | `free_flight.rs` | the steps without rapier's pipeline: free bodies moved with rapier's own arithmetic |
//! | `digest.rs` | [`World::digest`], a hash of a run |
//!
//! The children import each other downward only (`config`, `spawn`, `agl_cache` and
//! `free_flight` at the bottom, then `state`, then `agl`, then `aircraft`, then `step`); this file only declares and
//! re-exports them.

mod agl;
mod agl_cache;
mod aircraft;
pub(crate) mod config;
mod digest;
mod free_flight;
pub(crate) mod spawn;
mod state;
mod step;

pub use crate::id::AircraftId;
pub use agl::AGL_BRUTE_FORCE_MAX_COLLIDERS;
pub use agl_cache::AGL_TIE_MARGIN_M;
pub use config::{
    AIRCRAFT_GROUP, AIRCRAFT_GROUPS, DEFAULT_DT, FarColliders, GROUND_FRICTION,
    GROUND_HALF_EXTENT_M, GROUND_HALF_THICKNESS_M, Ground, MAX_AGL_M, RUNWAY_LENGTH_M,
    RUNWAY_WIDTH_M, Role, WorldConfig,
};
pub use spawn::{AircraftPose, Spawn, attitude, default_gust_seed, gear_height, heading_deg};
pub(crate) use state::Slot;
pub use state::World;
pub use step::MAX_FRAME_DT;
