//! [`FlightBody`]: the core's flight model attached to one rapier rigid body.
//!
//! Call [`FlightBody::apply`] once before every rapier step. It runs, in this order:
//!
//! 1. **Read** the body: origin position, orientation, the centre of mass' velocity, the angular
//!    velocity (world frame).
//! 2. **Guards** ([`pfc_core::guards`]), on the body itself: a broken state (NaN, |v| > 10⁶ m/s)
//!    zeroes both velocities with `set_linvel`/`set_angvel` and ends the tick; a non-finite
//!    position or orientation also restores the last good pose. A spike above 600 m/s or 40 rad/s is
//!    clamped and written back, and so is an orientation the guard renormalized.
//! 3. **Wind**: the core samples the weather source (2 Hz) and adds gusts.
//! 4. **Surfaces**: each panel's impulse `F·dt` (N·s) at the panel's world position, so a tail
//!    pitches and a wingtip rolls.
//! 5. **Fuselage drag** at the centre of mass and **thrust** at each engine's mount (the centre of
//!    mass where none is given), also at their points; then the pure couples (the Khan & Nahon
//!    pitching moments, a propeller engine's reaction and gyroscopic torques) with
//!    `apply_torque_impulse`. How the impulses at points reach the body is the
//!    [`ImpulseMode`] (below).
//! 6. **Angular damping**: the body's angular velocity is multiplied by the core's damping factor.
//! 7. **Signals** are published in [`FlightBody::signals`].
//!
//! An aircraft with `[[gear]]` also needs [`FlightBody::apply_gear`] after `apply`, before the
//! same rapier step: it casts one ray per wheel into the scene, so it takes the colliders too
//! ([`crate::gear`]). After the rapier step, [`FlightBody::observe_contacts`] reads what touched
//! the ground into [`FlightBody::contacts`] ([`crate::contact`]: touchdown and crash events).
//!
//! # Per point or summed
//!
//! rapier's `apply_impulse_at_point(j, p)` adds `j/m` to the linear velocity and
//! `I⁻¹·((p − c) × j)` to the angular velocity, `c` the centre of mass. Both are linear in `j`, so
//! a tick's impulses at points can be summed first: one linear impulse `J = Σ jᵢ` and one angular
//! impulse `L = Σ (pᵢ − c) × jᵢ` (plus the pure couples), applied once with `apply_impulse` and
//! `apply_torque_impulse`. That is the same physics; only the rounding differs (the sum is taken
//! before the division by the mass instead of after), a few ulps of the velocity change.
//! [`ImpulseMode::PerPoint`] makes one rapier call per impulse, [`ImpulseMode::Summed`] one pair
//! per tick. A [`FlightBody::new`] starts per point (rapier's own form, for a body of your own);
//! every aircraft of a [`crate::World`] starts summed, or as [`crate::WorldConfig::impulse_mode`]
//! says. Choose with [`FlightBody::set_impulse_mode`] (for an aircraft of a world, through
//! `World::flight_mut`). Either works on any rapier body.
//!
//! Impulses change the velocity at once and never pile up between steps, unlike rapier's
//! persistent `add_force`.
//!
//! # What the body needs
//!
//! [`crate::scene::insert_aircraft`] builds a body that has all of it (and [`crate::World`] uses
//! it); a body of your own must have:
//!
//! - **The definition's mass properties**, computed before the first step: rapier computes a
//!   body's mass during a step, so impulses applied to a new body before its first step are lost
//!   unless `recompute_mass_properties_from_colliders` ran; and colliders of rapier's default
//!   density add their own mass (the trainer's give a 5.9 kg aircraft that tumbles at the speed
//!   cap). In debug builds [`FlightBody::apply`] panics when the body's mass is zero or more than
//!   [`MASS_TOLERANCE`] off the definition's; [`FlightBody::check_mass`] is the same check as a
//!   `Result`, for release builds.
//! - **No sleeping** (`can_sleep(false)`): a sleeping body ignores impulses.
//! - **rapier's 400 m/s speed cap lifted** and **one solver substep** in flight:
//!   [`crate::scene::integration_parameters`] says why.

use std::sync::Arc;

use pfc_core::aircraft::Aircraft;
use pfc_core::contact::ContactReport;
use pfc_core::gear::WheelState;
use pfc_core::guards::guard_orientation;
use pfc_core::math::{Real, Vec3, is_finite_vec};
use pfc_core::model::{self, Environment, Inputs, Output, State};
use pfc_core::signals::Signals;
use pfc_core::trim::Trim;
use rapier3d::math::{Pose, Vector};
use rapier3d::prelude::{RigidBody, RigidBodyHandle, RigidBodySet};

