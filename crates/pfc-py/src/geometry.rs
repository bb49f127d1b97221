//! `panel_corners`: the outline of each panel of an aircraft in its own body frame, for drawing.
//!
//! A viewer that draws an aircraft (a rerun recording, `pfc.replay`; the gym envs' chase view,
//! `pfc.render`) needs its shape once, in the body frame, and then only the pose of each step:
//! world = position + attitude · body. The core keeps each panel's centre (`Panel::position`,
//! from the body origin) and its half chord and half span vectors (`Panel::half_chord`,
//! `Panel::half_span`), the same extent the debug draw outlines in the world frame
//! (`pfc_core::state::Output::panel_corners`). This file returns those four corners, in the same
//! outline order: `c + h_c + h_s`, `c + h_c - h_s`, `c - h_c - h_s`, `c - h_c + h_s`.

use numpy::PyArray3;
use pyo3::prelude::*;

use crate::definition;
use crate::error::guard;

/// `panel_corners(aircraft)`: float64 `[P, 4, 3]`, m, body frame (+X right, +Y up, -Z forward;
/// the origin is the body's, where `Sim.state["position"]` is). One row per panel in the order of
/// `Sim.surfaces` (each mirrored surface's twin right after it), corners in outline order.
#[pyfunction]
pub(crate) fn panel_corners<'py>(
    py: Python<'py>,
    aircraft: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (_, a) = guard(|| definition::aircraft(aircraft))?;
    let rows: Vec<Vec<Vec<f64>>> = a
        .panels()
        .iter()
        .map(|p| {
            let (c, hc, hs) = (p.position, p.half_chord, p.half_span);
            [c + hc + hs, c + hc - hs, c - hc - hs, c - hc + hs]
                .iter()
                .map(|v| vec![v.x as f64, v.y as f64, v.z as f64])
                .collect()
        })
        .collect();
    if rows.is_empty() {
        return Ok(PyArray3::zeros(py, [0, 4, 3], false));
    }
    Ok(PyArray3::from_vec3(py, &rows)?)
}
