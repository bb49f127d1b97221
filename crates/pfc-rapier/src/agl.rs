//! Height above ground (AGL): a ray straight down into the scene, for any rapier scene.
//!
//! [`height_above_ground`] casts the ray against the colliders one by one. It needs no broad phase,
//! so it is right **before the first rapier step** too: rapier's broad phase only learns about a
//! collider during a [`PhysicsPipeline::step`](rapier3d::prelude::PhysicsPipeline::step), and a ray
//! through an empty broad phase hits nothing and reads [`MAX_AGL_M`] (10 000 m). Fed to the flight
//! model, that first reading seeds the smoothed `altitudeAGL` signal, which then showed 1635 m at
//! t = 1 s for an aircraft 500 m up and was still 0.4 m off at 5 s.
//!
//! What the ray sees: every enabled collider that is not in [`AIRCRAFT_GROUP`] (so no aircraft
//! inserted by [`crate::scene::insert_aircraft`] or spawned by a [`crate::World`]), and none of the
//! `exclude` body's colliders. Nothing within [`MAX_AGL_M`] reads as [`MAX_AGL_M`]; a non-finite
//! point too. The colliders are tested where rapier last placed them: a fixed ground is where you
//! built it; a collider on a body you moved with `set_position` follows at the next step.
//!
//! [`crate::World`] uses the same ray: collider by collider for scenes of up to
//! [`AGL_BRUTE_FORCE_MAX_COLLIDERS`] colliders and before its first step, through the broad phase
//! for bigger scenes once the broad phase knows every collider.
//!
//! [`AIRCRAFT_GROUP`]: crate::world::AIRCRAFT_GROUP
//! [`AGL_BRUTE_FORCE_MAX_COLLIDERS`]: crate::world::AGL_BRUTE_FORCE_MAX_COLLIDERS

use pfc_core::math::{self, Real, Vec3};
use rapier3d::prelude::*;

use crate::convert;
use crate::world::config::{AIRCRAFT_GROUPS, MAX_AGL_M};

/// Height above the scene straight below `point` (world frame, m), m, up to [`MAX_AGL_M`]: a ray
/// cast collider by collider, right before the first rapier step as after it. Aircraft colliders
/// ([`AIRCRAFT_GROUPS`]) and the colliders of `exclude` (the aircraft's own body) are ignored. See
/// the [module](self) docs.
///
/// The cost grows with the number of colliders; for a scene of thousands of colliders, once a step
/// has run since the last one was added, rapier's query pipeline
/// (`broad_phase.as_query_pipeline(..)`) with [`agl_filter`] answers the same faster.
pub fn height_above_ground(
    bodies: &RigidBodySet,
    colliders: &ColliderSet,
    exclude: Option<RigidBodyHandle>,
    point: Vec3,
) -> Real {
    let filter = agl_filter(exclude);
    cast_among(
        colliders
            .iter_enabled()
            .filter(|(h, c)| filter.test(bodies, *h, c))
            .map(|(_, c)| c),
        point,
    )
}

/// The query filter of the AGL ray: every collider but the aircraft group ([`AIRCRAFT_GROUPS`]),
/// and none of `exclude`'s.
pub fn agl_filter(exclude: Option<RigidBodyHandle>) -> QueryFilter<'static> {
    QueryFilter {
        groups: Some(AIRCRAFT_GROUPS),
        exclude_rigid_body: exclude,
        ..Default::default()
    }
}

/// The AGL ray from `from` tested against each of `colliders`: the nearest hit, m, or
/// [`MAX_AGL_M`].
pub(crate) fn cast_among<'a>(colliders: impl Iterator<Item = &'a Collider>, from: Vec3) -> Real {
    if !math::is_finite_vec(&from) {
        return MAX_AGL_M;
    }
    let ray = down_ray(from);
    colliders
        .filter_map(|c| c.shape().cast_ray(c.position(), &ray, MAX_AGL_M, true))
        .fold(MAX_AGL_M, Real::min)
}

/// The AGL ray from `from` through `qp`, a query pipeline over a broad phase that knows every
/// collider (filtered by [`agl_filter`]), m, or [`MAX_AGL_M`].
pub(crate) fn cast_through(qp: &QueryPipeline<'_>, from: Vec3) -> Real {
    if !math::is_finite_vec(&from) {
        return MAX_AGL_M;
    }
    match qp.cast_ray(&down_ray(from), MAX_AGL_M, true) {
        Some((_, toi)) => toi,
        None => MAX_AGL_M,
    }
}

/// A ray straight down (−Y) from `from`.
fn down_ray(from: Vec3) -> Ray {
    Ray::new(convert::to_rapier_vec(from), Vector::new(0.0, -1.0, 0.0))
}
