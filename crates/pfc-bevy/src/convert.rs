//! Between the core's nalgebra types and Bevy's glam types (both f32).

use bevy::math::{Quat, Vec3};
use pfc_core::math::{Quat as CoreQuat, Vec3 as CoreVec3};

/// A core vector as a Bevy one.
pub fn to_bevy_vec(v: CoreVec3) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// A Bevy vector as a core one.
pub fn to_core_vec(v: Vec3) -> CoreVec3 {
    CoreVec3::new(v.x, v.y, v.z)
}

/// A core unit quaternion as a Bevy one.
pub fn to_bevy_quat(q: CoreQuat) -> Quat {
    let q = q.into_inner();
    Quat::from_xyzw(q.i, q.j, q.k, q.w)
}
