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
//!   [`MAX_AGL_M`].
//! - **Aircraft never collide with each other**: their colliders are in [`AIRCRAFT_GROUP`] and
//!   interact only with the scene. Keep [`AIRCRAFT_GROUP`] out of your own colliders' memberships.
//! - **rapier's traps**: the 400 m/s speed cap is lifted
//!   (`normalized_max_linear_velocity = Real::MAX`) so that pfc's guards set the limits; the mass
//!   properties come from the definition (mass, principal inertia, centre of mass) through
//!   `additional_mass_properties`, the colliders are massless (with mass properties that are
//!   exactly zero in the body frame, so the body's are exactly the definition's), and the mass is valid
//!   before the first step (`recompute_mass_properties_from_colliders` right after insertion); the
//!   bodies never sleep; the flight model applies impulses, so no force piles up between steps.
//! - **Work only where it matters**: rapier's CCD runs only in the steps where an aircraft can
//!   reach a scene collider ([`WorldConfig::ccd`]); when the world holds no bodies but the
//!   aircraft, an aircraft far from the scene is solved in one substep instead of
//!   `num_solver_iterations` (those are for contacts); and with [`FarColliders::Disable`] it
//!   leaves rapier's broad phase altogether. The world sets the aircraft bodies'
//!   `additional_solver_iterations` itself.
//! - **Weather**: one [`WeatherSource`] for the whole world, calm by default.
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

use std::sync::Arc;

use pfc_core::aircraft::{Aircraft, ColliderKind};
use pfc_core::controls::ControlInputs;
use pfc_core::math::{self, Quat, Real, Vec3};
use pfc_core::model::{BodyState, Environment, GRAVITY, Inputs};
use pfc_core::signals::Signals;
use pfc_core::wind::{ConstantWind, WeatherSource};
use rapier3d::prelude::*;

use crate::body::FlightBody;
use crate::convert;
use crate::debug::{self, DebugLine};
use crate::error::Error;
use crate::replica::Replica;
use crate::snapshot::WorldSnapshot;
use crate::trim::{self, Trim};

/// The collision group of every aircraft collider: they interact with the scene, never with each
/// other, and AGL rays ignore them.
pub const AIRCRAFT_GROUP: Group = Group::GROUP_1;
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

/// How a [`World`] is built.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldConfig {
    /// Fixed step of [`World::step`], s.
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
    /// to do for an aircraft in flight, about a third of its step. The flight is the same (the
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
        }
    }
}

/// An aircraft's index in its world, in spawn order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct AircraftId(pub u32);

/// Where an aircraft is and which way it points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AircraftPose {
    /// Body origin (the centre of mass for the presets), m, world frame.
    pub position: Vec3,
    /// Body to world.
    pub orientation: Quat,
}

impl AircraftPose {
    /// At `position`, level, nose along −Z (heading 0).
    pub fn at(position: Vec3) -> Self {
        Self {
            position,
            orientation: Quat::identity(),
        }
    }

    /// At `position` with `orientation`.
    pub fn new(position: Vec3, orientation: Quat) -> Self {
        Self {
            position,
            orientation,
        }
    }

    /// At `position` with a heading (0 along −Z, 90 along +X), a pitch (nose up positive) and a
    /// bank (right wing down positive), all deg: the inverse of the `heading`, `pitch` and `bank`
    /// signals.
    pub fn from_attitude(
        position: Vec3,
        heading_deg: Real,
        pitch_deg: Real,
        bank_deg: Real,
    ) -> Self {
        Self {
            position,
            orientation: attitude(heading_deg, pitch_deg, bank_deg),
        }
    }

    /// The nose direction, world frame (unit).
    pub fn forward(&self) -> Vec3 {
        self.orientation * -Vec3::z()
    }
}

/// The orientation with the given heading, pitch and bank, deg.
pub fn attitude(heading_deg: Real, pitch_deg: Real, bank_deg: Real) -> Quat {
    Quat::from_axis_angle(&Vec3::y_axis(), -math::rad(heading_deg))
        * Quat::from_axis_angle(&Vec3::x_axis(), math::rad(pitch_deg))
        * Quat::from_axis_angle(&Vec3::z_axis(), -math::rad(bank_deg))
}

/// Everything about a new aircraft: pose, velocities, gust seed, inputs and engine state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spawn {
    /// Pose.
    pub pose: AircraftPose,
    /// Velocity of the centre of mass, m/s, world frame.
    pub velocity: Vec3,
    /// Angular velocity, rad/s, world frame.
    pub angular_velocity: Vec3,
    /// Gust phase offset, rad; `None` derives it from the world seed and the aircraft index.
    pub gust_seed: Option<Real>,
    /// Starting inputs.
    pub inputs: Inputs,
    /// Starting RPM of every engine, rev/min; `None` starts them at 0 (the core's rest state).
    pub engine_rpm: Option<Real>,
}

