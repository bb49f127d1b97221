//! `pfc.Sim`: one rapier world with one aircraft or a few, stepped from Python.
//!
//! Aircraft are addressed by their index (0 is the one the constructor adds; `add_aircraft`
//! returns the next). The properties `signals`, `state`, `surfaces`, `contacts` and `controls` are
//! those of aircraft 0; `get_signals(aircraft=i)` and friends read any other.
//!
//! `step(n)` releases the interpreter (other Python threads run meanwhile) for
//! `n >= DETACH_MIN_STEPS` (8), unless the wind is a Python callable, which needs it. Fewer steps
//! take a few microseconds, about what releasing and retaking the interpreter costs.
//!
//! A long `step(n)` or `run(seconds)` runs in chunks of [`STEPS_PER_SIGNAL_CHECK`] steps and
//! checks for Ctrl-C between two chunks, so a KeyboardInterrupt stops it within one chunk, at a
//! step boundary: `time`, `steps` and the state are those of the steps actually taken. While a
//! call runs, any other call on the same Sim (from its wind callback, or from another thread while
//! the interpreter is released) raises `BusyError` (see [`crate::busy`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use numpy::{PyArray2, PyArray3};
use pfc_core::aircraft::Aircraft;
use pfc_core::engine::MAX_ENGINES;
use pfc_rapier::debug::DebugLine;
use pfc_rapier::world::{AircraftId, World};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays;
use crate::busy;
use crate::contacts;
use crate::definition;
use crate::error::{Error, Result, guard, guard_py};
use crate::flight::{self, ControlArgs, Entry, Locked, StateArgs};
use crate::signals;
use crate::snapshot::{self, Kind, Owner, Snapshot};
use crate::wind::{self, ErrorSlot, WindArg};

/// From this many steps per call on, `step` releases the interpreter while it works.
pub(crate) const DETACH_MIN_STEPS: u64 = 8;

/// Steps between two checks for Ctrl-C in a long `step` or `run`. A trainer's step takes about
/// 2.4 µs, so a chunk runs for about 2.5 ms, the longest a KeyboardInterrupt waits; the check and
/// the release and retaking of the interpreter around each chunk cost under 0.5 µs (too little to
/// separate from the noise of `step(7)` against `step(8)`): under 0.02 % of the chunk.
pub(crate) const STEPS_PER_SIGNAL_CHECK: u64 = 1024;

/// Gives every Sim an identity, so a snapshot is only restored where it belongs.
static NEXT_UID: AtomicU64 = AtomicU64::new(1);

/// A simulation: a world with a ground and runway, one aircraft or more, and a wind.
#[pyclass(module = "pfc._pfc")]
pub(crate) struct Sim {
    world: Locked<World>,
    entries: Vec<Entry>,
    dt: f32,
    seed: u64,
    ccd: bool,
    wind: WindArg,
    wind_error: ErrorSlot,
    uid: u64,
}

impl Sim {
    fn build_world(&self, py: Python<'_>) -> World {
        let mut world = flight::new_world(self.dt, self.seed, self.ccd);
        world.set_weather(wind::source(&self.wind, py, &self.wind_error));
        for e in &self.entries {
            world.spawn(e.aircraft.clone(), &e.spawn);
        }
        world
    }

    /// What a snapshot of this Sim must match to be restored into it.
    fn owner(&self) -> Owner {
        Owner {
            kind: Kind::Sim,
            aircraft: self.entries.len(),
            dt: self.dt,
            ccd: self.ccd,
            fingerprint: snapshot::fingerprint(self.entries.iter().map(|e| e.aircraft.def())),
            wind: [0.0; 3],
            first_index: 0,
            fleet_size: None,
        }
    }

    /// The id of aircraft index `aircraft`, checked.
    pub(crate) fn id(&self, aircraft: i64) -> Result<AircraftId> {
        let n = self.entries.len();
        if aircraft >= 0 && (aircraft as usize) < n {
            Ok(AircraftId(aircraft as u32))
        } else {
            Err(Error::AircraftIndex {
                argument: "aircraft",
                index: aircraft,
                count: Some(n),
            })
        }
    }

