//! Free flight without rapier's pipeline: in a step where no aircraft can reach the scene, the
//! world moves the aircraft bodies itself, with rapier's own arithmetic, instead of calling
//! `PhysicsPipeline::step` ([`integrate_free`]).
//!
//! # Why
//!
//! A rapier step has a fixed cost whatever it holds: for one aircraft in flight it was about
//! 14 k of a `pfc.Sim` step's 21 k instructions, 9.7 k of it in the island solver's set-up (solve
//! groups, colours, worker stages and aligned buffers, rebuilt every step). For a body that
//! touches nothing, all of that ends in a few lines of arithmetic: gravity and the forces into the
//! velocity, the gyroscopic term, the speed caps, the pose, the damping.
//!
//! # When
//!
//! The step planner (`World::apply_flight_models`) asks for free flight only when rapier's step
//! would do nothing else, that is when all of this holds:
//!
//! - the world is an authority, holds no bodies but the aircraft, no joints and no soft bodies,
//!   and every aircraft body is dynamic and awake;
//! - the aircraft colliders are switched off while far ([`FarColliders::Disable`], as `pfc.Sim`
//!   and `pfc.Fleet` fly) and the scene is small and fixed (the proximity test reads the scene
//!   colliders' boxes, not the broad phase), and the broad phase knows every collider (none
//!   added or removed since the last rapier step);
//! - no aircraft is near the scene (its reach box, the same one that switches its colliders and
//!   CCD, meets no scene collider's box), none is on the ground or has a wheel in contact;
//! - rapier would solve every body in one substep (the world's plan for far aircraft) and the
//!   step is longer than zero.
//!
//! Otherwise, and in any step where one of the bodies would end with a pose or velocity that is
//! not finite (rapier's quarantine then decides), rapier steps as before. Take-off, landing and
//! anything on the ground are therefore rapier's as they always were.
//!
//! # The same bits
//!
//! [`FreeMove::of`] is rapier 0.36's path for a dynamic body without contacts, step by step
//! (`compute_effective_force_and_torque`, the solver's body copy and velocity increment, its
//! gyroscopic correction, the speed caps, `integrate_linearized`, the writeback with damping, and
//! `advance_to_final_positions`), in the same order on the same numbers. A run that flies free
//! gives the bits of one that does not: `tests/rapier_free_flight.rs` flies a take-off and climb,
//! a glide down to a touchdown, a snapshot's restore, the speed cap, non-finite states and the
//! golden-digest run (with the colliders off while far) both ways and compares every step. (The
//! golden digest of `make test-determinism` keeps its colliders, never flies free, and did not
//! move.)
//!
//! Two more details keep the bits: the velocities and the pose are written with rapier's
//! setters, which skip a value equal to the old one, and +0 equals −0, so a value that differs
//! from the old one only in the sign of a zero is written through a NaN first; and every move is
//! computed and checked before any is written, so that a step handed back to rapier starts from
//! untouched bodies.
//!
//! What rapier's step would also have done, and what stands in for it:
//!
//! - **Collider poses**: each aircraft collider is moved to the body's pose times its offset, as
//!   rapier does, so that the world's colliders show where the aircraft is (they are off, so
//!   neither the AGL rays nor the scene's hash see them either way).
//! - **Change tracking**: the new pose is written with `set_position`, which flags the body as
//!   moved; the next rapier step then refreshes its colliders from the same pose (the same bits)
//!   and, since they are off, leaves them out of the broad phase.
//! - **Islands, contact graph, broad phase**: nothing to do (no contacts, no enabled aircraft
//!   collider, nobody asleep: the bodies never sleep).
//! - **CCD**: not needed, since no aircraft can reach anything within the step.
//!
//! [`FarColliders::Disable`]: super::FarColliders::Disable

use pfc_core::math::Real;
use rapier3d::math::{Pose, Rotation, Vector};
use rapier3d::prelude::*;