impl Spawn {
    /// At rest at `pose`.
    pub fn new(pose: AircraftPose) -> Self {
        Self {
            pose,
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            gust_seed: None,
            inputs: Inputs::default(),
            engine_rpm: None,
        }
    }

    /// On the default runway's threshold, at rest on its gear, heading 0 (down the runway, −Z).
    /// `gear_height_m` is the height of the body origin above the ground when the wheels touch
    /// (see [`gear_height`]).
    pub fn on_runway(gear_height_m: Real) -> Self {
        Self::new(AircraftPose::at(Vec3::new(0.0, gear_height_m, 0.0)))
    }

    /// With this velocity, m/s.
    pub fn velocity(mut self, v: Vec3) -> Self {
        self.velocity = v;
        self
    }

    /// With this speed along the nose, m/s.
    pub fn forward_speed(mut self, speed_ms: Real) -> Self {
        self.velocity = self.pose.forward() * speed_ms;
        self
    }

    /// With this gust seed, rad.
    pub fn gust_seed(mut self, seed: Real) -> Self {
        self.gust_seed = Some(seed);
        self
    }

    /// With these controls.
    pub fn controls(mut self, controls: ControlInputs) -> Self {
        self.inputs.controls = controls;
        self
    }

    /// With every engine already turning at `rpm`.
    pub fn engine_rpm(mut self, rpm: Real) -> Self {
        self.engine_rpm = Some(rpm);
        self
    }
}

/// Height of the body origin above flat ground when the aircraft rests on its lowest collider
/// points, level, m (0 without colliders).
pub fn gear_height(aircraft: &Aircraft) -> Real {
    let lowest = aircraft
        .def()
        .colliders
        .iter()
        .map(|c| {
            c.position[1]
                - match c.kind {
                    ColliderKind::Cuboid => c.half_extents[1],
                    ColliderKind::Ball | ColliderKind::Capsule => c.radius,
                }
        })
        .fold(Real::INFINITY, Real::min);
    if lowest.is_finite() { -lowest } else { 0.0 }
}

