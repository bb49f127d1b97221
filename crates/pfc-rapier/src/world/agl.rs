//! The world's AGL rays: straight down from each aircraft into the scene colliders, ignoring every
//! aircraft ([`World::height_above_ground`]). The ray itself is [`crate::agl`]'s, shared with
//! scenes of your own.

use pfc_core::math::{Real, Vec3};
use rapier3d::prelude::*;

use super::state::World;
use crate::agl::{agl_filter, cast_among, cast_through};

impl World {
    /// Height above the scene straight below a world point, m, ignoring every aircraft; up to
    /// [`MAX_AGL_M`](super::MAX_AGL_M). Right before the first step too.
    pub fn height_above_ground(&self, point: Vec3) -> Real {
        let mut scene = Vec::new();
        scene_colliders(&self.bodies, &self.colliders, &mut scene);
        self.scene_rays(&scene).agl(&self.bodies, None, point)
    }

    /// The scene rays over `scene` ([`scene_colliders`]), through the broad phase where
    /// [`use_bvh`](Self::use_bvh) allows.
    pub(super) fn scene_rays<'a>(&'a self, scene: &'a [ColliderHandle]) -> SceneRays<'a> {
        SceneRays {
            broad_phase: &self.broad_phase,
            narrow_phase: &self.narrow_phase,
            colliders: &self.colliders,
            scene,
            use_bvh: self.use_bvh(scene.len()),
        }
    }

    /// Whether AGL rays may walk the broad phase: it knows every collider, and the scene is big.
    pub(super) fn use_bvh(&self, scene_len: usize) -> bool {
        self.synced_colliders == self.colliders.len() && scene_len > AGL_BRUTE_FORCE_MAX_COLLIDERS
    }
}

/// Scenes with at most this many colliders are ray-cast collider by collider, which is faster than
/// walking a broad phase full of aircraft colliders and gives the same answer.
pub const AGL_BRUTE_FORCE_MAX_COLLIDERS: usize = 32;

/// Fill `out` with the enabled scene colliders: those an AGL ray may hit. Returns whether any of
/// them is attached to a dynamic or kinematic body.
pub(super) fn scene_colliders(
    bodies: &RigidBodySet,
    colliders: &ColliderSet,
    out: &mut Vec<ColliderHandle>,
) -> bool {
    out.clear();
    let filter = agl_filter(None);
    let mut moving = false;
    out.extend(
        colliders
            .iter_enabled()
            .filter(|(h, c)| filter.test(bodies, *h, c))
            .map(|(h, c)| {
                moving |= c
                    .parent()
                    .and_then(|p| bodies.get(p))
                    .is_some_and(|b| !b.is_fixed());
                h
            }),
    );
    moving
}

/// Where the world's rays into the scene look: the scene colliders only, through the broad phase
/// or one by one.
///
/// `scene` lists the scene colliders ([`scene_colliders`]). With `use_bvh` a ray walks the broad
/// phase; otherwise it tests the listed colliders one by one ([`crate::agl::height_above_ground`]'s
/// way): that is the only correct way when colliders were added since the last rapier step (the
/// broad phase does not know them yet), and the faster one for a small scene. Built by
/// [`World::scene_rays`]; [`World::step`](super::World::step), which holds the aircraft slots
/// mutably, builds it from the same fields.
pub(super) struct SceneRays<'a> {
    pub(super) broad_phase: &'a BroadPhaseBvh,
    pub(super) narrow_phase: &'a NarrowPhase,
    pub(super) colliders: &'a ColliderSet,
    pub(super) scene: &'a [ColliderHandle],
    pub(super) use_bvh: bool,
}

/// What a scene ray is tested against: the one scene-or-broad-phase choice of [`SceneRays`].
enum Candidates<'a> {
    /// rapier's query pipeline over the broad phase, filtered by [`agl_filter`].
    BroadPhase(QueryPipeline<'a>),
    /// The listed scene colliders, in list order, less those of the excluded body.
    Listed(Listed<'a>),
}

/// The listed scene colliders that still exist, less those of `exclude`.
struct Listed<'a> {
    handles: std::slice::Iter<'a, ColliderHandle>,
    colliders: &'a ColliderSet,
    exclude: Option<RigidBodyHandle>,
}

impl<'a> Iterator for Listed<'a> {
    type Item = (ColliderHandle, &'a Collider);

    fn next(&mut self) -> Option<Self::Item> {
        self.handles.by_ref().find_map(|h| {
            let c = self.colliders.get(*h)?;
            (self.exclude.is_none() || c.parent() != self.exclude).then_some((*h, c))
        })
    }
}

impl SceneRays<'_> {
    /// The candidates of a ray that ignores `exclude`'s colliders.
    fn candidates<'b>(
        &'b self,
        bodies: &'b RigidBodySet,
        exclude: Option<RigidBodyHandle>,
    ) -> Candidates<'b> {
        if self.use_bvh {
            return Candidates::BroadPhase(self.broad_phase.as_query_pipeline(
                self.narrow_phase.query_dispatcher(),
                bodies,
                self.colliders,
                agl_filter(exclude),
            ));
        }
        Candidates::Listed(Listed {
            handles: self.scene.iter(),
            colliders: self.colliders,
            exclude,
        })
    }

    /// The AGL ray: straight down from `from`, up to [`MAX_AGL_M`](super::MAX_AGL_M), ignoring
    /// `exclude`'s colliders.
    pub(super) fn agl(
        &self,
        bodies: &RigidBodySet,
        exclude: Option<RigidBodyHandle>,
        from: Vec3,
    ) -> Real {
        match self.candidates(bodies, exclude) {
            Candidates::BroadPhase(qp) => cast_through(&qp, from),
            Candidates::Listed(listed) => cast_among(listed.map(|(_, c)| c), from),
        }
    }

    /// Any ray: the nearest hit within `max_toi` (solid) with its normal, and the collider it
    /// belongs to, ignoring `exclude`'s colliders. The landing gear's strut rays
    /// ([`crate::gear`]).
    pub(super) fn cast(
        &self,
        bodies: &RigidBodySet,
        exclude: Option<RigidBodyHandle>,
        ray: &Ray,
        max_toi: Real,
    ) -> Option<(ColliderHandle, RayIntersection)> {
        match self.candidates(bodies, exclude) {
            Candidates::BroadPhase(qp) => qp.cast_ray_and_get_normal(ray, max_toi, true),
            Candidates::Listed(listed) => listed
                .filter_map(|(h, c)| {
                    c.shape()
                        .cast_ray_and_get_normal(c.position(), ray, max_toi, true)
                        .map(|hit| (h, hit))
                })
                .min_by(|a, b| a.1.time_of_impact.total_cmp(&b.1.time_of_impact)),
        }
    }
}
