//! One world of a `Fleet` and the aircraft it holds, and the layout of the Fleet's arrays.
//!
//! A `Fleet` splits its N aircraft into contiguous chunks (see `fleet.rs` for how many); each
//! chunk steps its own rapier world and writes its rows of the controls, observations and signals
//! arrays. Every aircraft of a chunk has the world id `j` of its row `j` within the chunk.

use pfc_core::controls::ControlInputs;
use pfc_core::math::{Real, Vec3};
use pfc_rapier::world::{AircraftId, World};

use crate::arrays;
use crate::error::Result;
use crate::signals;

/// The observation columns, in order.
pub(crate) const OBSERVATION_COLUMNS: [&str; 13] = [
    "x", "y", "z", "vx", "vy", "vz", "qx", "qy", "qz", "qw", "wx", "wy", "wz",
];
/// Columns of `controls`.
pub(crate) const CONTROL_COLUMNS: [&str; 5] = ["pitch", "roll", "yaw", "throttle", "flaps"];
/// Observation columns per aircraft.
pub(crate) const OBS: usize = OBSERVATION_COLUMNS.len();
/// Control columns per aircraft.
pub(crate) const CTRL: usize = CONTROL_COLUMNS.len();
/// Distance between neighbouring aircraft of the starting grid, m: far enough apart that their
/// bounding boxes never overlap, which keeps rapier's broad phase cheap.
pub(crate) const GRID_SPACING_M: Real = 50.0;

/// Where aircraft `i` of `n` starts, relative to the runway threshold: a square grid on the
/// ground, columns along X centred on the runway, rows down the runway (−Z), [`GRID_SPACING_M`]
/// apart.
pub(crate) fn grid_offset(i: usize, n: usize) -> Vec3 {
    let side = (n as f64).sqrt().ceil().max(1.0) as usize;
    let (col, row) = (i % side, i / side);
    Vec3::new(
        (col as Real - (side - 1) as Real / 2.0) * GRID_SPACING_M,
        0.0,
        -(row as Real) * GRID_SPACING_M,
    )
}

/// One chunk's share of a step: the chunk, its rows of controls, observations and signals.
pub(crate) type Work<'a> = (&'a mut Chunk, &'a [f32], &'a mut [f32], &'a mut [f32]);

/// One world and the aircraft it holds: fleet indices `first .. first + count`, world ids
/// `0 .. count`.
pub(crate) struct Chunk {
    pub(crate) world: World,
    pub(crate) first: usize,
    pub(crate) count: usize,
}

impl Chunk {
    pub(crate) fn ids(&self) -> impl Iterator<Item = (usize, AircraftId)> + use<> {
        (0..self.count).map(|j| (j, AircraftId(j as u32)))
    }

    /// Apply this chunk's rows of `controls`, step `n` times, write its rows of `obs` and `sig`.
    pub(crate) fn run(
        &mut self,
        controls: &[f32],
        obs: &mut [f32],
        sig: &mut [f32],
        n: u64,
    ) -> Result<()> {
        for (j, id) in self.ids() {
            let c = &controls[j * CTRL..(j + 1) * CTRL];
            let inputs = ControlInputs {
                pitch: c[0],
                roll: c[1],
                yaw: c[2],
                throttle: c[3],
                flaps: c[4],
            };
            self.world.set_controls(id, inputs)?;
        }
        for _ in 0..n {
            self.world.step();
        }
        self.write(obs, sig)
    }

    /// Write this chunk's rows of `obs` and `sig`.
    pub(crate) fn write(&self, obs: &mut [f32], sig: &mut [f32]) -> Result<()> {
        let s_cols = sig.len() / self.count.max(1);
        for (j, id) in self.ids() {
            let b = self.world.body_state(id)?;
            let q = arrays::quat_xyzw(&b.orientation);
            let (p, v, w) = (b.position, b.linear_velocity, b.angular_velocity);
            obs[j * OBS..(j + 1) * OBS].copy_from_slice(&[
                p.x, p.y, p.z, v.x, v.y, v.z, q[0], q[1], q[2], q[3], w.x, w.y, w.z,
            ]);
            signals::fill_row(
                self.world.signals(id)?,
                &mut sig[j * s_cols..(j + 1) * s_cols],
            );
        }
        Ok(())
    }
}