/// The default gust seed of aircraft `index` in a world seeded `seed`, rad in [0, 2π).
pub fn default_gust_seed(seed: u64, index: u32) -> Real {
    // splitmix64
    let mut z = seed ^ (u64::from(index).wrapping_add(1)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    ((z >> 40) as Real / (1u64 << 24) as Real) * 2.0 * math::PI
}

/// One aircraft in a world.
#[derive(Clone, Debug)]
pub(crate) struct Slot {
    pub(crate) flight: FlightBody,
    pub(crate) colliders: Vec<ColliderHandle>,
    pub(crate) agl: Real,
    pub(crate) replica: Option<Replica>,
    /// Radius of a sphere about the centre of mass that holds every collider, m.
    pub(crate) radius: Real,
    /// Whether the aircraft's colliders are enabled (see [`FarColliders`]).
    pub(crate) colliders_on: bool,
    /// Whether the aircraft may reach the scene soon (see `World::apply_flight_models`).
    pub(crate) near: bool,
}

/// A rapier world with a ground, any number of aircraft, a weather source and a fixed step.
///
/// The rapier sets are public for users who bring their own scene; keep the aircraft bodies'
/// colliders, mass properties and sleeping as the world set them.
pub struct World {
    /// The rigid bodies: the ground's and every aircraft's.
    pub bodies: RigidBodySet,
    /// The colliders: the scene's and every aircraft's.
    pub colliders: ColliderSet,
    /// rapier's island manager.
    pub islands: IslandManager,
    /// rapier's broad phase (also the scene-query structure).
    pub broad_phase: BroadPhaseBvh,
    /// rapier's narrow phase.
    pub narrow_phase: NarrowPhase,
    /// Impulse joints.
    pub impulse_joints: ImpulseJointSet,
    /// Multibody joints.
    pub multibody_joints: MultibodyJointSet,
    /// Soft bodies.
    pub soft_bodies: SoftBodySet,
    /// Continuous collision detection.
    pub ccd_solver: CCDSolver,
    /// rapier's parameters; `dt` is the substep, `normalized_max_linear_velocity` is lifted.
    pub integration_parameters: IntegrationParameters,
    pipeline: PhysicsPipeline,
    config: WorldConfig,
    weather: Box<dyn WeatherSource + Send>,
    pub(crate) slots: Vec<Option<Slot>>,
    pub(crate) time: f64,
    pub(crate) steps: u64,
    pub(crate) accumulator: Real,
    ground: Option<ColliderHandle>,
    scene_buffer: Vec<ColliderHandle>,
    scene_aabbs: Vec<Aabb>,
    /// `colliders.len()` after the last rapier step: while it differs, the broad phase does not yet
    /// know every collider and the AGL rays test the colliders one by one.
    pub(crate) synced_colliders: usize,
}

impl Default for World {
    fn default() -> Self {
        Self::new(WorldConfig::default())
    }
}

impl World {
    /// A world built from `config`, calm, without aircraft.
    pub fn new(config: WorldConfig) -> Self {
        let mut config = config;
        config.substeps = config.substeps.max(1);
        let params = IntegrationParameters {
            dt: config.dt / config.substeps as Real,
            // Lift rapier's 400 m/s cap: pfc's guards set the limits (600 m/s body speed).
            normalized_max_linear_velocity: Real::MAX,
            ..Default::default()
        };
        let mut world = Self {
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd_solver: CCDSolver::new(),
            integration_parameters: params,
            pipeline: PhysicsPipeline::new(),
            config,
            weather: Box::new(ConstantWind::calm()),
            slots: Vec::new(),
            time: 0.0,
            steps: 0,
            accumulator: 0.0,
            ground: None,
            scene_buffer: Vec::new(),
            scene_aabbs: Vec::new(),
            synced_colliders: usize::MAX,
        };
        if world.config.ground == Ground::Runway {
            let g = ColliderBuilder::cuboid(
                GROUND_HALF_EXTENT_M,
                GROUND_HALF_THICKNESS_M,
                GROUND_HALF_EXTENT_M,
            )
            .translation(Vector::new(0.0, -GROUND_HALF_THICKNESS_M, 0.0))
            .friction(GROUND_FRICTION)
            .build();
            world.ground = Some(world.colliders.insert(g));
        }
        world
    }

    /// The configuration it was built with.
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// The default ground's collider, if the world has one.
    pub fn ground_collider(&self) -> Option<ColliderHandle> {
        self.ground
    }

    /// Replace the weather source. It is not part of [`World::snapshot`].
    pub fn set_weather(&mut self, weather: Box<dyn WeatherSource + Send>) {
        self.weather = weather;
    }

    /// The weather source.
    pub fn weather_mut(&mut self) -> &mut (dyn WeatherSource + Send) {
        &mut *self.weather
    }

    /// Simulation time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Fixed steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The fixed step, s.
    pub fn dt(&self) -> Real {
        self.config.dt
    }

    /// Add an aircraft at `pose` moving at `velocity` (m/s, world frame), engines at rest, default
    /// gust seed.
    pub fn add_aircraft(
        &mut self,
        aircraft: impl Into<Arc<Aircraft>>,
        pose: AircraftPose,
        velocity: Vec3,
    ) -> AircraftId {
        self.spawn(aircraft, &Spawn::new(pose).velocity(velocity))
    }

    /// Add an aircraft with every option of [`Spawn`].
    pub fn spawn(&mut self, aircraft: impl Into<Arc<Aircraft>>, spawn: &Spawn) -> AircraftId {
        let aircraft: Arc<Aircraft> = aircraft.into();
        let def = aircraft.def();
        let mass = MassProperties::new(
            convert::array_to_rapier(def.center_of_mass),
            def.mass,
            convert::array_to_rapier(def.inertia),
        );
        let builder = match self.config.role {
            Role::Authority => RigidBodyBuilder::dynamic(),
            Role::Replica => RigidBodyBuilder::kinematic_position_based(),
        };
        let body = builder
            .pose(convert::to_rapier_pose(
                spawn.pose.position,
                spawn.pose.orientation,
            ))
            .linvel(convert::to_rapier_vec(spawn.velocity))
            .angvel(convert::to_rapier_vec(spawn.angular_velocity))
            .additional_mass_properties(mass)
            .can_sleep(false)
            // Bullet CCD is switched on by `step` when the scene has moving bodies.
            .ccd_enabled(false)
            .build();
        let handle = self.bodies.insert(body);
        let groups = InteractionGroups::new(
            AIRCRAFT_GROUP,
            Group::ALL.difference(AIRCRAFT_GROUP),
            InteractionTestMode::And,
        );
        let mut colliders = Vec::with_capacity(def.colliders.len());
        for c in &def.colliders {
            let shape = match c.kind {
                ColliderKind::Cuboid => {
                    let [x, y, z] = c.half_extents;
                    ColliderBuilder::cuboid(x, y, z)
                }
                ColliderKind::Ball => ColliderBuilder::ball(c.radius),
                ColliderKind::Capsule => ColliderBuilder::capsule_z(c.half_height, c.radius),
            };
            let offset = convert::array_to_rapier(c.position);
            let collider = shape
                .translation(offset)
                .mass_properties(massless_at(offset))
                .friction(c.friction)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(c.restitution)
                .restitution_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(groups)
                .solver_groups(groups)
                .build();
            colliders.push(
                self.colliders
                    .insert_with_parent(collider, handle, &mut self.bodies),
            );
        }
        self.bodies[handle].recompute_mass_properties_from_colliders(&self.colliders);
        let index = self.slots.len() as u32;
        let seed = spawn
            .gust_seed
            .unwrap_or_else(|| default_gust_seed(self.config.seed, index));
        let mut flight = FlightBody::with_gust_seed(handle, aircraft.clone(), seed);
        flight.inputs = spawn.inputs;
        if let Some(rpm) = spawn.engine_rpm {
            for e in flight.state_mut().engines.iter_mut() {
                e.rpm = rpm;
            }
        }
        let replica = (self.config.role == Role::Replica).then(|| Replica::new(&aircraft));
        self.slots.push(Some(Slot {
            flight,
            colliders,
            agl: spawn.pose.position.y,
            replica,
            radius: collider_radius(&aircraft),
            colliders_on: true,
            near: true,
        }));
        AircraftId(index)
    }

    /// Add an aircraft trimmed for steady level flight at `airspeed_ms` (calm air) at `position`,
    /// flying toward `heading_deg`: pitch attitude, elevator, throttle and engine RPM from
    /// [`trim::level`] at the altitude `position.y`.
    pub fn spawn_trimmed(
        &mut self,
        aircraft: impl Into<Arc<Aircraft>>,
        position: Vec3,
        heading_deg: Real,
        airspeed_ms: Real,
    ) -> Result<(AircraftId, Trim), Error> {
        let aircraft: Arc<Aircraft> = aircraft.into();
        let t = trim::level(&aircraft, airspeed_ms, position.y)?;
        let pose = AircraftPose::from_attitude(position, heading_deg, t.pitch_deg, 0.0);
        let level_dir = attitude(heading_deg, 0.0, 0.0) * -Vec3::z();
        let spawn = Spawn::new(pose)
            .velocity(level_dir * airspeed_ms)
            .controls(t.controls())
            .engine_rpm(t.rpm);
        Ok((self.spawn(aircraft, &spawn), t))
    }

    /// Remove an aircraft, its body and its colliders. Its id is not reused.
    pub fn remove_aircraft(&mut self, id: AircraftId) -> Result<(), Error> {
        let slot = self
            .slots
            .get_mut(id.0 as usize)
            .and_then(Option::take)
            .ok_or(Error::UnknownAircraft(id))?;
        self.bodies.remove(
            slot.flight.handle(),
            &mut self.islands,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            true,
        );
        Ok(())
    }

    /// The ids of the aircraft in the world, in spawn order.
    pub fn aircraft_ids(&self) -> impl Iterator<Item = AircraftId> + '_ {
        self.slots
            .iter()
            .enumerate()
            .filter(|(_, s)| s.is_some())
            .map(|(i, _)| AircraftId(i as u32))
    }

    /// How many aircraft are in the world.
    pub fn aircraft_count(&self) -> usize {
        self.slots.iter().flatten().count()
    }

    fn slot(&self, id: AircraftId) -> Result<&Slot, Error> {
        self.slots
            .get(id.0 as usize)
            .and_then(Option::as_ref)
            .ok_or(Error::UnknownAircraft(id))
    }

    fn slot_mut(&mut self, id: AircraftId) -> Result<&mut Slot, Error> {
        self.slots
            .get_mut(id.0 as usize)
            .and_then(Option::as_mut)
            .ok_or(Error::UnknownAircraft(id))
    }

    /// An aircraft's flight model (state, last output, inputs).
    pub fn flight(&self, id: AircraftId) -> Result<&FlightBody, Error> {
        self.slot(id).map(|s| &s.flight)
    }

    /// An aircraft's flight model, mutable.
    pub fn flight_mut(&mut self, id: AircraftId) -> Result<&mut FlightBody, Error> {
        self.slot_mut(id).map(|s| &mut s.flight)
    }

    /// An aircraft's instrument signals: computed by the last step on an authority, decoded from
    /// the last [`World::receive_signals`] on a replica.
    pub fn signals(&self, id: AircraftId) -> Result<&Signals, Error> {
        let s = self.slot(id)?;
        Ok(match &s.replica {
            Some(r) => r.signals(),
            None => s.flight.signals(),
        })
    }

    /// Set the stick, pedals, throttle and flap lever for the next steps.
    pub fn set_controls(&mut self, id: AircraftId, controls: ControlInputs) -> Result<(), Error> {
        self.slot_mut(id)?.flight.inputs.controls = controls;
        Ok(())
    }

    /// Set every input (controls, hull health, destroyed, failed engines) for the next steps.
    pub fn set_inputs(&mut self, id: AircraftId, inputs: Inputs) -> Result<(), Error> {
        self.slot_mut(id)?.flight.inputs = inputs;
        Ok(())
    }

    /// The inputs in force.
    pub fn inputs(&self, id: AircraftId) -> Result<Inputs, Error> {
        Ok(self.slot(id)?.flight.inputs)
    }

    /// An aircraft's rigid body handle.
    pub fn body_handle(&self, id: AircraftId) -> Result<RigidBodyHandle, Error> {
        Ok(self.slot(id)?.flight.handle())
    }

    /// The colliders the world attached to an aircraft's body, in the definition's order.
    pub fn aircraft_colliders(&self, id: AircraftId) -> Result<&[ColliderHandle], Error> {
        Ok(&self.slot(id)?.colliders)
    }

    /// An aircraft's rigid body.
    pub fn body(&self, id: AircraftId) -> Result<&RigidBody, Error> {
        let h = self.body_handle(id)?;
        self.bodies.get(h).ok_or(Error::UnknownAircraft(id))
    }

    /// An aircraft's body state in the core's types: origin position, orientation, centre-of-mass
    /// velocity and angular velocity (world frame).
    pub fn body_state(&self, id: AircraftId) -> Result<BodyState, Error> {
        Ok(convert::body_state(self.body(id)?))
    }

    /// Overwrite an aircraft's body state (a teleport, a game master's lift, a fault injection).
    /// No check is made: non-finite values are the guards' job at the next step.
    pub fn set_body_state(&mut self, id: AircraftId, state: &BodyState) -> Result<(), Error> {
        let h = self.body_handle(id)?;
        let b = &mut self.bodies[h];
        b.set_position(
            convert::to_rapier_pose(state.position, state.orientation),
            true,
        );
        b.set_linvel(convert::to_rapier_vec(state.linear_velocity), true);
        b.set_angvel(convert::to_rapier_vec(state.angular_velocity), true);
        Ok(())
    }

    /// The raw AGL the last step measured for this aircraft, m (the `altitudeAGL` signal is the
    /// smoothed one).
    pub fn agl(&self, id: AircraftId) -> Result<Real, Error> {
        Ok(self.slot(id)?.agl)
    }

    /// Height above the scene straight below a world point, m, ignoring every aircraft; up to
    /// [`MAX_AGL_M`].
    pub fn height_above_ground(&self, point: Vec3) -> Real {
        let mut scene = Vec::new();
        scene_colliders(&self.bodies, &self.colliders, &mut scene);
        cast_agl(
            &self.broad_phase,
            &self.narrow_phase,
            &self.bodies,
            &self.colliders,
            &scene,
            self.use_bvh(scene.len()),
            None,
            point,
        )
    }

    /// Whether AGL rays may walk the broad phase: it knows every collider, and the scene is big.
    fn use_bvh(&self, scene_len: usize) -> bool {
        self.synced_colliders == self.colliders.len() && scene_len > AGL_BRUTE_FORCE_MAX_COLLIDERS
    }

    /// Run fixed steps for `frame_dt` seconds of real time (the rest carries over). Returns the
    /// number of steps run.
    pub fn advance(&mut self, frame_dt: Real) -> usize {
        if !(frame_dt.is_finite() && frame_dt > 0.0) {
            return 0;
        }
        self.accumulator += frame_dt;
        let mut n = 0;
        while self.accumulator >= self.config.dt {
            self.accumulator -= self.config.dt;
            self.step();
            n += 1;
        }
        n
    }

    /// One fixed step: [`WorldConfig::substeps`] times the flight models, then rapier.
    pub fn step(&mut self) {
        let h = self.integration_parameters.dt;
        for _ in 0..self.config.substeps {
            let plan = match self.config.role {
                Role::Authority => self.apply_flight_models(h),
                Role::Replica => {
                    for s in self.slots.iter_mut().flatten() {
                        if let Some(r) = s.replica.as_mut() {
                            r.advance(h);
                        }
                    }
                    Plan::default()
                }
            };
            let mut params = self.integration_parameters;
            // rapier's CCD only clamps a body that would hit something within the step; when no
            // aircraft can reach a scene collider, skipping the pass gives the same result.
            if !plan.ccd {
                params.max_ccd_substeps = 0;
            }
            // One solver substep, plus the others for the aircraft near the scene (see
            // `apply_flight_models`).
            if plan.one_substep {
                params.num_solver_iterations = 1;
            }
            self.pipeline.step(
                Vector::new(0.0, -self.config.gravity, 0.0),
                &params,
                &mut self.islands,
                &mut self.broad_phase,
                &mut self.narrow_phase,
                &mut self.bodies,
                &mut self.colliders,
                &mut self.impulse_joints,
                &mut self.multibody_joints,
                &mut self.soft_bodies,
                &mut self.ccd_solver,
                &(),
                &(),
            );
            self.synced_colliders = self.colliders.len();
            self.time += f64::from(h);
        }
        self.steps += 1;
    }

    /// Run every aircraft's flight model for a substep of `h` seconds, and plan the rapier step
    /// that follows.
    ///
    /// rapier solves every body in `num_solver_iterations` substeps (4 by default), for stiff
    /// contacts. A body without contacts gains nothing from them: its velocity ends the step the
    /// same, and in one substep its position takes gravity over the whole step, as it takes the
    /// flight model's impulses (in four, a trimmed aircraft climbed about 3 cm/s). When the world
    /// holds nothing but aircraft bodies, the rapier step is planned with one substep, and each
    /// aircraft that can reach the scene gets the others back as rapier's
    /// `additional_solver_iterations`: an aircraft on the ground is solved exactly as before.
    fn apply_flight_models(&mut self, h: Real) -> Plan {
        let mut scene = std::mem::take(&mut self.scene_buffer);
        let moving_scene = scene_colliders(&self.bodies, &self.colliders, &mut scene);
        let use_bvh = self.use_bvh(scene.len());
        // Bullet CCD (sweeps against dynamic and kinematic bodies) only matters when the scene has
        // some; against fixed colliders rapier sweeps every fast body anyway.
        let bullets = self.config.ccd && moving_scene;
        let lean = self.config.far_colliders == FarColliders::Disable;
        let substeps = self.integration_parameters.num_solver_iterations.max(1);
        let one_substep = substeps > 1 && self.bodies.len() == self.slots.iter().flatten().count();
        let mut aabbs = std::mem::take(&mut self.scene_aabbs);
        aabbs.clear();
        let proximity = if !(self.config.ccd || lean || one_substep) {
            Proximity::Off
        } else if moving_scene {
            Proximity::Always
        } else if !use_bvh && scene.len() <= AGL_BRUTE_FORCE_MAX_COLLIDERS {
            let skin = self.integration_parameters.prediction_distance();
            aabbs.extend(
                scene
                    .iter()
                    .filter_map(|h| self.colliders.get(*h))
                    .map(|c| c.compute_aabb().loosened(skin)),
            );
            Proximity::List
        } else if use_bvh {
            Proximity::BroadPhase
        } else {
            Proximity::Always
        };
        let reaches = |reach: &Aabb, bodies: &RigidBodySet, colliders: &ColliderSet| match proximity
        {
            Proximity::Off => false,
            Proximity::Always => true,
            Proximity::List => aabbs.iter().any(|a| a.intersects(reach)),
            Proximity::BroadPhase => self
                .broad_phase
                .as_query_pipeline(
                    self.narrow_phase.query_dispatcher(),
                    bodies,
                    colliders,
                    agl_filter(None),
                )
                .intersect_aabb_conservative(*reach)
                .next()
                .is_some(),
        };
        let mut ccd = self.config.ccd && proximity == Proximity::Always;
        let g = self.config.gravity.abs();
        for s in self.slots.iter_mut().flatten() {
            let handle = s.flight.handle();
            let Some(b) = self.bodies.get(handle) else {
                s.agl = MAX_AGL_M;
                continue;
            };
            let agl = cast_agl(
                &self.broad_phase,
                &self.narrow_phase,
                &self.bodies,
                &self.colliders,
                &scene,
                use_bvh,
                Some(handle),
                convert::to_core_vec(b.translation()),
            );
            s.agl = agl;
            let mut env = Environment {
                weather: &mut *self.weather,
                agl,
            };
            s.flight.apply(&mut self.bodies, &mut env, h);
            let b = &mut self.bodies[handle];
            if b.is_ccd_enabled() != bullets {
                b.enable_ccd(bullets);
            }
            if proximity != Proximity::Off {
                // Near from a little before the aircraft can reach the scene, far again only well
                // clear of it, so that its colliders do not flicker at the boundary.
                let margin = if s.near { FAR_MARGIN_M } else { NEAR_MARGIN_M };
                s.near = reaches(
                    &reach_aabb(&self.bodies[handle], s.radius, g, h, margin),
                    &self.bodies,
                    &self.colliders,
                );
            }
            let on = s.near || !lean;
            if on != s.colliders_on {
                s.colliders_on = on;
                for c in &s.colliders {
                    if let Some(c) = self.colliders.get_mut(*c) {
                        c.set_enabled(on);
                    }
                }
            }
            let extra = if one_substep && s.near {
                substeps - 1
            } else {
                0
            };
            let b = &mut self.bodies[handle];
            if b.additional_solver_iterations() != extra {
                b.set_additional_solver_iterations(extra);
            }
            // An aircraft that is not near is too far from the scene for CCD to matter.
            if self.config.ccd && !ccd && s.near {
                ccd = reaches(
                    &reach_aabb(&self.bodies[handle], s.radius, g, h, CCD_MARGIN_M),
                    &self.bodies,
                    &self.colliders,
                );
            }
        }
        self.scene_buffer = scene;
        self.scene_aabbs = aabbs;
        Plan { ccd, one_substep }
    }

    /// Encode an aircraft's signals for the replicas ([`Signals::encode`]); `out` is cleared first.
    pub fn encode_signals(&self, id: AircraftId, out: &mut Vec<u8>) -> Result<(), Error> {
        self.signals(id)?.encode(out);
        Ok(())
    }

    /// On a replica: take the authority's encoded signals for this aircraft. Propeller angles keep
    /// advancing locally.
    pub fn receive_signals(&mut self, id: AircraftId, bytes: &[u8]) -> Result<(), Error> {
        let slot = self.slot_mut(id)?;
        let aircraft = slot.flight.aircraft().clone();
        slot.replica
            .get_or_insert_with(|| Replica::new(&aircraft))
            .receive(bytes)
    }

    /// On a replica: where the authority says the aircraft is. The kinematic body moves there during
    /// the next step; `velocity` (m/s) is kept for the record.
    pub fn set_replicated_pose(
        &mut self,
        id: AircraftId,
        pose: AircraftPose,
        velocity: Vec3,
    ) -> Result<(), Error> {
        let h = self.body_handle(id)?;
        let b = &mut self.bodies[h];
        let p = convert::to_rapier_pose(pose.position, pose.orientation);
        if b.is_kinematic() {
            b.set_next_kinematic_position(p);
        } else {
            b.set_position(p, true);
            b.set_linvel(convert::to_rapier_vec(velocity), true);
        }
        Ok(())
    }

    /// Debug-draw lines of one aircraft (see [`crate::debug`]), appended to `out`.
    pub fn debug_lines(&self, id: AircraftId, out: &mut Vec<DebugLine>) -> Result<(), Error> {
        let s = self.slot(id)?;
        let body = self.body(id)?;
        debug::flight_lines(&s.flight, body, out);
        Ok(())
    }

    /// Capture the exact state: rapier's sets, islands, broad and narrow phase, CCD, every flight
    /// model, the time and the step count. The weather source is not included: a stateful source
    /// must be restored by its owner.
    pub fn snapshot(&self) -> WorldSnapshot {
        WorldSnapshot::capture(self)
    }

    /// Return to a [`WorldSnapshot`] of this world: the run continues bit-identically.
    pub fn restore(&mut self, snapshot: &WorldSnapshot) {
        snapshot.apply(self);
        self.pipeline = PhysicsPipeline::new();
    }

    /// A hash of every aircraft's body state and signals, bit for bit: equal digests mean equal
    /// runs (FNV-1a, 64 bits).
    pub fn digest(&self) -> u64 {
        let mut h = Fnv::default();
        h.u64(self.steps);
        for s in self.slots.iter().flatten() {
            if let Some(b) = self.bodies.get(s.flight.handle()) {
                let p = b.position();
                for x in [
                    p.translation.x,
                    p.translation.y,
                    p.translation.z,
                    p.rotation.x,
                    p.rotation.y,
                    p.rotation.z,
                    p.rotation.w,
                ] {
                    h.f32(x);
                }
                for v in [b.linvel(), b.angvel()] {
                    h.f32(v.x);
                    h.f32(v.y);
                    h.f32(v.z);
                }
            }
            let sig = match &s.replica {
                Some(r) => r.signals(),
                None => s.flight.signals(),
            };
            for v in sig.values() {
                h.f32(v);
            }
            for e in &s.flight.state().engines {
                h.f32(e.rpm);
            }
        }
        h.0
    }
}

