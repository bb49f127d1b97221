//! The [`World`] struct, its per-aircraft [`Slot`]s, its construction and its accessors.
//!
//! The other files of `world/` add their own `impl World` blocks on top of this one.

use pfc_core::contact::ContactReport;
use pfc_core::controls::ControlInputs;
use pfc_core::math::{Real, Vec3};
use pfc_core::model::{BodyState, Inputs};
use pfc_core::signals::Signals;
use pfc_core::wind::{ConstantWind, WeatherSource};
use rapier3d::prelude::*;

use super::agl_cache::AglCache;
use super::config::{
    GROUND_FRICTION, GROUND_HALF_EXTENT_M, GROUND_HALF_THICKNESS_M, Ground, WorldConfig,
};
use super::free_flight::FreeMove;
use super::spawn::AircraftPose;
use crate::body::FlightBody;
use crate::convert;
use crate::debug::{self, DebugLine};
use crate::error::Error;
use crate::id::AircraftId;
use crate::replica::Replica;

/// One aircraft in a world.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Slot {
    pub(crate) flight: FlightBody,
    pub(crate) colliders: Vec<ColliderHandle>,
    pub(crate) agl: Real,
    /// What the last AGL ray certified, so that the next ticks need none ([`super::agl_cache`]).
    /// Not saved: the cached AGL has the ray's bits, so a restored aircraft that casts once more
    /// flies the same.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(crate) agl_cache: Option<AglCache>,
    pub(crate) replica: Option<Replica>,
    /// Radius of a sphere about the centre of mass that holds every collider, m.
    pub(crate) radius: Real,
    /// Radius of a sphere about the centre of mass that holds every wheel's strut ray, m: where
    /// it meets no scene collider's box, the strut rays are not cast (they could hit nothing).
    pub(crate) gear_reach: Real,
    /// Whether the aircraft's colliders are enabled (see [`FarColliders`]).
    pub(crate) colliders_on: bool,
    /// Whether the aircraft may reach the scene soon (see `World::apply_flight_models`).
    pub(crate) near: bool,
    /// The aircraft's own steady wind, m/s (world frame), added to every reading of the weather
    /// source ([`World::set_aircraft_wind`]).
    pub(crate) wind: Vec3,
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
    pub(crate) pipeline: PhysicsPipeline,
    pub(crate) config: WorldConfig,
    pub(crate) weather: Box<dyn WeatherSource + Send>,
    pub(crate) slots: Vec<Option<Slot>>,
    pub(crate) time: f64,
    pub(crate) steps: u64,
    pub(crate) accumulator: Real,
    pub(crate) ground: Option<ColliderHandle>,
    pub(crate) scene_buffer: Vec<ColliderHandle>,
    pub(crate) scene_aabbs: Vec<Aabb>,
    /// The moves of a free-flight step, checked before any is written (`free_flight.rs`).
    pub(crate) free_moves: Vec<FreeMove>,
    /// Substeps flown without rapier's pipeline ([`World::free_substeps`]).
    pub(crate) free_substeps: u64,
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
            free_moves: Vec::new(),
            free_substeps: 0,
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

    /// How many substeps this world flew without rapier's pipeline, every aircraft free
    /// ([`WorldConfig::free_flight`]), since it was built: a diagnostic, not part of snapshots
    /// (a restore leaves it as it is).
    pub fn free_substeps(&self) -> u64 {
        self.free_substeps
    }

    /// The fixed step, s.
    pub fn dt(&self) -> Real {
        self.config.dt
    }

    // The look-ups below build their error only on the error path: `ok_or(Error::..)` built
    // one and dropped it (out of line: `Error` holds strings) on every call, which a Fleet makes
    // three times per aircraft-step (about 60 instructions in all, callgrind).
    pub(crate) fn slot(&self, id: AircraftId) -> Result<&Slot, Error> {
        match self.slots.get(id.0 as usize) {
            Some(Some(s)) => Ok(s),
            _ => Err(Error::UnknownAircraft(id)),
        }
    }

    pub(crate) fn slot_mut(&mut self, id: AircraftId) -> Result<&mut Slot, Error> {
        match self.slots.get_mut(id.0 as usize) {
            Some(Some(s)) => Ok(s),
            _ => Err(Error::UnknownAircraft(id)),
        }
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

    /// An aircraft's contacts after the last step: which wheels and colliders touch the scene, its
    /// first touchdown, its crash ([`pfc_core::contact`]). An authority observes them after each
    /// rapier substep; on a replica they stay empty (the `weightOnWheels` and `crashed` signals
    /// come from the authority).
    pub fn contacts(&self, id: AircraftId) -> Result<&ContactReport, Error> {
        Ok(self.slot(id)?.flight.contacts())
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
        match self.bodies.get(h) {
            Some(b) => Ok(b),
            None => Err(Error::UnknownAircraft(id)),
        }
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
}
