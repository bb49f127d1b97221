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

impl World {
    /// Capture the exact state: rapier's sets, islands, broad and narrow phase, CCD, every flight
    /// model, the time and the step count. The weather source is not included: a stateful source
    /// must be restored by its owner.
    pub fn snapshot(&self) -> WorldSnapshot {
        // Every field is named, so that a new one does not compile until it is saved or said not
        // to be.
        let World {
            bodies,
            colliders,
            islands,
            broad_phase,
            narrow_phase,
            impulse_joints,
            multibody_joints,
            soft_bodies,
            ccd_solver,
            integration_parameters,
            // Per-step workspace only: restore gives the world a fresh one.
            pipeline: _,
            // Fixed when the world is built: a snapshot restores into the world it came from.
            config: _,
            // Not clonable in general: a stateful source is restored by its owner.
            weather: _,
            slots,
            time,
            steps,
            accumulator,
            // Fixed when the world is built (the default ground's handle).
            ground: _,
            // Scratch buffers, refilled every step.
            scene_buffer: _,
            scene_aabbs: _,
            synced_colliders,
        } = self;
        WorldSnapshot {
            bodies: bodies.clone(),
            colliders: colliders.clone(),
            islands: islands.clone(),
            broad_phase: broad_phase.clone(),
            narrow_phase: narrow_phase.clone(),
            impulse_joints: impulse_joints.clone(),
            multibody_joints: multibody_joints.clone(),
            soft_bodies: soft_bodies.clone(),
            ccd_solver: ccd_solver.clone(),
            integration_parameters: *integration_parameters,
            slots: slots.clone(),
            time: *time,
            steps: *steps,
            accumulator: *accumulator,
            synced_colliders: *synced_colliders,
        }
    }

    /// Return to a [`WorldSnapshot`] of this world: the run continues bit-identically.
    pub fn restore(&mut self, snapshot: &WorldSnapshot) {
        let WorldSnapshot {
            bodies,
            colliders,
            islands,
            broad_phase,
            narrow_phase,
            impulse_joints,
            multibody_joints,
            soft_bodies,
            ccd_solver,
            integration_parameters,
            slots,
            time,
            steps,
            accumulator,
            synced_colliders,
        } = snapshot;
        // Every field is named, so that a new one does not compile until it is restored or said
        // not to be.
        let World {
            bodies: w_bodies,
            colliders: w_colliders,
            islands: w_islands,
            broad_phase: w_broad_phase,
            narrow_phase: w_narrow_phase,
            impulse_joints: w_impulse_joints,
            multibody_joints: w_multibody_joints,
            soft_bodies: w_soft_bodies,
            ccd_solver: w_ccd_solver,
            integration_parameters: w_integration_parameters,
            pipeline: w_pipeline,
            // Kept: fixed when the world is built.
            config: _,
            // Kept: a stateful source is restored by its owner.
            weather: _,
            slots: w_slots,
            time: w_time,
            steps: w_steps,
            accumulator: w_accumulator,
            // Kept: fixed when the world is built.
            ground: _,
            // Kept: scratch buffers, refilled every step.
            scene_buffer: _,
            scene_aabbs: _,
            synced_colliders: w_synced_colliders,
        } = self;
        // Whole new values, as cloned (not `clone_from`, which could keep a map's old layout).
        *w_bodies = bodies.clone();
        *w_colliders = colliders.clone();
        *w_islands = islands.clone();
        *w_broad_phase = broad_phase.clone();
        *w_narrow_phase = narrow_phase.clone();
        *w_impulse_joints = impulse_joints.clone();
        *w_multibody_joints = multibody_joints.clone();
        *w_soft_bodies = soft_bodies.clone();
        *w_ccd_solver = ccd_solver.clone();
        *w_integration_parameters = *integration_parameters;
        // Per-step workspace only: a fresh one.
        *w_pipeline = PhysicsPipeline::new();
        *w_slots = slots.clone();
        *w_time = *time;
        *w_steps = *steps;
        *w_accumulator = *accumulator;
        *w_synced_colliders = *synced_colliders;
    }
}

impl WorldSnapshot {
    /// Simulation time of the snapshot, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Fixed steps taken when the snapshot was made.
    pub fn steps(&self) -> u64 {
        self.steps
    }
}