/// Scenes with at most this many colliders are ray-cast collider by collider, which is faster than
/// walking a broad phase full of aircraft colliders and gives the same answer.
pub const AGL_BRUTE_FORCE_MAX_COLLIDERS: usize = 32;

/// The query filter of the AGL rays: everything but the aircraft group (and the excluded body).
fn agl_filter(exclude: Option<RigidBodyHandle>) -> QueryFilter<'static> {
    QueryFilter {
        groups: Some(InteractionGroups::new(
            AIRCRAFT_GROUP,
            Group::ALL.difference(AIRCRAFT_GROUP),
            InteractionTestMode::And,
        )),
        exclude_rigid_body: exclude,
        ..Default::default()
    }
}

/// Fill `out` with the enabled scene colliders: those an AGL ray may hit. Returns whether any of
/// them is attached to a dynamic or kinematic body.
fn scene_colliders(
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

/// What a rapier step needs, decided by [`World::apply_flight_models`].
#[derive(Clone, Copy)]
struct Plan {
    /// Run rapier's CCD.
    ccd: bool,
    /// One solver substep (aircraft near the scene get the others back).
    one_substep: bool,
}

impl Default for Plan {
    fn default() -> Self {
        Self {
            ccd: true,
            one_substep: false,
        }
    }
}

/// How [`World::step`] tells whether an aircraft can reach the scene (for CCD and
/// [`FarColliders::Disable`]).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Proximity {
    /// Nobody asks.
    Off,
    /// Every step (a moving scene, or a big scene the broad phase does not know yet).
    Always,
    /// When an aircraft's reach meets one of a few scene colliders' boxes.
    List,
    /// When an aircraft's reach meets a scene collider in the broad phase.
    BroadPhase,
}

