//! [`FlightBody`]: the core's flight model attached to one rapier rigid body.
//!
//! Call [`FlightBody::apply`] once before every rapier step. It runs, in this order:
//!
//! 1. **Read** the body: origin position, orientation, the centre of mass' velocity, the angular
//!    velocity (world frame).
//! 2. **Guards** ([`pfc_core::guards`]), on the body itself: a broken state (NaN, |v| > 10⁶ m/s)
//!    zeroes both velocities with `set_linvel`/`set_angvel` and ends the tick; a non-finite
//!    position or orientation also restores the last good pose. A spike above 600 m/s or 40 rad/s is
//!    clamped and written back.
//! 3. **Wind**: the core samples the weather source (2 Hz) and adds gusts.
//! 4. **Surfaces**: each panel's impulse `F·dt` (N·s) with `apply_impulse_at_point` at the panel's
//!    world position, so a tail pitches and a wingtip rolls.
//! 5. **Fuselage drag** at the centre of mass and **thrust** at each engine's mount (the centre of
//!    mass where none is given), also with `apply_impulse_at_point`; then the Khan & Nahon pitching
//!    couples with `apply_torque_impulse`.
//! 6. **Angular damping**: the body's angular velocity is multiplied by the core's damping factor.
//! 7. **Signals** are published in [`FlightBody::signals`].
//!
//! Impulses change the velocity at once and never pile up between steps, unlike rapier's
//! persistent `add_force`. The body must have valid mass properties before the first step (see
//! [`crate::world`] for how the [`crate::World`] ensures it), must not sleep (`can_sleep(false)`),
//! and rapier's 400 m/s speed cap should be lifted (`normalized_max_linear_velocity = Real::MAX`)
//! so that the guards, not the solver, set the limits.

use std::sync::Arc;

use pfc_core::aircraft::Aircraft;
use pfc_core::guards::{MAX_ANGULAR_SPEED, ResetReason, clamp_length};
use pfc_core::math::{Real, Vec3};
use pfc_core::model::{self, Environment, Inputs, Output, State};
use pfc_core::signals::Signals;
use rapier3d::math::{Pose, Vector};
use rapier3d::prelude::{RigidBodyHandle, RigidBodySet};

use crate::convert;

/// A flight model driving one rapier rigid body.
#[derive(Clone, Debug)]
pub struct FlightBody {
    handle: RigidBodyHandle,
    aircraft: Arc<Aircraft>,
    state: State,
    output: Output,
    /// What the pilot commands; read by every [`FlightBody::apply`].
    pub inputs: Inputs,
    last_good_pose: Option<Pose>,
}

impl FlightBody {
    /// A flight model for the body `handle`, at rest: RPM 0, flaps up, no gust phase offset.
    pub fn new(handle: RigidBodyHandle, aircraft: impl Into<Arc<Aircraft>>) -> Self {
        Self::with_gust_seed(handle, aircraft, 0.0)
    }

    /// The same with a gust phase offset (rad), so that many aircraft do not gust in lockstep.
    pub fn with_gust_seed(
        handle: RigidBodyHandle,
        aircraft: impl Into<Arc<Aircraft>>,
        gust_seed: Real,
    ) -> Self {
        let aircraft = aircraft.into();
        Self {
            handle,
            state: State::with_gust_seed(&aircraft, gust_seed),
            output: Output::new(&aircraft),
            aircraft,
            inputs: Inputs::default(),
            last_good_pose: None,
        }
    }

    /// The rigid body this model drives.
    pub fn handle(&self) -> RigidBodyHandle {
        self.handle
    }

    /// The aircraft.
    pub fn aircraft(&self) -> &Arc<Aircraft> {
        &self.aircraft
    }

    /// The model's state (engines, wind, smoothed signals, time).
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The model's state, to set engine RPM, flap angle or the gust seed directly.
    pub fn state_mut(&mut self) -> &mut State {
        &mut self.state
    }

    /// What the last [`FlightBody::apply`] computed: impulses, thrust, wind, guard report, per-panel
    /// debug data.
    pub fn output(&self) -> &Output {
        &self.output
    }

    /// The instrument signals published by the last tick.
    pub fn signals(&self) -> &Signals {
        &self.state.signals
    }

    /// Run one tick of `dt` seconds on the body and apply its impulses (see the [module](self)
    /// docs for the order). `env.agl` is the raw height above ground, m.
    ///
    /// Returns `None`, and does nothing, when the body is not in `bodies`.
    pub fn apply(
        &mut self,
        bodies: &mut RigidBodySet,
        env: &mut Environment<'_>,
        dt: Real,
    ) -> Option<&Output> {
        let body = bodies.get_mut(self.handle)?;
        // 1. Read.
        let state = convert::body_state(body);
        model::step(
            &self.aircraft,
            &mut self.state,
            &state,
            &self.inputs,
            env,
            dt,
            &mut self.output,
        );
        let out = &self.output;
        // 2. Guards, written back to the body.
        if let Some(reason) = out.guard.reset {
            if matches!(
                reason,
                ResetReason::NonFinitePosition | ResetReason::NonFiniteOrientation
            ) {
                let pose = self.last_good_pose.unwrap_or(Pose::IDENTITY);
                body.set_position(pose, true);
            }
            body.set_linvel(Vector::ZERO, true);
            body.set_angvel(Vector::ZERO, true);
            return Some(out);
        }
        if out.guard.velocity_changed() {
            body.set_linvel(convert::to_rapier_vec(out.linear_velocity), true);
            let (w, _) = clamp_length(state.angular_velocity, MAX_ANGULAR_SPEED);
            body.set_angvel(convert::to_rapier_vec(w), true);
        }
        self.last_good_pose = Some(*body.position());
        // 3. The wind was sampled by the core. 4. and 5. Impulses at their points (exact zeros, e.g.
        // a panel below 0.1 m/s or an engine at idle, are skipped).
        for imp in &out.impulses {
            if imp.impulse != Vec3::zeros() {
                body.apply_impulse_at_point(
                    convert::to_rapier_vec(imp.impulse),
                    convert::to_rapier_vec(imp.point),
                    true,
                );
            }
        }
        if out.torque_impulse != Vec3::zeros() {
            body.apply_torque_impulse(convert::to_rapier_vec(out.torque_impulse), true);
        }
        // 6. Angular damping.
        let k = out.damping_multiplier;
        if k != 1.0 {
            body.set_angvel(body.angvel() * k, true);
        }
        // 7. Signals: already in `self.state.signals`.
        Some(out)
    }
}
