//! Every conversion between rapier's math types (glam, since rapier 0.32) and the core's
//! (nalgebra). Nothing else in pfc-rapier converts: when rapier changes its math library again, this
//! is the one file to touch.
//!
//! | rapier (glam 0.33, f32) | pfc-core (nalgebra 0.35, f32) |
//! |---|---|
//! | [`Vector`] / `AngVector` = `glam::Vec3` | [`Vec3`] = `Vector3<f32>` |
//! | [`Rotation`] = `glam::Quat` | [`Quat`] = `UnitQuaternion<f32>` |
//! | [`Pose`] = `glamx::Pose3` | position [`Vec3`] + orientation [`Quat`] |

use pfc_core::math::{Quat, Real, Vec3};
use pfc_core::model::BodyState;
use rapier3d::math::{Pose, Rotation, Vector};
use rapier3d::prelude::RigidBody;

/// A core vector as a rapier vector.
#[inline]
pub fn to_rapier_vec(v: Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// A rapier vector as a core vector.
#[inline]
pub fn to_core_vec(v: Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// A core orientation as a rapier rotation.
#[inline]
pub fn to_rapier_rot(q: Quat) -> Rotation {
    let c = q.quaternion();
    Rotation::from_xyzw(c.i, c.j, c.k, c.w)
}

/// A rapier rotation as a core orientation. The components are taken as they are (rapier keeps its
/// rotations normalised), so a non-finite rotation stays non-finite and the guards see it.
#[inline]
pub fn to_core_rot(r: Rotation) -> Quat {
    Quat::new_unchecked(nalgebra::Quaternion::new(r.w, r.x, r.y, r.z))
}

/// A rapier pose from a core position (m) and orientation.
#[inline]
pub fn to_rapier_pose(position: Vec3, orientation: Quat) -> Pose {
    Pose::from_parts(to_rapier_vec(position), to_rapier_rot(orientation))
}

/// A rapier pose as a core position (m) and orientation.
#[inline]
pub fn to_core_pose(pose: &Pose) -> (Vec3, Quat) {
    (to_core_vec(pose.translation), to_core_rot(pose.rotation))
}

/// A core body-frame point `[x, y, z]` (m) as a rapier vector.
#[inline]
pub fn array_to_rapier(a: [Real; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

/// The state of a rapier body as the core's tick reads it: origin position, orientation, the centre
/// of mass' velocity and the angular velocity, all in the world frame.
#[inline]
pub fn body_state(body: &RigidBody) -> BodyState {
    let (position, orientation) = to_core_pose(body.position());
    BodyState {
        position,
        orientation,
        linear_velocity: to_core_vec(body.linvel()),
        angular_velocity: to_core_vec(body.angvel()),
    }
}

/// `[f32; 3]` from a core vector, for debug lines and plain-data APIs.
#[inline]
pub fn to_array(v: Vec3) -> [Real; 3] {
    [v.x, v.y, v.z]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_are_exact() {
        let v = Vec3::new(1.5, -2.25, 3.0e7);
        assert_eq!(to_core_vec(to_rapier_vec(v)), v);
        let q = Quat::from_euler_angles(0.3, -1.1, 2.0);
        let back = to_core_rot(to_rapier_rot(q));
        assert_eq!(back.coords, q.coords);
        let r = to_rapier_rot(q);
        // Same rotation on both sides.
        let p = Vec3::new(0.2, 0.7, -1.3);
        let a = q * p;
        let b = to_core_vec(r * to_rapier_vec(p));
        assert!((a - b).norm() < 1e-6);
    }
}
