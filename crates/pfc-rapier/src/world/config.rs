//! How a [`World`](super::World) is built: [`WorldConfig`], its roles and grounds, and the
//! world's constants.

use pfc_core::math::Real;
use pfc_core::model::GRAVITY;
use rapier3d::prelude::{Group, InteractionGroups, InteractionTestMode};

use crate::body::ImpulseMode;

/// The collision group of every aircraft collider: they interact with the scene, never with each
/// other, and AGL rays ignore them.
pub const AIRCRAFT_GROUP: Group = Group::GROUP_1;
/// The collision and solver groups of every aircraft collider, and the filter of the AGL rays:
/// member of [`AIRCRAFT_GROUP`], interacting with every other group (the scene) only.
pub const AIRCRAFT_GROUPS: InteractionGroups = InteractionGroups::new(
    AIRCRAFT_GROUP,
    Group::ALL.difference(AIRCRAFT_GROUP),
    InteractionTestMode::And,
);
/// How far the AGL ray looks down, m; nothing within reads as this.
pub const MAX_AGL_M: Real = 10_000.0;
/// The default fixed step, s (120 Hz).
pub const DEFAULT_DT: Real = 1.0 / 120.0;
/// Half the side of the default flat ground, m.
pub const GROUND_HALF_EXTENT_M: Real = 20_000.0;
/// Half the thickness of the default ground slab, m (its top is y = 0).
pub const GROUND_HALF_THICKNESS_M: Real = 2.0;
/// Length of the default runway region, m, from the origin along −Z.
pub const RUNWAY_LENGTH_M: Real = 2_000.0;
/// Width of the default runway region, m, centred on x = 0.
pub const RUNWAY_WIDTH_M: Real = 60.0;
/// Friction of the default ground (aircraft wheels combine with it by `Min`).
pub const GROUND_FRICTION: Real = 1.0;

/// Which peer this world is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Role {
    /// Computes wind, forces and signals.
    #[default]
    Authority,
    /// Shows replicated aircraft: no aerodynamics, signals decoded from the authority.
    Replica,
}

/// The ground the world starts with.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Ground {
    /// A flat ground slab with its top at y = 0 and a runway region (the default).
    #[default]
    Runway,
    /// Nothing: bring your own scene colliders.
    None,
}

/// How a [`World`](crate::world::World) is built.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldConfig {
    /// Fixed step of [`World::step`](crate::world::World::step), s.
    pub dt: Real,
    /// Substeps per fixed step (flight model and rapier step each), at least 1.
    pub substeps: u32,
    /// Gravity, m/s², pointing −Y.
    pub gravity: Real,
    /// Seed of the default per-aircraft gust phases.
    pub seed: u64,
    /// The starting ground.
    pub ground: Ground,
    /// Authority or replica.
    pub role: Role,
    /// Continuous collision detection on the aircraft bodies: keeps a fast aircraft from tunnelling
    /// through the ground or another scene collider.
    ///
    /// rapier's CCD pass only runs in the steps where some aircraft can reach a scene collider
    /// within the step (a box around each aircraft, grown by what it can move in a step, against
    /// the scene colliders' boxes), which gives the same result as running it every step: an
    /// aircraft in flight far from the scene costs nothing. The aircraft sweep the fixed scene
    /// colliders and, when the scene has dynamic or kinematic bodies, those too (rapier's "bullet"
    /// CCD; the pass then runs every step). `false` turns CCD off altogether.
    pub ccd: bool,
    /// What happens to an aircraft's colliders while it cannot reach the scene.
    pub far_colliders: FarColliders,
    /// How each aircraft's flight model hands its impulses to rapier, given to every aircraft at
    /// spawn: [`ImpulseMode::Summed`] (the default: one linear and one angular impulse about the
    /// centre of mass per tick, about 740 instructions fewer per aircraft-step) or
    /// [`ImpulseMode::PerPoint`] (one `apply_impulse_at_point` per panel, engine and the
    /// fuselage drag). The same physics, rounded differently ([`crate::body`]); one aircraft can
    /// be switched later with `World::flight_mut(id)?.set_impulse_mode(..)`.
    pub impulse_mode: ImpulseMode,
    /// Fly the steps in which no aircraft can reach the scene without rapier's pipeline (the
    /// default): the world moves the bodies with rapier's own arithmetic for a body without
    /// contacts, which gives the same bits for about 12 k instructions fewer per step of a
    /// one-aircraft world. It only applies with [`FarColliders::Disable`], a small fixed scene and
    /// a world of nothing but aircraft; the rule is in `world/free_flight.rs`. `false`: rapier
    /// steps every time.
    pub free_flight: bool,
}

/// What happens to an aircraft's colliders while it is far from every scene collider.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FarColliders {
    /// They stay enabled: rapier's broad phase updates them every step, and scene queries (rays,
    /// shape casts) of your own see the aircraft everywhere.
    #[default]
    Keep,
    /// They are disabled while the aircraft cannot reach a scene collider within the step (with
    /// a few metres to spare), and enabled again before it can: the broad phase then has nothing
    /// to do for an aircraft in flight. The flight is the same (the
    /// colliders are massless, and contact needs the scene); your own scene queries do not see
    /// the aircraft while they are off. With dynamic or kinematic scene bodies they stay on.
    Disable,
}

impl Default for WorldConfig {
    fn default() -> Self {
        Self {
            dt: DEFAULT_DT,
            substeps: 1,
            gravity: GRAVITY,
            seed: 0,
            ground: Ground::Runway,
            role: Role::Authority,
            ccd: true,
            far_colliders: FarColliders::Keep,
            impulse_mode: ImpulseMode::Summed,
            free_flight: true,
        }
    }
}
