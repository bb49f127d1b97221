//! Frames: the attitude convention of the body (docs/model.md §1).
//!
//! World: right-handed, +Y up, gravity −Y; heading 0 looks along −Z ("north"), 90° along +X. Body:
//! +X right, +Y up, −Z forward (the nose). [`attitude`] builds a body-to-world orientation from the
//! same heading, pitch and bank angles the signals report, so that a body placed with
//! `attitude(h, p, b)` reads back `heading_deg = h`, `pitch_deg = p` and `bank_deg = b`.

use crate::math::{self, Quat, Real, Vec3};

/// The body-to-world orientation at `heading_deg` (compass, clockwise from −Z), `pitch_deg` (nose
/// up positive) and `bank_deg` (right wing down positive): yaw about +Y, then pitch about the body's
/// +X, then bank about its Z.
///
/// ```
/// use pfc_core::frames::attitude;
/// use pfc_core::math::Vec3;
/// // Heading 90°: the nose points along +X.
/// let nose = attitude(90.0, 0.0, 0.0) * -Vec3::z();
/// assert!((nose - Vec3::x()).norm() < 1e-6);
/// // Pitch 30° up: the nose rises by sin 30° = 0.5.
/// let nose = attitude(0.0, 30.0, 0.0) * -Vec3::z();
/// assert!((nose.y - 0.5).abs() < 1e-6);
/// ```
pub fn attitude(heading_deg: Real, pitch_deg: Real, bank_deg: Real) -> Quat {
    Quat::from_axis_angle(&Vec3::y_axis(), -math::rad(heading_deg))
        * Quat::from_axis_angle(&Vec3::x_axis(), math::rad(pitch_deg))
        * Quat::from_axis_angle(&Vec3::z_axis(), -math::rad(bank_deg))
}

/// The heading of an orientation, deg in [0, 360): 0 along −Z, 90 along +X (the `heading`
/// signal's convention; 0 when the nose points straight up or down).
///
/// ```
/// use pfc_core::frames::{attitude, heading_deg};
/// assert!((heading_deg(attitude(90.0, 10.0, 20.0)) - 90.0).abs() < 1e-4);
/// assert_eq!(heading_deg(attitude(0.0, 90.0, 0.0)), 0.0); // nose straight up
/// ```
pub fn heading_deg(orientation: Quat) -> Real {
    let f = orientation * -Vec3::z();
    if f.x * f.x + f.z * f.z < HEADING_UNDEFINED_HORIZONTAL_SQ {
        0.0
    } else {
        math::wrap_360(math::deg(math::atan2(f.x, -f.z)))
    }
}

/// Below this squared horizontal length of the unit nose vector the heading is undefined (the
/// nose within a microradian of vertical) and reads as 0.
pub const HEADING_UNDEFINED_HORIZONTAL_SQ: Real = 1.0e-12;
