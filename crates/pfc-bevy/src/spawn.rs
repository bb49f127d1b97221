//! [`spawn_aircraft`]: an aircraft entity with everything the flight model needs from
//! bevy_rapier, built as `pfc_rapier::scene::insert_aircraft` builds a rapier body:
//!
//! | what | how | why (pfc-rapier's `FlightBody` docs) |
//! |---|---|---|
//! | a dynamic rigid body at the spawn's pose and velocities | `RigidBody::Dynamic`, `Transform`, `Velocity` | |
//! | the definition's mass, centre of mass and principal inertia | `AdditionalMassProperties` | colliders of default density would make a 5.9 kg trainer |
//! | massless colliders: one compound `Collider` of all the definition's shapes on the aircraft entity itself when they share one friction and restitution (the trainer, the twin), else one child entity each (the glider), in the definition's order | `Collider`, `ColliderMassProperties` of no mass, friction and restitution combined by `Min` | the body's mass is exactly the definition's; a collider on the body entity costs bevy_rapier no child transform to propagate and no offset to re-sync at every step (about 1.3k instructions per aircraft-step) |
//! | the mass computed before the first step | the plugin calls rapier's `recompute_mass_properties_from_colliders` when it builds the flight model | impulses before the first step would be lost |
//! | no sleeping | `Sleeping::disabled()` | a sleeping body ignores impulses |
//! | the aircraft collision group | `CollisionGroups`/`SolverGroups` of `pfc_rapier::world::AIRCRAFT_GROUPS` | aircraft never collide with each other; AGL and wheel rays ignore them |
//! | the speed cap lifted, one solver substep | the plugin sets the context's integration parameters | see `pfc_rapier::scene::integration_parameters` |
//!
//! Keep [`pfc_rapier::world::AIRCRAFT_GROUP`] out of your own colliders' memberships.
//!
//! [`spawn_ground`] adds the ground `pfc_rapier::World` flies over (its `Ground::Runway`): a
//! fixed slab 40 km across with its top at y = 0 and the World's friction, with the runway region
//! ([`RUNWAY_LENGTH_M`] × [`RUNWAY_WIDTH_M`], from the threshold at the origin along −Z) on it.
//! The example, the tests and the bench all fly over it, so that their flights compare with the
//! World's.

use std::sync::Arc;

use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use pfc_core::aircraft::{Aircraft as Definition, AircraftDef, ColliderDef, ColliderKind};
use pfc_core::math::{Real, Vec3 as CoreVec3};
use pfc_rapier::world::{
    AIRCRAFT_GROUPS, GROUND_FRICTION, GROUND_HALF_EXTENT_M, GROUND_HALF_THICKNESS_M,
    RUNWAY_LENGTH_M, RUNWAY_WIDTH_M,
};
use pfc_rapier::{Error, Spawn, Trim, scene, trim};

use crate::components::{Aircraft, FlightControls};
use crate::convert::{to_bevy_quat, to_bevy_vec};

/// Spawn an aircraft entity of `definition` where `spawn` starts it (see the [module](self)
/// docs), with its colliders. Returns the aircraft entity; it flies from the next
/// physics step on.
pub fn spawn_aircraft(
    commands: &mut Commands,
    definition: impl Into<Arc<Definition>>,
    spawn: &Spawn,
) -> Entity {
    let definition: Arc<Definition> = definition.into();
    let entity = commands.spawn_empty().id();
    insert_aircraft(commands, entity, definition, spawn);
    entity
}

/// Spawn the preset `name` (`trainer`, `glider`, `twin`) where `spawn` starts it; an unknown
/// name is an error listing the valid ones.
pub fn spawn_preset(commands: &mut Commands, name: &str, spawn: &Spawn) -> Result<Entity, Error> {
    Ok(spawn_aircraft(
        commands,
        pfc_rapier::presets::load(name)?,
        spawn,
    ))
}

/// Spawn an aircraft from a definition written in code, validated first: an invalid one is an
/// error naming the field (`surfaces[0].chord: must be > 0, got -1`), and nothing is spawned.
pub fn spawn_definition(
    commands: &mut Commands,
    def: &AircraftDef,
    spawn: &Spawn,
) -> Result<Entity, Error> {
    let aircraft = def.validate().map_err(|error| Error::Definition {
        source: format!("AircraftDef `{}`", def.name),
        error,
    })?;
    Ok(spawn_aircraft(commands, aircraft, spawn))
}

/// Spawn `definition` trimmed for steady level flight at `airspeed_ms` (m/s, calm air) at
/// `position` (m, world frame; the trim's altitude is `position.y`), toward `heading_deg` (deg,
/// 0 along −Z): the trim's attitude, velocity, controls and engine RPM, as
/// `pfc_rapier::World::spawn_trimmed` does in calm air.
pub fn spawn_trimmed(
    commands: &mut Commands,
    definition: impl Into<Arc<Definition>>,
    position: CoreVec3,
    heading_deg: Real,
    airspeed_ms: Real,
) -> Result<(Entity, Trim), Error> {
    let definition: Arc<Definition> = definition.into();
    let spawn = trimmed_spawn(&definition, position, heading_deg, airspeed_ms)?;
    let entity = spawn_aircraft(commands, definition, &spawn.0);
    Ok((entity, spawn.1))
}

/// The [`Spawn`] of a trimmed start (see [`spawn_trimmed`]) and its trim.
pub fn trimmed_spawn(
    definition: &Definition,
    position: CoreVec3,
    heading_deg: Real,
    airspeed_ms: Real,
) -> Result<(Spawn, Trim), Error> {
    let t = trim::level(definition, airspeed_ms, position.y)?;
    let body = scene::trimmed_body_state(position, heading_deg, &t);
    let spawn = Spawn::new(pfc_rapier::AircraftPose::new(
        body.position,
        body.orientation,
    ))
    .velocity(body.linear_velocity)
    .controls(t.controls())
    .engine_rpm(t.rpm);
    Ok((spawn, t))
}