/// rapier's cap on a body's rotation in one step, rad (`MAX_ROTATION` in its island solver): the
/// angular speed is capped at this over the step unless the body allows fast rotation.
const MAX_ROTATION_RAD: Real = core::f64::consts::FRAC_PI_4 as Real;
/// Below this magnitude rapier takes an inverse mass component as infinite mass (`utils::inv`).
const RAPIER_INV_EPSILON: Real = 1.0e-20;

/// rapier's `utils::inv`: 1/x, or 0 within [`RAPIER_INV_EPSILON`] of 0.
#[inline]
fn rapier_inv(x: Real) -> Real {
    if (-RAPIER_INV_EPSILON..=RAPIER_INV_EPSILON).contains(&x) {
        0.0
    } else {
        1.0 / x
    }
}

/// One body's step of free flight: its pose and velocities at the end of the step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FreeMove {
    handle: RigidBodyHandle,
    pose: Pose,
    linvel: Vector,
    angvel: Vector,
}

impl FreeMove {
    /// What rapier's step of `dt` seconds (one solver substep, no contact) makes of `body` under
    /// `gravity`, m/s². `max_linear_velocity` is rapier's cap, m/s (`Real::MAX`: none).
    fn of(
        handle: RigidBodyHandle,
        body: &RigidBody,
        gravity: Vector,
        dt: Real,
        max_linear_velocity: Real,
    ) -> Self {
        let mprops = body.mass_properties();
        let local = &mprops.local_mprops;
        // `compute_effective_force_and_torque`: the user's force plus gravity on the effective
        // mass (rapier inverts the inverse mass), and the user's torque.
        let mass = mprops.effective_inv_mass.map(rapier_inv);
        let force = body.user_force() + gravity * mass * body.gravity_scale();
        let torque = body.user_torque();
        // The solver's body copy: the velocities, and the pose of the centre of mass.
        let mut pose = body.position().prepend_translation(local.local_com);
        // Its velocity increment, for the one substep of `dt / 1`.
        let slot_dt = dt / 1 as Real;
        let mut angvel = body.angvel() + mprops.effective_world_inv_inertia * torque * slot_dt;
        let mut linvel = body.linvel() + force * mprops.effective_inv_mass * slot_dt;
        // The gyroscopic correction, from the orientation at the start of the substep.
        if body.gyroscopic_forces_enabled() && body.is_dynamic() && !body.is_sleeping() {
            angvel = gyroscopic_corrected(
                angvel,
                pose.rotation * local.principal_inertia_local_frame,
                local.principal_inertia(),
                local.inv_principal_inertia,
                dt,
            );
        }
        // The speed caps (the angular one on the whole step's rotation).
        if max_linear_velocity != Real::MAX {
            let n = linvel.length();
            if n > max_linear_velocity {
                linvel *= max_linear_velocity / n;
            }
        }
        if !body.is_fast_rotation_allowed() {
            let inv_dt = if dt == 0.0 { 0.0 } else { 1.0 / dt };
            let max_ang = MAX_ROTATION_RAD * inv_dt;
            let n = angvel.length();
            if n > max_ang {
                angvel *= max_ang / n;
            }
        }
        // `integrate_linearized`.
        let hang = angvel * (dt * 0.5);
        let id_plus_hang = Rotation::from_xyzw(hang.x, hang.y, hang.z, 1.0);
        pose.rotation = (id_plus_hang * pose.rotation).normalize();
        pose.translation += linvel * dt;
        // The writeback: damping on the velocities, the body's origin from its centre of mass.
        let one: Real = 1.0;
        let linvel = linvel * (one / (one + dt * body.linear_damping()));
        let angvel = angvel * (one / (one + dt * body.angular_damping()));
        let pose = pose.prepend_translation(-local.local_com);
        Self {
            handle,
            pose,
            linvel,
            angvel,
        }
    }