/// Extra room around an aircraft's reach in the CCD proximity test, m.
const CCD_MARGIN_M: Real = 1.0;
/// Extra room around an aircraft's reach that makes it near the scene (colliders on with
/// [`FarColliders::Disable`], all solver substeps), m: more than [`CCD_MARGIN_M`], so that CCD
/// always has the colliders.
const NEAR_MARGIN_M: Real = 2.0;
/// Extra room around an aircraft's reach that must be clear of the scene for a near aircraft to be
/// far again, m.
const FAR_MARGIN_M: Real = 10.0;

/// A box holding every point of a body's colliders during the next rapier step of `h` seconds,
/// with room to spare: the sphere of `radius` about the centre of mass, moved by the velocity (and
/// gravity `g`) and swept by the rotation, twice over, then grown by `margin`.
fn reach_aabb(body: &RigidBody, radius: Real, g: Real, h: Real, margin: Real) -> Aabb {
    let motion = (body.linvel().length() + g * h) * h + body.angvel().length() * radius * h;
    let r = radius + 2.0 * motion + margin;
    let c = body.center_of_mass();
    Aabb::new(c - Vector::splat(r), c + Vector::splat(r))
}

/// Mass properties of no mass for a collider at `offset` in its body: once rapier moves them to the
/// body frame they are exactly zero, so rapier's sum over the colliders skips them and the body's
/// mass properties are exactly the definition's, whether the colliders are enabled or not. (A
/// collider of density 0 has zero mass but a centre of mass at `offset`; rapier's sum then runs the
/// definition's inertia through an eigen-decomposition, a last-bit rounding that would also differ
/// with the colliders off, [`FarColliders::Disable`].)
fn massless_at(offset: Vector) -> MassProperties {
    MassProperties {
        local_com: -offset,
        ..MassProperties::default()
    }
}

