//! Debug draw: line segments in world coordinates that any renderer can draw.
//!
//! [`flight_lines`] (or [`crate::World::debug_lines`]) emits, for one aircraft:
//!
//! | what | from | length | colour |
//! |---|---|---|---|
//! | each panel's aerodynamic force, when \|F\| > [`MIN_FORCE_N`] | the panel centre | [`FORCE_SCALE_M_PER_N`] m per N | green |
//! | each panel's extent: centre ± chord/2 ± span/2 | the 4 corners, closed outline | | magenta |
//! | body axes: forward, right, up | the body origin | [`AXIS_LENGTH_M`] | red, green, blue |
//! | the wind at the aircraft | the body origin | [`WIND_SCALE_M_PER_MS`] m per m/s | cyan |
//! | the flight-path direction (ground velocity) | the body origin | [`FLIGHT_PATH_LENGTH_M`] | yellow |
//! | the net aerodynamic force | the body origin | [`FORCE_SCALE_M_PER_N`] m per N | white |
//!
//! Forces, extents and wind come from the last tick; the axes and the flight path from the body's
//! current pose and velocity.
//!
//! # With rapier's debug renderer
//!
//! rapier's `DebugRenderPipeline` (feature `debug-render` of rapier3d) draws colliders through your
//! `DebugRenderBackend`. Draw pfc's lines through the same backend after it, tagged with the
//! aircraft's body; rapier's colours are HSLA, so convert with [`DebugLine::color_hsla`]:
//!
//! ```ignore
//! let mut lines = Vec::new();
//! world.debug_lines(id, &mut lines)?;
//! let handle = world.body_handle(id)?;
//! for l in &lines {
//!     let object = DebugRenderObject::RigidBody(handle, &world.bodies[handle]);
//!     backend.draw_line(object, Vector::from(l.a), Vector::from(l.b), l.color_hsla());
//! }
//! ```
//!
//! In Bevy, feed them to `Gizmos::line` with [`DebugLine::color`] (linear RGBA).

use pfc_core::math::{Real, Vec3};
use rapier3d::prelude::RigidBody;

use crate::body::FlightBody;
use crate::convert;

/// Length of a force arrow per newton, m/N.
pub const FORCE_SCALE_M_PER_N: Real = 0.0005;
/// Forces at or below this are not drawn, N.
pub const MIN_FORCE_N: Real = 1.0;
/// Length of each body axis, m.
pub const AXIS_LENGTH_M: Real = 3.0;
/// Length of the wind vector per m/s, m.
pub const WIND_SCALE_M_PER_MS: Real = 1.0;
/// Length of the flight-path direction, m.
pub const FLIGHT_PATH_LENGTH_M: Real = 10.0;

/// Green, RGBA.
pub const GREEN: [Real; 4] = [0.0, 1.0, 0.0, 1.0];
/// Magenta, RGBA.
pub const MAGENTA: [Real; 4] = [1.0, 0.0, 1.0, 1.0];
/// Red, RGBA.
pub const RED: [Real; 4] = [1.0, 0.0, 0.0, 1.0];
/// Blue, RGBA.
pub const BLUE: [Real; 4] = [0.0, 0.0, 1.0, 1.0];
/// Cyan, RGBA.
pub const CYAN: [Real; 4] = [0.0, 1.0, 1.0, 1.0];
/// Yellow, RGBA.
pub const YELLOW: [Real; 4] = [1.0, 1.0, 0.0, 1.0];
/// White, RGBA.
pub const WHITE: [Real; 4] = [1.0, 1.0, 1.0, 1.0];

/// One segment to draw, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DebugLine {
    /// Start, m.
    pub a: [Real; 3],
    /// End, m.
    pub b: [Real; 3],
    /// Colour, linear RGBA in [0, 1].
    pub color: [Real; 4],
}

impl DebugLine {
    /// The colour as rapier's debug renderer takes it: `[hue 0..360 deg, saturation, lightness,
    /// alpha]`.
    pub fn color_hsla(&self) -> [Real; 4] {
        rgba_to_hsla(self.color)
    }

    fn new(a: Vec3, b: Vec3, color: [Real; 4]) -> Self {
        Self {
            a: convert::to_array(a),
            b: convert::to_array(b),
            color,
        }
    }
}

/// Append the debug lines of `flight` flying `body` to `out` (see the [module](self) table).
pub fn flight_lines(flight: &FlightBody, body: &RigidBody, out: &mut Vec<DebugLine>) {
    let o = flight.output();
    for (i, s) in o.surfaces.iter().enumerate() {
        if s.force.norm() > MIN_FORCE_N {
            out.push(DebugLine::new(
                s.point,
                s.point + s.force * FORCE_SCALE_M_PER_N,
                GREEN,
            ));
        }
        let corners = o.panel_corners(flight.aircraft(), i);
        for k in 0..4 {
            out.push(DebugLine::new(corners[k], corners[(k + 1) % 4], MAGENTA));
        }
    }
    let state = convert::body_state(body);
    let (p, q) = (state.position, state.orientation);
    for (axis, color) in [(-Vec3::z(), RED), (Vec3::x(), GREEN), (Vec3::y(), BLUE)] {
        out.push(DebugLine::new(p, p + q * axis * AXIS_LENGTH_M, color));
    }
    out.push(DebugLine::new(p, p + o.wind * WIND_SCALE_M_PER_MS, CYAN));
    let v = state.linear_velocity;
    let speed = v.norm();
    if speed > 0.0 && speed.is_finite() {
        out.push(DebugLine::new(
            p,
            p + v * (FLIGHT_PATH_LENGTH_M / speed),
            YELLOW,
        ));
    }
    if o.aero_force.norm() > MIN_FORCE_N {
        out.push(DebugLine::new(
            p,
            p + o.aero_force * FORCE_SCALE_M_PER_N,
            WHITE,
        ));
    }
}

/// RGBA (components in [0, 1]) to HSLA (hue in degrees, 0..360; the rest in [0, 1]).
///
/// ```
/// use pfc_rapier::debug::{GREEN, MAGENTA, rgba_to_hsla};
/// assert_eq!(rgba_to_hsla(GREEN), [120.0, 1.0, 0.5, 1.0]);
/// assert_eq!(rgba_to_hsla(MAGENTA), [300.0, 1.0, 0.5, 1.0]);
/// ```
pub fn rgba_to_hsla(c: [Real; 4]) -> [Real; 4] {
    let [r, g, b, a] = c;
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    let l = 0.5 * (max + min);
    let d = max - min;
    if d <= 0.0 {
        return [0.0, 0.0, l, a];
    }
    let s = d / (1.0 - (2.0 * l - 1.0).abs());
    let h = if max == r {
        60.0 * ((g - b) / d).rem_euclid(6.0)
    } else if max == g {
        60.0 * ((b - r) / d + 2.0)
    } else {
        60.0 * ((r - g) / d + 4.0)
    };
    [h, s, l, a]
}