    /// Whether rapier would keep this move (its quarantine neutralises a pose that is not
    /// finite; the world then lets rapier step).
    fn is_finite(&self) -> bool {
        let p = &self.pose;
        p.translation.is_finite()
            && p.rotation.is_finite()
            && self.linvel.is_finite()
            && self.angvel.is_finite()
    }
}

/// A vector's bits.
fn vec_bits(v: Vector) -> [u32; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

/// A pose's bits: translation, then rotation (x, y, z, w).
fn pose_bits(p: &Pose) -> [u32; 7] {
    let (t, r) = (p.translation, p.rotation);
    [t.x, t.y, t.z, r.x, r.y, r.z, r.w].map(Real::to_bits)
}

/// rapier's explicit, momentum-preserving gyroscopic correction of a world-space angular
/// velocity (`gyroscopic_corrected_angvel`, the solver's per-substep pass), rad/s.
#[inline]
fn gyroscopic_corrected(
    angvel: Vector,
    principal_axes: Rotation,
    principal_inertia: Vector,
    inv_principal_inertia: Vector,
    dt: Real,
) -> Vector {
    let w = principal_axes.inverse() * angvel;
    let curr_momentum = principal_inertia * w;
    let explicit_gyro_momentum = -w.cross(curr_momentum) * dt;
    let total_momentum = curr_momentum + explicit_gyro_momentum;
    let total_momentum_sqnorm = total_momentum.length_squared();
    if total_momentum_sqnorm != 0.0 {
        let capped_momentum =
            total_momentum * (curr_momentum.length_squared() / total_momentum_sqnorm).sqrt();
        principal_axes * (inv_principal_inertia * capped_momentum)
    } else {
        angvel
    }
}

/// Move every listed aircraft body through one free substep of `dt` seconds under `gravity`
/// (m/s²), as rapier would (see the [module](self) docs), using `moves` as scratch. Returns
/// `false`, having changed nothing, when rapier must step instead: a body that is not dynamic,
/// awake and enabled, or a move that is not finite.
pub(super) fn integrate_free(
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
    handles: impl Iterator<Item = RigidBodyHandle>,
    moves: &mut Vec<FreeMove>,
    gravity: Vector,
    dt: Real,
    max_linear_velocity: Real,
) -> bool {
    moves.clear();
    for handle in handles {
        let Some(b) = bodies.get(handle) else {
            continue;
        };
        if !b.is_dynamic() || b.is_sleeping() || !b.is_enabled() {
            return false;
        }
        let m = FreeMove::of(handle, b, gravity, dt, max_linear_velocity);
        if !m.is_finite() {
            return false;
        }
        moves.push(m);
    }
    for m in moves.iter() {
        let b = &mut bodies[m.handle];
        // rapier's setters skip a value equal to the old one, and +0 equals −0: a value that
        // differs only in a zero's sign goes through a NaN first, so that the body holds rapier's
        // bits exactly.
        if vec_bits(b.linvel()) != vec_bits(m.linvel) {
            if b.linvel() == m.linvel {
                b.set_linvel(Vector::NAN, false);
            }
            b.set_linvel(m.linvel, false);
        }
        if vec_bits(b.angvel()) != vec_bits(m.angvel) {
            if b.angvel() == m.angvel {
                b.set_angvel(Vector::NAN, false);
            }
            b.set_angvel(m.angvel, false);
        }
        let new = pose_bits(&m.pose);
        if pose_bits(b.position()) != new || pose_bits(b.next_position()) != new {
            if *b.position() == m.pose && *b.next_position() == m.pose {
                b.set_position(Pose::from_translation(Vector::NAN), false);
            }
            b.set_position(m.pose, false);
        }
        for c in b.colliders() {
            if let Some(co) = colliders.get_mut(*c)
                && let Some(offset) = co.position_wrt_parent().copied()
            {
                co.set_position(m.pose * offset);
            }
        }
    }
    true
}
