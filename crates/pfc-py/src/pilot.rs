//! `pfc.Pilot`: pfc-rapier's scripted pilot (takeoff → climb → turn → cruise), the same small
//! autopilot as the Rust examples, driving one aircraft of a `Sim`. `pfc fly` uses it.

use pfc_rapier::pilot::{MissionConfig, ScriptedFlight};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays;
use crate::error::{Result, guard};
use crate::flight;
use crate::sim::Sim;

/// The scripted mission pilot.
#[pyclass(module = "pfc._pfc")]
pub(crate) struct Pilot {
    inner: ScriptedFlight,
}

fn config(
    target_altitude: f64,
    turn_deg: f64,
    turn_bank_deg: f64,
    climb_pitch_deg: f64,
    rotate_speed_kmh: f64,
    cruise_speed_kmh: f64,
) -> Result<MissionConfig> {
    Ok(MissionConfig {
        target_altitude_m: arrays::finite("target_altitude", target_altitude)?,
        turn_deg: arrays::finite("turn_deg", turn_deg)?,
        turn_bank_deg: arrays::finite("turn_bank_deg", turn_bank_deg)?,
        climb_pitch_deg: arrays::finite("climb_pitch_deg", climb_pitch_deg)?,
        rotate_speed_kmh: arrays::finite("rotate_speed_kmh", rotate_speed_kmh)?,
        cruise_speed_kmh: arrays::finite("cruise_speed_kmh", cruise_speed_kmh)?,
        ..MissionConfig::default()
    })
}

#[pymethods]
impl Pilot {
    #[new]
    #[pyo3(signature = (*, target_altitude=300.0, turn_deg=180.0, turn_bank_deg=25.0, climb_pitch_deg=8.0, rotate_speed_kmh=100.0, cruise_speed_kmh=180.0))]
    fn new(
        target_altitude: f64,
        turn_deg: f64,
        turn_bank_deg: f64,
        climb_pitch_deg: f64,
        rotate_speed_kmh: f64,
        cruise_speed_kmh: f64,
    ) -> PyResult<Self> {
        let c = config(
            target_altitude,
            turn_deg,
            turn_bank_deg,
            climb_pitch_deg,
            rotate_speed_kmh,
            cruise_speed_kmh,
        )?;
        Ok(Self {
            inner: ScriptedFlight::new(c),
        })
    }

    /// Read the aircraft's signals, compute this tick's controls and set them; returns them.
    #[pyo3(signature = (sim, aircraft=0))]
    fn fly<'py>(
        &mut self,
        py: Python<'py>,
        mut sim: PyRefMut<'py, Sim>,
        aircraft: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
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