use crate::convert;

/// How far a flown body's mass may be from the definition's, as a fraction (1 %): the World's
/// bodies carry the definition's mass exactly; a body off by more has colliders that add mass of
/// their own (rapier's default density) or mass properties of another aircraft, and flies wrong.
pub const MASS_TOLERANCE: Real = 0.01;

/// A rigid body whose mass does not fit its aircraft ([`FlightBody::check_mass`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassMismatch {
    /// The definition's mass, kg.
    pub definition_kg: Real,
    /// The rigid body's mass, kg (0 before rapier computed it).
    pub body_kg: Real,
}

impl std::fmt::Display for MassMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.body_kg == 0.0 {
            write!(
                f,
                "the rigid body's mass is 0: its mass properties were not computed yet, so \
                 impulses before the first step would be lost (call \
                 `recompute_mass_properties_from_colliders` after inserting its colliders, or use \
                 pfc_rapier::scene::insert_aircraft)"
            )
        } else {
            write!(
                f,
                "the rigid body's mass is {} kg, the aircraft's {} kg (more than {} % apart): give \
                 the body the definition's mass properties and massless colliders \
                 (pfc_rapier::scene::insert_aircraft does)",
                self.body_kg,
                self.definition_kg,
                MASS_TOLERANCE * 100.0
            )
        }
    }
}

impl std::error::Error for MassMismatch {}

/// How [`FlightBody::apply`] hands the tick's impulses at points to rapier (see the
/// [module](self) docs: the same physics, rounded differently).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ImpulseMode {
    /// One `apply_impulse_at_point` per panel, engine and the fuselage drag, then the pure
    /// couples with `apply_torque_impulse`. The default of a [`FlightBody`] made with
    /// [`FlightBody::new`] (rapier's own call for a force at a point, on a body of your own).
    #[default]
    PerPoint,
    /// The impulses summed about the body's centre of mass first: one `apply_impulse` (N·s) and
    /// one `apply_torque_impulse` (N·m·s, the couples included) per tick. The default of every
    /// aircraft of a [`crate::World`] ([`crate::WorldConfig::impulse_mode`]), and so of
    /// `pfc.Sim` and `pfc.Fleet`: about 740 instructions fewer per aircraft-step.
    Summed,
}

