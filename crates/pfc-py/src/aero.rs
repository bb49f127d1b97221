//! `pfc.surface_coefficients`: one surface's Cl, Cd and Cm over a range of angles of attack, from
//! the core's `aero::coefficients` (both lift models).

use numpy::{PyArray1, PyReadonlyArray1};
use pfc_core::aero::{self, LiftModel};
use pfc_core::math;
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::arrays;
use crate::definition;
use crate::error::{Error, Result, guard};

/// Most angles of attack in one `surface_coefficients` call: a million angles make three float64
/// arrays of 8 MB each; the limit is checked before `alpha_deg` is read, so a sequence that
/// claims 10¹² angles is refused at once.
pub(crate) const MAX_ANGLES: usize = 1 << 20;

/// The lift model named by a `model` argument.
pub(crate) fn lift_model(name: &str) -> Result<LiftModel> {
    match name {
        "spec" => Ok(LiftModel::Spec),
        "khan_nahon" => Ok(LiftModel::KhanNahon),
        other => Err(Error::argument(
            "model",
            format!("expected 'spec', 'khan_nahon' or None, got '{other}'"),
        )),
    }
}

/// Find a surface by name or definition index.
fn surface_index(
    def: &pfc_core::aircraft::AircraftDef,
    surface: &Bound<'_, PyAny>,
) -> Result<usize> {
    let names = || {
        def.surfaces
            .iter()
            .map(|s| format!("'{}'", s.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Ok(s) = surface.cast::<PyString>() {
        let s = s.to_string();
        return def
            .surfaces
            .iter()
            .position(|x| x.name == s)
            .ok_or_else(|| {
                Error::argument(
                    "surface",
                    format!("no surface named '{s}'; the surfaces are: {}", names()),
                )
            });
    }
    if let Ok(i) = surface.extract::<i64>() {
        let n = def.surfaces.len() as i64;
        let j = if i < 0 { i + n } else { i };
        if (0..n).contains(&j) {
            return Ok(j as usize);
        }
        return Err(Error::argument(
            "surface",
            format!("index {i} out of range: the aircraft has {n} surfaces"),
        ));
    }
    Err(Error::argument(
        "surface",
        "expected a surface name or index".to_string(),
    ))
}

/// `(cl, cd, cm)`, float64 arrays.
pub(crate) type CoefficientArrays<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

/// `surface_coefficients(aircraft, surface, alpha_deg, *, model=None, deflection_deg=0.0)`.
///
/// Returns `(cl, cd, cm)`, three 1-D float64 arrays, one value per angle of `alpha_deg`. `model=None` uses the
/// surface's own lift model; `"spec"` or `"khan_nahon"` overrides it.
#[pyfunction]
#[pyo3(signature = (aircraft, surface, alpha_deg, *, model=None, deflection_deg=0.0))]
pub(crate) fn surface_coefficients<'py>(
    py: Python<'py>,
    aircraft: &Bound<'py, PyAny>,
    surface: &Bound<'py, PyAny>,
    alpha_deg: &Bound<'py, PyAny>,
    model: Option<&str>,
    deflection_deg: f64,
) -> PyResult<CoefficientArrays<'py>> {
    arrays::check_len("alpha_deg", alpha_deg, MAX_ANGLES, "angles (MAX_ANGLES)")?;
    let np = py.import("numpy")?;
    let not_floats = |_| {
        Error::argument(
            "alpha_deg",
            format!("expected floats, got {}", arrays::describe(alpha_deg)),
        )
    };
    let alpha = np
        .call_method1("asarray", (alpha_deg, "float64"))
        .and_then(|a| a.call_method1("reshape", (-1,)))
        .map_err(not_floats)?;
    let alpha: PyReadonlyArray1<'py, f64> = alpha.extract().map_err(not_floats)?;
    // Any layout: a strided view (`angles[::2]`) is read element by element.
    let alpha: Vec<f64> = alpha.as_array().iter().copied().collect();
    let (cl, cd, cm) = guard(|| {
        // Checked in float32, the precision the coefficients are computed in.
        let deflection = arrays::narrow("deflection_deg", deflection_deg)?;
        let alpha = alpha
            .iter()
            .map(|a| arrays::narrow("alpha_deg", *a))
            .collect::<Result<Vec<_>>>()?;
        let (def, _) = definition::aircraft(aircraft)?;
        let i = surface_index(&def, surface)?;
        let mut p = def.surfaces[i].aero_params();
        if let Some(m) = model {
            p.model = lift_model(m)?;
        }
        let delta = math::rad(deflection);
        let mut out = (
            Vec::with_capacity(alpha.len()),
            Vec::with_capacity(alpha.len()),
            Vec::with_capacity(alpha.len()),
        );
        for a in &alpha {
            let c = aero::coefficients(&p, math::rad(*a), delta);
            out.0.push(c.cl as f64);
            out.1.push(c.cd as f64);
            out.2.push(c.cm as f64);
        }
        Ok(out)
    })?;
    Ok((
        PyArray1::from_vec(py, cl),
        PyArray1::from_vec(py, cd),
        PyArray1::from_vec(py, cm),
    ))
}
