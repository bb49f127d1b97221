//! `_record_row`: one aircraft's pose, wind, signals and force arrows into numpy arrays the caller
//! owns, in one call: what `pfc.replay.Recorder` reads at each record.
//!
//! The same values `Sim.get_state`, `Sim.get_signals` and `Sim.debug_lines` return, without
//! building a dict of arrays, a dict of floats and a list of every outline segment each time:
//! those three calls and their conversions cost several times the step a record follows, and the
//! recorder is meant to cost less than the flight it records (docs/benchmarks.md).
//!
//! `row` (float64, at least `10 + S` long) receives: position (m, 3), attitude (x, y, z, w),
//! the wind at the aircraft (m/s, 3), then the `S` signals in the order `Sim.get_signals` lists
//! them. `arrows` (float32 `[M, 10]`) receives, for each line of the debug draw but the panel
//! outlines (magenta: the recorder draws the panels) and the wind (cyan: it has its own arrow),
//! so the panel forces, body axes, flight path and net aerodynamic force, its start (m, 3), its
//! vector (m, 3) and its RGBA colour; the call returns how many it wrote (at most `M`).

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pfc_rapier::debug::{CYAN, DebugLine, MAGENTA};
use pyo3::prelude::*;

use crate::busy;
use crate::error::{Error, guard};
use crate::sim::Sim;

/// Values before the signals in a row: position 3, attitude 4, wind 3.
const POSE_LEN: usize = 10;

#[pyfunction]
pub(crate) fn _record_row(
    sim: &Bound<'_, Sim>,
    aircraft: i64,
    row: &Bound<'_, PyArray1<f64>>,
    arrows: &Bound<'_, PyArray2<f32>>,
) -> PyResult<usize> {
    let this = busy::read(sim)?;
    let mut row = row.readwrite();
    let mut arrows = arrows.readwrite();
    let row = row
        .as_slice_mut()
        .map_err(|_| Error::argument("row", "expected a contiguous float64 array"))?;
    let mut arrows = arrows.as_array_mut();
    Ok(guard(|| {
        let id = this.id(aircraft)?;
        let world = this.world_ref();
        let s = world.body_state(id)?;
        let wind = world.flight(id)?.output().wind;
        let signals = world.signals(id)?;
        let mut n = 0;
        signals.for_each(|_, _, _| n += 1);
        if row.len() < POSE_LEN + n {
            return Err(Error::argument(
                "row",
                format!(
                    "expected at least {} floats, got {}",
                    POSE_LEN + n,
                    row.len()
                ),
            ));
        }
        let q = s.orientation.coords; // (i, j, k, w)
        let pose = [
            s.position.x,
            s.position.y,
            s.position.z,
            q.x,
            q.y,
            q.z,
            q.w,
            wind.x,
            wind.y,
            wind.z,
        ];
        for (r, v) in row.iter_mut().zip(pose) {
            *r = v as f64;
        }
        let mut k = POSE_LEN;
        signals.for_each(|_, _, v| {
            row[k] = v as f64;
            k += 1;
        });
        if arrows.ncols() < 10 {
            return Err(Error::argument("arrows", "expected 10 columns"));
        }
        let mut lines: Vec<DebugLine> = Vec::new();
        world.debug_lines(id, &mut lines)?;
        let mut m = 0;
        for l in lines
            .iter()
            .filter(|l| l.color != MAGENTA && l.color != CYAN)
        {
            if m == arrows.nrows() {
                break;
            }
            let vals = [
                l.a[0],
                l.a[1],
                l.a[2],
                l.b[0] - l.a[0],
                l.b[1] - l.a[1],
                l.b[2] - l.a[2],
                l.color[0],
                l.color[1],
                l.color[2],
                l.color[3],
            ];
            for (c, v) in vals.into_iter().enumerate() {
                arrows[[m, c]] = v;
            }
            m += 1;
        }
        Ok(m)
    })?)
}
