//! `pfc.Pilot`: pfc-rapier's scripted pilot (takeoff → climb → turn → cruise), the same small
//! autopilot as the Rust examples, driving one aircraft of a `Sim`. `pfc fly` uses it.

use pfc_core::math::Real;
use pfc_rapier::pilot::{MissionConfig, ScriptedFlight};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays;
use crate::busy;
use crate::error::{Result, guard};
use crate::flight;
use crate::sim::Sim;

/// The scripted mission pilot.
#[pyclass(module = "pfc._pfc")]
pub(crate) struct Pilot {
    inner: ScriptedFlight,
    /// The mission it was made with.
    config: MissionConfig,
}

/// The mission arguments of `Pilot(...)`, their `MissionConfig` fields and their docs, in order.
/// The defaults are `MissionConfig::default()`'s; `Pilot.DEFAULTS` shows them.
type Field = (&'static str, fn(&mut MissionConfig) -> &mut Real);
const FIELDS: [Field; 6] = [
    ("target_altitude", |c| &mut c.target_altitude_m),
    ("turn_deg", |c| &mut c.turn_deg),
    ("turn_bank_deg", |c| &mut c.turn_bank_deg),
    ("climb_pitch_deg", |c| &mut c.climb_pitch_deg),
    ("rotate_speed_kmh", |c| &mut c.rotate_speed_kmh),
    ("cruise_speed_kmh", |c| &mut c.cruise_speed_kmh),
];

/// `MissionConfig::default()` with the given arguments replaced (each must be finite).
fn config(args: [Option<f64>; 6]) -> Result<MissionConfig> {
    let mut c = MissionConfig::default();
    for ((name, field), v) in FIELDS.iter().zip(args) {
        if let Some(v) = v {
            *field(&mut c) = arrays::finite(name, v)?;
        }
    }
    Ok(c)
}

/// The arguments of a configuration as a dict name → value.
fn config_dict<'py>(py: Python<'py>, c: &MissionConfig) -> PyResult<Bound<'py, PyDict>> {
    let mut c = *c;
    let d = PyDict::new(py);
    for (name, field) in FIELDS {
        d.set_item(name, f64::from(*field(&mut c)))?;
    }
    Ok(d)
}

#[pymethods]
impl Pilot {
    /// Omitted arguments take pfc-rapier's `MissionConfig::default()` (see `Pilot.DEFAULTS`).
    #[new]
    #[pyo3(signature = (*, target_altitude=None, turn_deg=None, turn_bank_deg=None, climb_pitch_deg=None, rotate_speed_kmh=None, cruise_speed_kmh=None))]
    fn new(
        target_altitude: Option<f64>,
        turn_deg: Option<f64>,
        turn_bank_deg: Option<f64>,
        climb_pitch_deg: Option<f64>,
        rotate_speed_kmh: Option<f64>,
        cruise_speed_kmh: Option<f64>,
    ) -> PyResult<Self> {
        let c = config([
            target_altitude,
            turn_deg,
            turn_bank_deg,
            climb_pitch_deg,
            rotate_speed_kmh,
            cruise_speed_kmh,
        ])?;
        Ok(Self {
            inner: ScriptedFlight::new(c),
            config: c,
        })
    }

    /// The default mission (pfc-rapier's `MissionConfig::default()`): argument name → value, in
    /// the arguments' units (m, deg, km/h). A read-only mapping.
    #[classattr]
    #[allow(non_snake_case)]
    fn DEFAULTS(py: Python<'_>) -> PyResult<Py<PyAny>> {
        let d = config_dict(py, &MissionConfig::default())?;
        let proxy = py
            .import("types")?
            .getattr("MappingProxyType")?
            .call1((d,))?;
        Ok(proxy.unbind())
    }

    /// The mission this pilot flies: argument name → value (m, deg, km/h).
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        config_dict(py, &self.config)
    }

    /// Read the aircraft's signals, compute this tick's controls and set them; returns them.
    /// A `sim` in the middle of one of its own calls raises `BusyError` (see [`crate::busy`]);
    /// the pilot itself calls no Python, so nothing can re-enter it.
    #[pyo3(signature = (sim, aircraft=0))]
    fn fly<'py>(
        &mut self,
        py: Python<'py>,
        sim: &Bound<'py, Sim>,
        aircraft: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut sim = busy::write(sim)?;
        let c = guard(|| {
            let dt = sim.dt_real();
            let id = sim.id(aircraft)?;
            let world = sim.world_mut();
            let c = self.inner.update(world.signals(id)?, dt);
            world.set_controls(id, c)?;
            Ok(c)
        })?;
        flight::controls_dict(py, &c)
    }

    /// The mission phase: `takeoff`, `rotate`, `climb`, `turn` or `cruise`.
    #[getter]
    fn phase(&self) -> &'static str {
        self.inner.phase().name()
    }

    /// How far the turn has come, deg.
    #[getter]
    fn turned_deg(&self) -> f64 {
        self.inner.turned_deg() as f64
    }

    fn __repr__(&self) -> String {
        format!("Pilot(phase={:?})", self.inner.phase().name())
    }
}
