//! [`WorldSnapshot`]: the exact state of a [`World`], to restore and replay bit-identically.
//!
//! A snapshot holds clones of rapier's body, collider and joint sets, the island manager, the broad
//! phase, the narrow phase (contact manifolds and their warm-start impulses), the CCD solver and the
//! integration parameters, plus every aircraft's flight model (engines, wind and gust clocks,
//! smoothed signals, inputs, last good pose), the time, the step count and the
//! [`World::advance`] accumulator.
//!
//! Not included: the weather source (a [`pfc_core::wind::WeatherSource`] may hold state the world
//! cannot clone; a stateless one such as [`pfc_core::wind::ConstantWind`] needs nothing) and
//! rapier's `PhysicsPipeline`, which only holds per-step workspace (restore gives the world a fresh
//! one).

use rapier3d::prelude::*;

use crate::world::{Slot, World};

/// The exact state of a [`World`] at one instant (see the [module](self) docs).
#[derive(Clone)]
pub struct WorldSnapshot {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd_solver: CCDSolver,
    integration_parameters: IntegrationParameters,
    slots: Vec<Option<Slot>>,
    time: f64,
    steps: u64,
    accumulator: f32,
    synced_colliders: usize,
}

impl WorldSnapshot {
    pub(crate) fn capture(w: &World) -> Self {
        Self {
            bodies: w.bodies.clone(),
            colliders: w.colliders.clone(),
            islands: w.islands.clone(),
            broad_phase: w.broad_phase.clone(),
            narrow_phase: w.narrow_phase.clone(),
            impulse_joints: w.impulse_joints.clone(),
            multibody_joints: w.multibody_joints.clone(),
            soft_bodies: w.soft_bodies.clone(),
            ccd_solver: w.ccd_solver.clone(),
            integration_parameters: w.integration_parameters,
            slots: w.slots.clone(),
            time: w.time,
            steps: w.steps,
            accumulator: w.accumulator,
            synced_colliders: w.synced_colliders,
        }
    }

    pub(crate) fn apply(&self, w: &mut World) {
        w.bodies = self.bodies.clone();
        w.colliders = self.colliders.clone();
        w.islands = self.islands.clone();
        w.broad_phase = self.broad_phase.clone();
        w.narrow_phase = self.narrow_phase.clone();
        w.impulse_joints = self.impulse_joints.clone();
        w.multibody_joints = self.multibody_joints.clone();
        w.soft_bodies = self.soft_bodies.clone();
        w.ccd_solver = self.ccd_solver.clone();
        w.integration_parameters = self.integration_parameters;
        w.slots = self.slots.clone();
        w.time = self.time;
        w.steps = self.steps;
        w.accumulator = self.accumulator;
        w.synced_colliders = self.synced_colliders;
    }

    /// Simulation time of the snapshot, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Fixed steps taken when the snapshot was made.
    pub fn steps(&self) -> u64 {
        self.steps
    }
}