/// Spawn the World's ground (see the [module](self) docs): a fixed cuboid collider of half
/// extents [`GROUND_HALF_EXTENT_M`] × [`GROUND_HALF_THICKNESS_M`] × [`GROUND_HALF_EXTENT_M`] (m),
/// its top face at y = 0, friction [`GROUND_FRICTION`]. Returns its entity (add a mesh to it to
/// draw it).
pub fn spawn_ground(commands: &mut Commands) -> Entity {
    commands
        .spawn((
            Collider::cuboid(
                GROUND_HALF_EXTENT_M,
                GROUND_HALF_THICKNESS_M,
                GROUND_HALF_EXTENT_M,
            ),
            Friction::coefficient(GROUND_FRICTION),
            Transform::from_xyz(0.0, -GROUND_HALF_THICKNESS_M, 0.0),
        ))
        .id()
}

/// Whether the point `(x, z)` (m, world frame) lies on the runway region of [`spawn_ground`]:
/// |x| ≤ [`RUNWAY_WIDTH_M`]/2 and −[`RUNWAY_LENGTH_M`] ≤ z ≤ 0.
pub fn on_runway(x: Real, z: Real) -> bool {
    x.abs() <= RUNWAY_WIDTH_M / 2.0 && (-RUNWAY_LENGTH_M..=0.0).contains(&z)
}

/// Insert the aircraft components on `entity` and its colliders (see the module docs); returns
/// the collider entities.
pub(crate) fn insert_aircraft(
    commands: &mut Commands,
    entity: Entity,
    definition: Arc<Definition>,
    spawn: &Spawn,
) -> Vec<Entity> {
    let def = definition.def();
    let [cx, cy, cz] = def.center_of_mass;
    let [ix, iy, iz] = def.inertia;
    let mass = MassProperties {
        local_center_of_mass: Vec3::new(cx, cy, cz),
        mass: def.mass,
        principal_inertia_local_frame: Quat::IDENTITY,
        principal_inertia: Vec3::new(ix, iy, iz),
    };
    let groups = CollisionGroups::new(
        Group::from_bits_truncate(AIRCRAFT_GROUPS.memberships.bits()),
        Group::from_bits_truncate(AIRCRAFT_GROUPS.filter.bits()),
    );
    let solver = SolverGroups::new(groups.memberships, groups.filters);
    let shape = |c: &ColliderDef| match c.kind {
        ColliderKind::Cuboid => {
            let [x, y, z] = c.half_extents;
            Collider::cuboid(x, y, z)
        }
        ColliderKind::Ball => Collider::ball(c.radius),
        ColliderKind::Capsule => Collider::capsule_z(c.half_height, c.radius),
    };
    let offset = |c: &ColliderDef| {
        let [ox, oy, oz] = c.position;
        Vec3::new(ox, oy, oz)
    };
    let material = |c: &ColliderDef| {
        (
            Friction {
                coefficient: c.friction,
                combine_rule: CoefficientCombineRule::Min,
            },
            Restitution {
                coefficient: c.restitution,
                combine_rule: CoefficientCombineRule::Min,
            },
        )
    };
    let one_material = def
        .colliders
        .windows(2)
        .all(|w| (w[0].friction, w[0].restitution) == (w[1].friction, w[1].restitution));
    let mut colliders = Vec::with_capacity(def.colliders.len());
    if let (true, Some(first)) = (one_material, def.colliders.first()) {
        // One compound collider on the body entity itself: bevy_rapier then has no child
        // transforms to propagate and no collider offsets to re-sync each step (see the module
        // docs).
        let shapes = def
            .colliders
            .iter()
            .map(|c| (offset(c), Quat::IDENTITY, shape(c)))
            .collect();
        commands.entity(entity).insert((
            Collider::compound(shapes),
            ColliderMassProperties::MassProperties(MassProperties::default()),
            material(first),
            groups,
            solver,
        ));
        colliders.push(entity);
    } else {
        for c in &def.colliders {
            let offset = offset(c);
            let child = commands
                .spawn((
                    shape(c),
                    Transform::from_translation(offset),
                    // No mass, its centre at the body origin: the body's mass properties stay
                    // exactly the definition's (see pfc_rapier::scene's `massless_at`).
                    ColliderMassProperties::MassProperties(MassProperties {
                        local_center_of_mass: -offset,
                        ..Default::default()
                    }),
                    material(c),
                    groups,
                    solver,
                    ChildOf(entity),
                ))
                .id();
            colliders.push(child);
        }
    }
    let mut aircraft = Aircraft::new(definition, *spawn);
    aircraft.collider_entities = colliders.clone();
    commands.entity(entity).insert((
        aircraft,
        FlightControls(spawn.inputs),
        RigidBody::Dynamic,
        Transform {
            translation: to_bevy_vec(spawn.pose.position),
            rotation: to_bevy_quat(spawn.pose.orientation),
            ..Default::default()
        },
        Velocity {
            linear: to_bevy_vec(spawn.velocity),
            angular: to_bevy_vec(spawn.angular_velocity),
        },
        AdditionalMassProperties::MassProperties(mass),
        Sleeping::disabled(),
        // rapier's own CCD against fixed colliders stays; bullet CCD off, as in pfc-rapier.
        Ccd::disabled(),
    ));
    colliders
}