/// A flight model driving one rapier rigid body.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FlightBody {
    handle: RigidBodyHandle,
    /// Saved as its definition and validated again on load (see [`crate::snapshot`]).
    #[cfg_attr(feature = "serde", serde(with = "crate::snapshot::shared_aircraft"))]
    pub(crate) aircraft: Arc<Aircraft>,
    pub(crate) state: State,
    output: Output,
    /// What the pilot commands; read by every [`FlightBody::apply`].
    pub inputs: Inputs,
    last_good_pose: Option<Pose>,
    /// What each wheel did in the last [`FlightBody::apply_gear`] (see [`crate::gear`]).
    pub(crate) gear: Vec<WheelState>,
    /// Workspace of [`FlightBody::apply_gear`]: the body each wheel's ray hit.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(crate) gear_grounds: Vec<Option<RigidBodyHandle>>,
    /// What touched in the last [`FlightBody::observe_contacts`], the touchdown and the crash
    /// (see [`crate::contact`]).
    pub(crate) contacts: ContactReport,
    /// How the impulses reach the body. Saved in snapshots (format 4 on): it decides the
    /// rounding of every tick, so a restored run needs it to continue bit-identically.
    impulse_mode: ImpulseMode,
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
        let aircraft: Arc<Aircraft> = aircraft.into();
        let wheels = aircraft.wheels().len();
        Self {
            handle,
            state: State::with_gust_seed(&aircraft, gust_seed),
            output: Output::new(&aircraft),
            inputs: Inputs::default(),
            last_good_pose: None,
            gear: Vec::with_capacity(wheels),
            gear_grounds: Vec::with_capacity(wheels),
            contacts: ContactReport::new(&aircraft),
            impulse_mode: ImpulseMode::default(),
            aircraft,
        }
    }

    /// The rigid body this model drives.
    pub fn handle(&self) -> RigidBodyHandle {
        self.handle
    }

    /// How [`FlightBody::apply`] hands its impulses to rapier.
    pub fn impulse_mode(&self) -> ImpulseMode {
        self.impulse_mode
    }

    /// Choose how [`FlightBody::apply`] hands its impulses to rapier, from the next tick on.
    pub fn set_impulse_mode(&mut self, mode: ImpulseMode) {
        self.impulse_mode = mode;
    }

    /// The same, as a builder.
    pub fn with_impulse_mode(mut self, mode: ImpulseMode) -> Self {
        self.impulse_mode = mode;
        self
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

    /// What each wheel did in the last [`FlightBody::apply_gear`], in the definition's order
    /// (empty before the first one, and for an aircraft without `[[gear]]`).
    pub fn gear(&self) -> &[WheelState] {
        &self.gear
    }

    /// The instrument signals published by the last tick.
    pub fn signals(&self) -> &Signals {
        &self.state.signals
    }

    /// Check that `body` can carry this aircraft: its mass is non-zero (computed) and within
    /// [`MASS_TOLERANCE`] of the definition's. [`FlightBody::apply`] runs this check in debug
    /// builds and panics on failure; call it yourself to catch the mistake in release builds.
    pub fn check_mass(&self, body: &RigidBody) -> Result<(), MassMismatch> {
        let definition_kg = self.aircraft.def().mass;
        let body_kg = body.mass();
        let close = (body_kg - definition_kg).abs() <= MASS_TOLERANCE * definition_kg;
        if body_kg > 0.0 && close {
            Ok(())
        } else {
            Err(MassMismatch {
                definition_kg,
                body_kg,
            })
        }
    }

    /// Put this flight model in the steady state of trim `t`: every engine at the trim RPM, the
    /// trim's controls ([`Trim::controls`]: pitch, roll and yaw trim, throttle, flap lever) as the inputs and as already applied (the input shaper starts at them, not
    /// at zero), flaps up, the smoothed signals restarted ([`FlightBody::restart_smoothing`]).
    /// The other inputs (health, failures) are kept. The contact report starts afresh
    /// ([`FlightBody::clear_contacts`]): no touchdown, no crash.
    ///
    /// A model left at [`FlightBody::new`]'s rest state, RPM 0, on a body given the trim's
    /// velocity has no thrust until its engines spool up: the trainer sank 10 m into an
    /// oscillation. Give the rigid body [`crate::scene::trimmed_body_state`] too.
    pub fn settle_trimmed(&mut self, t: &Trim) {
        let controls = t.controls();
        self.inputs.controls = controls;
        self.state_mut().settle_trimmed(t.rpm, controls, 0.0);
        self.restart_smoothing();
        self.clear_contacts();
    }

    /// Forget the smoothed AGL and gLoad and the previous velocity, so that a jump of the body
    /// (a teleport, a re-trim) does not show up as a spike in the `altitudeAGL` and `gLoad`
    /// signals, and the last wheel compressions, so that it does not show up as a strut rate in
    /// [`FlightBody::apply_gear`] either.
    pub fn restart_smoothing(&mut self) {
        self.state.restart_smoothing();
        self.gear.clear();
    }

    /// Run one tick of `dt` seconds on the body and apply its impulses (see the [module](self)
    /// docs for the order). `env.agl` is the raw height above ground, m.
    ///
    /// Returns `None`, and does nothing, when the body is not in `bodies`.
    ///
    /// # Panics
    ///
    /// In debug builds, when the body's mass does not fit the aircraft ([`FlightBody::check_mass`]).
    pub fn apply(
        &mut self,
        bodies: &mut RigidBodySet,
        env: &mut Environment<'_>,
        dt: Real,
    ) -> Option<&Output> {
        let body = bodies.get_mut(self.handle)?;
        #[cfg(debug_assertions)]
        if let Err(e) = self.check_mass(body) {
            panic!("FlightBody::apply: {e}");
        }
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
        // 2. Guards, written back to the body. A finite orientation far from unit length (a raw
        // teleport) is renormalized on the body too, not only for the tick: rapier integrating a
        // quaternion of length 200 turned the velocities into NaN (found by the fuzzer,
        // fuzz/regressions/world_ops/). One within the tolerance is the body's own, untouched.
        let orientation = guard_orientation(&state.orientation);
        if let Some(q) = orientation
            && q != state.orientation
        {
            body.set_rotation(convert::to_rapier_rot(q), true);
        }
        if out.guard.reset.is_some() {
            // The reset reason names the first broken check only, so a NaN velocity hid a NaN
            // pose, which rapier then moved (found by the fuzzer, fuzz/regressions/world_ops/):
            // the pose is checked itself.
            let pose_ok = is_finite_vec(&state.position) && orientation.is_some();
            if !pose_ok {
                let pose = self.last_good_pose.unwrap_or(Pose::IDENTITY);
                body.set_position(pose, true);
            }
            body.set_linvel(Vector::ZERO, true);
            body.set_angvel(Vector::ZERO, true);
            return Some(out);
        }
        if out.guard.velocity_changed() {
            body.set_linvel(convert::to_rapier_vec(out.linear_velocity), true);
            body.set_angvel(convert::to_rapier_vec(out.guarded_angular_velocity), true);
        }
        self.last_good_pose = Some(*body.position());
        // 3. The wind was sampled by the core. 4. and 5. Impulses at their points (exact zeros, e.g.
        // a panel below 0.1 m/s or an engine at idle, are skipped), then the couples.
        match self.impulse_mode {
            ImpulseMode::PerPoint => {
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
            }
            ImpulseMode::Summed => {
                let (linear, angular) = summed_impulses(out, body.center_of_mass());
                // rapier skips exact zeros itself.
                body.apply_impulse(linear, true);
                body.apply_torque_impulse(angular, true);
            }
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

/// The tick's impulses as one linear impulse (N·s) and one angular impulse about the world centre
/// of mass `com` (N·m·s): `Σ jᵢ` and `Σ (pᵢ − com) × jᵢ` plus the pure couples, the moment
/// computed as rapier's `apply_impulse_at_point` computes it.
fn summed_impulses(out: &Output, com: Vector) -> (Vector, Vector) {
    let mut linear = Vector::ZERO;
    let mut angular = convert::to_rapier_vec(out.torque_impulse);
    for imp in &out.impulses {
        let j = convert::to_rapier_vec(imp.impulse);
        linear += j;
        angular += (convert::to_rapier_vec(imp.point) - com).cross(j);
    }
    (linear, angular)
}

#[cfg(test)]
mod tests {
    use pfc_core::guards::ResetReason;
    use pfc_core::math::{Real, Vec3};
    use pfc_core::model::BodyState;

    use super::ImpulseMode;
    use crate::{AircraftPose, World, WorldConfig, presets};

    /// A world flies summed unless its [`WorldConfig::impulse_mode`] says otherwise, and a plain
    /// [`super::FlightBody`] starts per point.
    #[test]
    fn a_world_flies_summed_and_a_flight_body_per_point_by_default() {
        assert_eq!(WorldConfig::default().impulse_mode, ImpulseMode::Summed);
        let mut w = World::default();
        let id = w.add_aircraft(
            presets::trainer(),
            AircraftPose::at(Vec3::new(0.0, 500.0, 0.0)),
            Vec3::zeros(),
        );
        assert_eq!(w.flight(id).unwrap().impulse_mode(), ImpulseMode::Summed);
        let body = super::FlightBody::new(w.body_handle(id).unwrap(), presets::trainer());
        assert_eq!(body.impulse_mode(), ImpulseMode::PerPoint);
    }

    /// The two forms of a tick's impulses, flown side by side (two worlds, one per
    /// [`WorldConfig::impulse_mode`]) for 3 s on the trainer from a 50 m/s trim at 1000 m, with a roll and then a pull-up so that every panel and the engine
    /// carry a load. Each tick the forms round differently (the sum before the division by the
    /// mass, instead of after), so the states part by a few ulps a tick, and in a stable flight
    /// that grows no faster than linearly: after `n` ticks of `k` impulses each, at most about
    /// `n·k` single-precision rounding errors of the velocity. [`AGREEMENT_ULPS_PER_TICK`] ulps
    /// of `ε` per tick, relative to the speed, is that bound for the trainer's 10 impulses.
    #[test]
    fn summed_and_per_point_impulses_agree_to_rounding() {
        /// Relative rounding per tick the two forms may part by: the trainer's 8 panels, drag,
        /// the engine, and the couples, one rounding each.
        const AGREEMENT_ULPS_PER_TICK: Real = 11.0;
        const SECONDS: Real = 3.0;
        let fly = |mode: ImpulseMode| {
            let mut w = World::new(WorldConfig {
                impulse_mode: mode,
                ..WorldConfig::default()
            });
            let (id, _) = w
                .spawn_trimmed(presets::trainer(), Vec3::new(0.0, 1000.0, 0.0), 0.0, 50.0)
                .unwrap();
            assert_eq!(w.flight(id).unwrap().impulse_mode(), mode);
            let ticks = (SECONDS / w.dt()).round() as usize;
            let mut states = Vec::with_capacity(ticks);
            for i in 0..ticks {
                let c = &mut w.flight_mut(id).unwrap().inputs.controls;
                if i < ticks / 3 {
                    c.roll = 0.3;
                } else {
                    c.roll = 0.0;
                    c.pitch = 0.2;
                }
                w.step();
                states.push(w.body_state(id).unwrap());
            }
            states
        };
        let per_point = fly(ImpulseMode::PerPoint);
        let summed = fly(ImpulseMode::Summed);
        assert_ne!(per_point, summed, "the forms round differently");
        let mut worst: Real = 0.0;
        for (n, (a, b)) in per_point.iter().zip(&summed).enumerate() {
            let speed = a.linear_velocity.norm();
            let bound = AGREEMENT_ULPS_PER_TICK * (n + 1) as Real * Real::EPSILON;
            let dv = (a.linear_velocity - b.linear_velocity).norm() / speed;
            // An angular velocity of rad/s against the speed's m/s: both are a tick's impulses
            // divided by the mass or the inertia, compared on the trainer's 1 m scale.
            let dw = (a.angular_velocity - b.angular_velocity).norm() / speed;
            worst = worst.max(dv.max(dw) / bound);
            assert!(dv <= bound, "tick {n}: |Δv|/|v| = {dv:e} > {bound:e}");
            assert!(dw <= bound, "tick {n}: |Δω|/|v| = {dw:e} > {bound:e}");
        }
        println!("worst relative difference / bound: {worst}");
    }

    /// A NaN velocity and a NaN position at once: the reset reports the velocity (the first check),
    /// and the pose still goes back to the last good one before rapier moves the body.
    #[test]
    fn a_nan_pose_behind_a_nan_velocity_is_restored_too() {
        let mut w = World::default();
        let good = Vec3::new(0.0, 500.0, 0.0);
        let id = w.add_aircraft(presets::trainer(), AircraftPose::at(good), Vec3::zeros());
        w.step();
        let last_good = w.body_state(id).unwrap().position;
        let broken = BodyState {
            position: Vec3::new(0.5, Real::NAN, 0.0),
            linear_velocity: Vec3::new(Real::NAN, 0.0, 0.0),
            ..w.body_state(id).unwrap()
        };
        w.set_body_state(id, &broken).unwrap();
        w.step();
        let out = w.flight(id).unwrap().output();
        assert_eq!(out.guard.reset, Some(ResetReason::NonFiniteVelocity));
        let b = w.body_state(id).unwrap();
        // Restored, at rest, then one rapier step of gravity: x and z exactly, y within g·dt².
        assert_eq!((b.position.x, b.position.z), (last_good.x, last_good.z));
        assert!((b.position.y - last_good.y).abs() < 1.0e-3, "{b:?}");
        assert_eq!(b.linear_velocity.x, 0.0);
    }

    /// A teleport to a quaternion of length 213.7: the body itself is renormalized before rapier
    /// integrates it (rapier turned the velocities into NaN), and stays finite.
    #[test]
    fn an_unnormalized_orientation_is_renormalized_on_the_body() {
        let mut w = World::default();
        let id = w.add_aircraft(
            presets::trainer(),
            AircraftPose::at(Vec3::new(0.0, 500.0, 0.0)),
            Vec3::new(0.0, 0.0, -50.0),
        );
        let raw = nalgebra::Quaternion::new(-123.37, -123.37, -123.37, 0.0);
        let teleport = BodyState {
            orientation: pfc_core::math::Quat::new_unchecked(raw),
            ..w.body_state(id).unwrap()
        };
        w.teleport(id, &teleport).unwrap();
        w.step();
        // (w, x, y, z) = −(1, 1, 1, 0)/√3, turned by one step of a rotation that starts at rest.
        let q = w.body_state(id).unwrap().orientation.into_inner();
        let third = -(1.0 as Real / 3.0).sqrt();
        for (c, expected) in [(q.w, third), (q.i, third), (q.j, third), (q.k, 0.0)] {
            assert!((c - expected).abs() < 1.0e-3, "{q:?}");
        }
        for _ in 0..120 {
            w.step();
            let b = w.body_state(id).unwrap();
            let q = b.orientation.quaternion();
            assert!((q.norm() - 1.0).abs() < 1.0e-5, "|q| = {}", q.norm());
            assert!(b.linear_velocity.iter().all(|x| x.is_finite()), "{b:?}");
            assert!(b.angular_velocity.iter().all(|x| x.is_finite()), "{b:?}");
        }
    }
}