/// The radius of a sphere about the centre of mass that holds every collider of `aircraft`, m.
fn collider_radius(aircraft: &Aircraft) -> Real {
    let def = aircraft.def();
    let com = convert::array_to_rapier(def.center_of_mass);
    def.colliders
        .iter()
        .map(|c| {
            let extent = match c.kind {
                ColliderKind::Ball => c.radius,
                ColliderKind::Cuboid => convert::array_to_rapier(c.half_extents).length(),
                ColliderKind::Capsule => c.half_height + c.radius,
            };
            (convert::array_to_rapier(c.position) - com).length() + extent
        })
        .fold(0.0, Real::max)
}

/// The AGL ray: straight down from `from`, up to [`MAX_AGL_M`], into the scene colliders only.
///
/// `scene` lists the scene colliders ([`scene_colliders`]). With `use_bvh` the ray walks the broad
/// phase; otherwise it tests the listed colliders one by one: that is the only correct way when
/// colliders were added since the last rapier step (the broad phase does not know them yet), and
/// the faster one for a small scene.
#[allow(clippy::too_many_arguments)]
fn cast_agl(
    broad_phase: &BroadPhaseBvh,
    narrow_phase: &NarrowPhase,
    bodies: &RigidBodySet,
    colliders: &ColliderSet,
    scene: &[ColliderHandle],
    use_bvh: bool,
    exclude: Option<RigidBodyHandle>,
    from: Vec3,
) -> Real {
    if !math::is_finite_vec(&from) {
        return MAX_AGL_M;
    }
    let ray = Ray::new(convert::to_rapier_vec(from), Vector::new(0.0, -1.0, 0.0));
    if !use_bvh {
        return scene
            .iter()
            .filter_map(|h| colliders.get(*h))
            .filter(|c| exclude.is_none() || c.parent() != exclude)
            .filter_map(|c| c.shape().cast_ray(c.position(), &ray, MAX_AGL_M, true))
            .fold(MAX_AGL_M, Real::min);
    }
    let qp = broad_phase.as_query_pipeline(
        narrow_phase.query_dispatcher(),
        bodies,
        colliders,
        agl_filter(exclude),
    );
    match qp.cast_ray(&ray, MAX_AGL_M, true) {
        Some((_, toi)) => toi,
        None => MAX_AGL_M,
    }
}

/// FNV-1a over the bits of floats.
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn u64(&mut self, x: u64) {
        for b in x.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn f32(&mut self, x: Real) {
        self.u64(u64::from(x.to_bits()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worlds_and_snapshots_can_move_between_threads() {
        fn send<T: Send>() {}
        send::<World>();
        send::<crate::WorldSnapshot>();
        send::<FlightBody>();
    }

    #[test]
    fn attitude_matches_the_signal_conventions() {
        let q = attitude(90.0, 10.0, 20.0);
        let fwd = q * -Vec3::z();
        let right = q * Vec3::x();
        let up = q * Vec3::y();
        assert!((math::deg(math::atan2(fwd.x, -fwd.z)) - 90.0).abs() < 1e-4);
        assert!((math::deg(math::asin(fwd.y)) - 10.0).abs() < 1e-4);
        assert!((math::deg(math::atan2(-right.y, up.y)) - 20.0).abs() < 1e-4);
    }
}