    /// Run `n` steps in chunks of [`STEPS_PER_SIGNAL_CHECK`], checking for Ctrl-C (and any other
    /// signal handler) between two chunks: a KeyboardInterrupt stops the call at a step boundary,
    /// with every step either taken or not.
    fn run_steps(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let mut left = n;
        while left > 0 {
            let k = left.min(STEPS_PER_SIGNAL_CHECK);
            self.run_chunk(py, k)?;
            left -= k;
            if left > 0 {
                py.check_signals()?;
            }
        }
        Ok(())
    }

    /// Run `n` steps, with the interpreter released when the wind allows it.
    fn run_chunk(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        if self.wind.is_python() {
            for _ in 0..n {
                guard(|| {
                    self.world.get_mut().step();
                    Ok(())
                })?;
                if let Some(e) = wind::take_error(&self.wind_error) {
                    return Err(e);
                }
            }
            Ok(())
        } else if n < DETACH_MIN_STEPS {
            // A few steps take microseconds: releasing and retaking the interpreter would cost
            // about as much as the steps themselves.
            let world = self.world.get_mut();
            guard(|| {
                for _ in 0..n {
                    world.step();
                }
                Ok(())
            })
            .map_err(PyErr::from)
        } else {
            let world = self.world.get_mut();
            py.detach(|| {
                guard(|| {
                    for _ in 0..n {
                        world.step();
                    }
                    Ok(())
                })
            })
            .map_err(PyErr::from)
        }
    }

    /// The entry point shared by the constructor and `add_aircraft`.
    fn make_entry(aircraft: &Bound<'_, PyAny>) -> Result<Arc<Aircraft>> {
        let (_, a) = definition::aircraft(aircraft)?;
        Ok(Arc::new(a))
    }

    /// The fixed step, s.
    pub(crate) fn dt_real(&self) -> f32 {
        self.dt
    }

    /// The world, mutable.
    pub(crate) fn world_mut(&mut self) -> &mut World {
        self.world.get_mut()
    }
}

fn state_dict<'py>(py: Python<'py>, world: &World, id: AircraftId) -> PyResult<Bound<'py, PyDict>> {
    let s = world.body_state(id).map_err(Error::from)?;
    let wind = world.flight(id).map_err(Error::from)?.output().wind;
    let d = PyDict::new(py);
    d.set_item("position", arrays::array3(py, &s.position))?;
    d.set_item("velocity", arrays::array3(py, &s.linear_velocity))?;
    d.set_item(
        "attitude",
        arrays::array(py, arrays::quat_xyzw(&s.orientation)),
    )?;
    d.set_item("angular_velocity", arrays::array3(py, &s.angular_velocity))?;
    d.set_item("wind", arrays::array3(py, &wind))?;
    Ok(d)
}

fn surfaces_list<'py>(
    py: Python<'py>,
    world: &World,
    id: AircraftId,
) -> PyResult<Bound<'py, PyList>> {
    let flight = world.flight(id).map_err(Error::from)?;
    let aircraft = flight.aircraft();
    let list = PyList::empty(py);
    for (p, s) in aircraft
        .panels()
        .iter()
        .zip(flight.output().surfaces.iter())
    {
        let d = PyDict::new(py);
        d.set_item("name", &aircraft.def().surfaces[p.surface].name)?;
        d.set_item("mirrored", p.mirrored)?;
        d.set_item("alpha_deg", s.alpha_deg as f64)?;
        d.set_item("deflection_deg", s.deflection_deg as f64)?;
        d.set_item("cl", s.cl as f64)?;
        d.set_item("cd", s.cd as f64)?;
        d.set_item("cm", s.cm as f64)?;
        d.set_item("airspeed", s.airspeed as f64)?;
        d.set_item("force", arrays::array3(py, &s.force))?;
        d.set_item("point", arrays::array3(py, &s.point))?;
        list.append(d)?;
    }
    Ok(list)
}

