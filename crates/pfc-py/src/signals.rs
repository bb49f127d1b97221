//! Instrument signals as Python sees them: names (docs/model.md §10), units and the order of the
//! Fleet's signal columns.
//!
//! The aircraft-wide signals come first, in the core's wire order (`airspeed`, `groundspeed`, ...,
//! `sideslip`), then the contact signals (`weightOnWheels`, `crashed`), then
//! `EngineRPM_1 … EngineRPM_n`, then `PropellerAngle_1 … PropellerAngle_n`.

use pfc_core::signals::{CONTACT_SIGNALS, ENGINE_RPM, PROPELLER_ANGLE, SIGNALS, Signals};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Every signal name of an aircraft with `engines` engines, with its unit, in column order.
pub(crate) fn names_and_units(engines: usize) -> Vec<(String, &'static str)> {
    let mut v: Vec<(String, &'static str)> = SIGNALS
        .iter()
        .chain(&CONTACT_SIGNALS)
        .map(|s| (s.name().to_string(), s.unit().symbol()))
        .collect();
    for i in 1..=engines {
        v.push((
            format!("{}{i}", ENGINE_RPM.name()),
            ENGINE_RPM.unit().symbol(),
        ));
    }
    for i in 1..=engines {
        v.push((
            format!("{}{i}", PROPELLER_ANGLE.name()),
            PROPELLER_ANGLE.unit().symbol(),
        ));
    }
    v
}

/// Write the signals into `row` in column order (`row` holds one value per name of [`names_and_units`]).
pub(crate) fn fill_row(s: &Signals, row: &mut [f32]) {
    let fixed = s.values();
    let contact = s.contact_values();
    let k = fixed.len();
    let n = k + contact.len();
    row[..k].copy_from_slice(&fixed);
    row[k..n].copy_from_slice(&contact);
    let e = s.engine_rpm.len();
    if let ([rpm], [angle]) = (&s.engine_rpm[..], &s.propeller_angle_deg[..]) {
        // One engine (most aircraft): two stores, not two `memcpy` calls of 4 bytes each (about
        // 28 instructions per aircraft-step in a Fleet, callgrind).
        row[n] = *rpm;
        row[n + 1] = *angle;
        return;
    }
    row[n..n + e].copy_from_slice(&s.engine_rpm);
    row[n + e..n + 2 * e].copy_from_slice(&s.propeller_angle_deg);
}

/// The signals as a dict name → float.
pub(crate) fn to_dict<'py>(py: Python<'py>, s: &Signals) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut err = None;
    s.for_each(|spec, engine, v| {
        if err.is_some() {
            return;
        }
        let r = match engine {
            None => d.set_item(spec.name(), v as f64),
            Some(i) => d.set_item(format!("{}{i}", spec.name()), v as f64),
        };
        if let Err(e) = r {
            err = Some(e);
        }
    });
    match err {
        Some(e) => Err(e),
        None => Ok(d),
    }
}

/// `pfc.SIGNAL_UNITS`: name → unit for the aircraft-wide signals, plus the per-engine templates
/// `EngineRPM_n` and `PropellerAngle_n`.
pub(crate) fn units_table<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for s in SIGNALS.iter().chain(&CONTACT_SIGNALS) {
        d.set_item(s.name(), s.unit().symbol())?;
    }
    d.set_item(
        format!("{}n", ENGINE_RPM.name()),
        ENGINE_RPM.unit().symbol(),
    )?;
    d.set_item(
        format!("{}n", PROPELLER_ANGLE.name()),
        PROPELLER_ANGLE.unit().symbol(),
    )?;
    Ok(d)
}

/// A dict of this aircraft's signal names → units, in column order.
pub(crate) fn units_dict<'py>(py: Python<'py>, engines: usize) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, unit) in names_and_units(engines) {
        d.set_item(name, unit)?;
    }
    Ok(d)
}