/// `(segments [M, 2, 3], colors [M, 4])`, float32.
pub(crate) type LineArrays<'py> = (Bound<'py, PyArray3<f32>>, Bound<'py, PyArray2<f32>>);

/// Debug lines as `(segments [M, 2, 3], colors [M, 4])` float32 arrays.
pub(crate) fn lines_to_arrays<'py>(
    py: Python<'py>,
    lines: &[DebugLine],
) -> PyResult<LineArrays<'py>> {
    let segs: Vec<Vec<Vec<f32>>> = lines
        .iter()
        .map(|l| vec![l.a.to_vec(), l.b.to_vec()])
        .collect();
    let cols: Vec<Vec<f32>> = lines.iter().map(|l| l.color.to_vec()).collect();
    let segments = if segs.is_empty() {
        PyArray3::zeros(py, [0, 2, 3], false)
    } else {
        PyArray3::from_vec3(py, &segs)?
    };
    let colors = if cols.is_empty() {
        PyArray2::zeros(py, [0, 4], false)
    } else {
        PyArray2::from_vec2(py, &cols)?
    };
    Ok((segments, colors))
}

#[pymethods]
impl Sim {
    #[new]
    #[pyo3(signature = (aircraft=None, *, seed=0, dt=1.0/120.0, wind=None, ccd=true),
           text_signature = "(aircraft='trainer', *, seed=0, dt=0.008333333333333333, wind=None, ccd=True)")]
    fn new(
        py: Python<'_>,
        aircraft: Option<&Bound<'_, PyAny>>,
        seed: i128,
        dt: f64,
        wind: Option<&Bound<'_, PyAny>>,
        ccd: bool,
    ) -> PyResult<Self> {
        let wind_arg = wind::parse(wind)?;
        guard_py(|| {
            let dt = flight::dt_arg(dt)?;
            let seed = flight::seed_arg(seed)?;
            let a = match aircraft {
                Some(obj) => Self::make_entry(obj)?,
                None => Arc::new(pfc_rapier::presets::trainer()),
            };
            let spawn = flight::spawn_on_ground(&a, pfc_core::math::Vec3::zeros());
            let mut sim = Sim {
                world: Locked::new(flight::new_world(dt, seed, ccd)),
                entries: vec![Entry { aircraft: a, spawn }],
                dt,
                seed,
                ccd,
                wind: wind_arg,
                wind_error: ErrorSlot::default(),
                uid: NEXT_UID.fetch_add(1, Ordering::Relaxed),
            };
            sim.world = Locked::new(sim.build_world(py));
            Ok(sim)
        })
    }

    /// Add an aircraft (on the runway at rest, or where `position`/`velocity`/`attitude` say);
    /// returns its index.
    #[pyo3(signature = (aircraft=None, *, position=None, velocity=None, attitude=None, angular_velocity=None),
           text_signature = "($self, aircraft='trainer', *, position=None, velocity=None, attitude=None, angular_velocity=None)")]
    fn add_aircraft(
        slf: &Bound<'_, Self>,
        aircraft: Option<&Bound<'_, PyAny>>,
        position: Option<&Bound<'_, PyAny>>,
        velocity: Option<&Bound<'_, PyAny>>,
        attitude: Option<&Bound<'_, PyAny>>,
        angular_velocity: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        // The arguments are read (which may run Python code) before the Sim is borrowed.
        let (a, spawn) = guard(|| {
            let a = match aircraft {
                Some(obj) => Self::make_entry(obj)?,
                None => Arc::new(pfc_rapier::presets::trainer()),
            };
            let mut spawn = flight::spawn_on_ground(&a, pfc_core::math::Vec3::zeros());
            if let Some(p) = position {
                spawn.pose.position = arrays::vec3("position", p)?;
            }
            if let Some(q) = attitude {
                spawn.pose.orientation = arrays::quat("attitude", q)?;
            }
            if let Some(v) = velocity {
                spawn.velocity = arrays::vec3("velocity", v)?;
            }
            if let Some(w) = angular_velocity {
                spawn.angular_velocity = arrays::vec3("angular_velocity", w)?;
            }
            Ok((a, spawn))
        })?;
        let mut this = busy::write(slf)?;
        Ok(guard(|| {
            let id = this.world.get_mut().spawn(a.clone(), &spawn);
            this.entries.push(Entry { aircraft: a, spawn });
            Ok(id.0 as usize)
        })?)
    }

    /// How many aircraft this simulation flies.
    #[getter]
    fn aircraft_count(slf: &Bound<'_, Self>) -> PyResult<usize> {
        Ok(busy::read(slf)?.entries.len())
    }

    /// The fixed step, s.
    #[getter]
    fn dt(slf: &Bound<'_, Self>) -> PyResult<f64> {
        Ok(busy::read(slf)?.dt as f64)
    }

    /// The seed of the gust phases.
    #[getter]
    fn seed(slf: &Bound<'_, Self>) -> PyResult<u64> {
        Ok(busy::read(slf)?.seed)
    }

    /// Simulation time, s.
    #[getter]
    fn time(slf: &Bound<'_, Self>) -> PyResult<f64> {
        Ok(busy::read(slf)?.world.get().time())
    }

    /// Continuous collision detection on the aircraft (see `Sim(ccd=)`).
    #[getter]
    fn ccd(slf: &Bound<'_, Self>) -> PyResult<bool> {
        Ok(busy::read(slf)?.ccd)
    }

    /// Fixed steps taken since the start (or the last reset).
    #[getter]
    fn steps(slf: &Bound<'_, Self>) -> PyResult<u64> {
        Ok(busy::read(slf)?.world.get().steps())
    }

    /// Set the controls of one aircraft, clamped to their ranges (pitch, roll, yaw to [-1, 1],
    /// throttle, flaps and the toe brakes to [0, 1]); omitted ones keep their value. `brakes`
    /// sets both brakes.
    #[pyo3(signature = (
        *, pitch=None, roll=None, yaw=None, throttle=None, flaps=None, brake_left=None,
        brake_right=None, brakes=None, aircraft=0
    ))]
    #[allow(clippy::too_many_arguments)]
    fn set_controls(
        slf: &Bound<'_, Self>,
        pitch: Option<f64>,
        roll: Option<f64>,
        yaw: Option<f64>,
        throttle: Option<f64>,
        flaps: Option<f64>,
        brake_left: Option<f64>,
        brake_right: Option<f64>,
        brakes: Option<f64>,
        aircraft: i64,
    ) -> PyResult<()> {
        let mut this = busy::write(slf)?;
        Ok(guard(|| {
            let id = this.id(aircraft)?;
            let args = ControlArgs {
                pitch,
                roll,
                yaw,
                throttle,
                flaps,
                brake_left,
                brake_right,
                brakes,
            };
            let world = this.world.get_mut();
            let c = args.over(world.inputs(id)?.controls)?;
            // Stored clamped: `controls` reads back what the core flies (the core clamps again,
            // which changes nothing, so the numbers are the same as storing them raw).
            world.set_controls(id, c.clamped())?;
            Ok(())
        })?)
    }

    /// The commanded controls of one aircraft.
    #[pyo3(signature = (aircraft=0))]
    fn get_controls<'py>(slf: &Bound<'py, Self>, aircraft: i64) -> PyResult<Bound<'py, PyDict>> {
        let this = busy::read(slf)?;
        let id = this.id(aircraft)?;
        let inputs = this.world.get().inputs(id).map_err(Error::from)?;
        flight::controls_dict(slf.py(), &inputs.controls)
    }

    /// The commanded controls of aircraft 0.
    #[getter(controls)]
    fn controls_of_first<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        Self::get_controls(slf, 0)
    }

    /// Set hull health (0..1, scales thrust), destroyed (no thrust; a static engine's RPM snaps
    /// to 0, a propeller coasts down) and the failed engines (numbers 1..n, as in
    /// `EngineRPM_n`); omitted ones keep their value.
    #[pyo3(signature = (*, hull=None, destroyed=None, failed_engines=None, aircraft=0))]
    fn set_health(
        slf: &Bound<'_, Self>,
        hull: Option<f64>,
        destroyed: Option<bool>,
        failed_engines: Option<&Bound<'_, PyAny>>,
        aircraft: i64,
    ) -> PyResult<()> {
        let failed = failed_engines
            .map(|e| arrays::ints("failed_engines", e, MAX_ENGINES))
            .transpose()?;
        let mut this = busy::write(slf)?;
        let this = &mut *this;
        Ok(guard(|| {
            let id = this.id(aircraft)?;
            let engines = this.entries[id.0 as usize].aircraft.engine_count();
            let world = this.world.get_mut();
            let inputs = flight::health_over(world.inputs(id)?, engines, hull, destroyed, failed)?;
            world.set_inputs(id, inputs)?;
            Ok(())
        })?)
    }

    /// Hull health, destroyed and failed engines of one aircraft.
    #[pyo3(signature = (aircraft=0))]
    fn get_health<'py>(slf: &Bound<'py, Self>, aircraft: i64) -> PyResult<Bound<'py, PyDict>> {
        let this = busy::read(slf)?;
        let id = this.id(aircraft)?;
        let inputs = this.world.get().inputs(id).map_err(Error::from)?;
        flight::health_dict(
            slf.py(),
            &inputs,
            this.entries[id.0 as usize].aircraft.engine_count(),
        )
    }

    /// Advance `n` fixed steps of `dt`.
    #[pyo3(signature = (n=1))]
    fn step(slf: &Bound<'_, Self>, n: i64) -> PyResult<()> {
        if n < 0 {
            return Err(Error::argument("n", format!("must be >= 0, got {n}")).into());
        }
        busy::write(slf)?.run_steps(slf.py(), n as u64)
    }

    /// Advance by `seconds` of simulated time (rounded to whole steps).
    fn run(slf: &Bound<'_, Self>, seconds: f64) -> PyResult<()> {
        // Only counted in float64 (`seconds / dt` steps), never stored in float32, so any finite
        // value is a duration; 1e300 s is as good as forever, and Ctrl-C stops it.
        if !seconds.is_finite() {
            return Err(Error::argument(
                "seconds",
                format!("must be finite, got {}", arrays::py_float(seconds)),
            )
            .into());
        }
        if seconds < 0.0 {
            return Err(Error::argument(
                "seconds",
                format!("must be >= 0, got {}", arrays::py_float(seconds)),
            )
            .into());
        }
        let mut this = busy::write(slf)?;
        // Saturates at u64::MAX steps for an absurd `seconds`: Ctrl-C still stops it.
        let n = (seconds / this.dt as f64).round() as u64;
        this.run_steps(slf.py(), n)
    }

    /// The instrument signals of one aircraft (docs/model.md §10 names; units in `signal_units`).
    #[pyo3(signature = (aircraft=0))]
    fn get_signals<'py>(slf: &Bound<'py, Self>, aircraft: i64) -> PyResult<Bound<'py, PyDict>> {
        let this = busy::read(slf)?;
        let id = this.id(aircraft)?;
        signals::to_dict(slf.py(), this.world.get().signals(id).map_err(Error::from)?)
    }

    /// The instrument signals of aircraft 0.
    #[getter(signals)]
    fn signals_of_first<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        Self::get_signals(slf, 0)
    }

    /// Signal name → unit for aircraft 0 (every name `signals` has).
    #[getter]
    fn signal_units<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let engines = busy::read(slf)?.entries[0].aircraft.engine_count();
        signals::units_dict(slf.py(), engines)
    }

    /// What of one aircraft touched the ground in the last step, its first touchdown and whether
    /// it crashed (`pfc.types.Contacts`; docs/python.md, Touchdown and crash events).
    #[pyo3(signature = (aircraft=0))]
    fn get_contacts<'py>(slf: &Bound<'py, Self>, aircraft: i64) -> PyResult<Bound<'py, PyDict>> {
        let this = busy::read(slf)?;
        let id = this.id(aircraft)?;
        contacts::to_dict(
            slf.py(),
            this.world.get().contacts(id).map_err(Error::from)?,
        )
    }

    /// The contacts of aircraft 0.
    #[getter(contacts)]
    fn contacts_of_first<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        Self::get_contacts(slf, 0)
    }

    /// The body state of one aircraft: `position` (m), `velocity` (m/s), `attitude` (quaternion
    /// x, y, z, w, body to world), `angular_velocity` (rad/s) and `wind` (m/s), world frame.
    #[pyo3(signature = (aircraft=0))]
    fn get_state<'py>(slf: &Bound<'py, Self>, aircraft: i64) -> PyResult<Bound<'py, PyDict>> {
        let this = busy::read(slf)?;
        let id = this.id(aircraft)?;
        state_dict(slf.py(), &this.world.get(), id)
    }

    /// The body state of aircraft 0.
    #[getter(state)]
    fn state_of_first<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        Self::get_state(slf, 0)
    }

    /// Teleport one aircraft: the given parts of its state replace the current ones.
    #[pyo3(signature = (*, position=None, velocity=None, attitude=None, angular_velocity=None, aircraft=0))]
    fn set_state(
        slf: &Bound<'_, Self>,
        position: Option<&Bound<'_, PyAny>>,
        velocity: Option<&Bound<'_, PyAny>>,
        attitude: Option<&Bound<'_, PyAny>>,
        angular_velocity: Option<&Bound<'_, PyAny>>,
        aircraft: i64,
    ) -> PyResult<()> {
        let args = guard(|| {
            Ok(StateArgs {
                position: position.map(|p| arrays::vec3("position", p)).transpose()?,
                velocity: velocity.map(|p| arrays::vec3("velocity", p)).transpose()?,
                attitude: attitude.map(|p| arrays::quat("attitude", p)).transpose()?,
                angular_velocity: angular_velocity
                    .map(|p| arrays::vec3("angular_velocity", p))
                    .transpose()?,
            })
        })?;
        let mut this = busy::write(slf)?;
        Ok(guard(|| {
            let id = this.id(aircraft)?;
            args.apply(this.world.get_mut(), id)
        })?)
    }

    /// Each panel of one aircraft after the last step: name, mirrored, alpha_deg, deflection_deg,
    /// cl, cd, cm, airspeed (m/s), force (N, world) and point (m, world).
    #[pyo3(signature = (aircraft=0))]
    fn get_surfaces<'py>(slf: &Bound<'py, Self>, aircraft: i64) -> PyResult<Bound<'py, PyList>> {
        let this = busy::read(slf)?;
        let id = this.id(aircraft)?;
        surfaces_list(slf.py(), &this.world.get(), id)
    }

    /// The panels of aircraft 0.
    #[getter(surfaces)]
    fn surfaces_of_first<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyList>> {
        Self::get_surfaces(slf, 0)
    }

    /// Debug-draw segments `[M, 2, 3]` (m, world) and RGBA colors `[M, 4]` of one aircraft, or of
    /// all with `aircraft=None`.
    #[pyo3(signature = (aircraft=None))]
    fn debug_lines<'py>(
        slf: &Bound<'py, Self>,
        aircraft: Option<i64>,
    ) -> PyResult<LineArrays<'py>> {
        let this = busy::read(slf)?;
        let mut lines = Vec::new();
        let ids: Vec<AircraftId> = match aircraft {
            Some(i) => vec![this.id(i)?],
            None => (0..this.entries.len() as u32).map(AircraftId).collect(),
        };
        let world = this.world.get();
        for id in ids {
            world.debug_lines(id, &mut lines).map_err(Error::from)?;
        }
        lines_to_arrays(slf.py(), &lines)
    }

    /// Put one aircraft in trimmed flight at `airspeed` (m/s) and `altitude` (m) over where it
    /// is, keeping its heading, on the flight path `flight_path_deg` (deg, positive climbing; 0 is
    /// level), with the flap lever at `flaps` (0..1) and the flaps already at its angle, and set
    /// its controls; returns the trim.
    #[pyo3(signature = (airspeed=50.0, altitude=1000.0, *, flaps=0.0, flight_path_deg=0.0, aircraft=0))]
    fn trim<'py>(
        slf: &Bound<'py, Self>,
        airspeed: f64,
        altitude: f64,
        flaps: f64,
        flight_path_deg: f64,
        aircraft: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut this = busy::write(slf)?;
        let t = guard(|| {
            let id = this.id(aircraft)?;
            let a = this.entries[id.0 as usize].aircraft.clone();
            let req = flight::TrimRequest {
                airspeed,
                altitude,
                flaps,
                flight_path_deg,
            };
            let t = flight::solve_trim(&a, &req)?;
            this.world.get_mut().retrim(id, &t)?;
            Ok(t)
        })?;
        flight::trim_dict(slf.py(), &t)
    }

    /// Give one aircraft a steady wind of its own, `wind` (3 floats, m/s, world frame), on top of
    /// the constructor's `wind`; it reads the sum from its next read of the weather (every 0.5 s)
    /// and `trim` trims against it. Kept by `reset`, saved by `snapshot`.
    #[pyo3(signature = (wind, *, aircraft=0))]
    fn set_wind(slf: &Bound<'_, Self>, wind: &Bound<'_, PyAny>, aircraft: i64) -> PyResult<()> {
        let w = arrays::vec3("wind", wind)?;
        let mut this = busy::write(slf)?;
        Ok(guard(|| {
            let id = this.id(aircraft)?;
            Ok(this.world.get_mut().set_aircraft_wind(id, w)?)
        })?)
    }

    /// Start again: every aircraft back where it was added, time 0, each keeping its own wind
    /// (`set_wind`); `seed` changes the gust seed.
    #[pyo3(signature = (*, seed=None))]
    fn reset(slf: &Bound<'_, Self>, seed: Option<i128>) -> PyResult<()> {
        let seed = seed.map(flight::seed_arg).transpose()?;
        let mut this = busy::write(slf)?;
        if let Some(s) = seed {
            this.seed = s;
        }
        wind::take_error(&this.wind_error);
        let world = guard_py(|| {
            let mut world = this.build_world(slf.py());
            flight::carry_winds(&this.world.get(), &mut world)?;
            Ok(world)
        })?;
        this.world = Locked::new(world);
        Ok(())
    }

    /// The exact state of the simulation and its seed, for `restore`.
    fn snapshot(slf: &Bound<'_, Self>) -> PyResult<Snapshot> {
        let this = busy::read(slf)?;
        Ok(guard(|| {
            let world = vec![this.world.get().snapshot()];
            Ok(Snapshot::new(
                world,
                this.uid,
                this.owner(),
                this.seed,
                Vec::new(),
            ))
        })?)
    }

    /// Return to a snapshot of this simulation, or one read back with `Snapshot.from_bytes`
    /// from a Sim of the same aircraft, `dt` and `ccd`; the run continues bit-identically.
    fn restore(slf: &Bound<'_, Self>, snapshot: PyRef<'_, Snapshot>) -> PyResult<()> {
        let mut this = busy::write(slf)?;
        Ok(guard(|| {
            snapshot.check(this.uid, &this.owner())?;
            this.world.get_mut().restore(snapshot.world());
            this.seed = snapshot.seed();
            Ok(())
        })?)
    }

    /// The validated definition of one aircraft as a dict (the TOML schema).
    #[pyo3(signature = (aircraft=0))]
    fn definition<'py>(slf: &Bound<'py, Self>, aircraft: i64) -> PyResult<Bound<'py, PyAny>> {
        let this = busy::read(slf)?;
        let id = this.id(aircraft)?;
        definition::to_dict(slf.py(), this.entries[id.0 as usize].aircraft.def())
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let this = busy::read(slf)?;
        Ok(format!(
            "Sim(aircraft={:?}, n={}, seed={}, dt={}, time={:.3})",
            this.entries[0].aircraft.def().name,
            this.entries.len(),
            this.seed,
            this.dt,
            this.world.get().time()
        ))
    }
}
