//! `pfc.Fleet`: N aircraft of one type stepped per call, in parallel, for reinforcement learning.
//!
//! The aircraft are split into contiguous chunks, one rapier world per chunk, at least
//! [`fleet_shard::WORLDS_PER_THREAD`] chunks per thread and at most
//! [`fleet_shard::MAX_AIRCRAFT_PER_WORLD`] aircraft each
//! (see [`crate::fleet_shard`], also for a Fleet that is one shard of a larger fleet); `step`
//! releases the interpreter and steps the worlds on rayon's threads (the global pool, or a pool
//! of its own with `threads=`). Aircraft never collide with each other (a
//! pfc-rapier rule), so an aircraft flies exactly as it would alone: aircraft `i` of
//! `Fleet(seed=s)` in flight is bit-identical to the single aircraft of `Sim(seed=s + i)` started in
//! the same state (see [`crate::flight`] for the gust seeds; on the ground rapier's contact solver
//! also depends on the other aircraft of the world, so there they agree to within rounding).
//!
//! Arrays (all float32, preallocated once, filled in place by every call, never copied):
//!
//! | attribute | shape | contents |
//! |---|---|---|
//! | `controls` | [N, 7] | pitch, roll, yaw, throttle, flaps, brake_left, brake_right: the commands in force (writable) |
//! | `observations` | [N, 13] | `OBSERVATION_COLUMNS`: position, velocity, attitude (x, y, z, w), angular velocity |
//! | `signal_array` | [N, S] | every signal, in the order of `signal_columns` |
//! | `signals` | dict of `[N]` | name → a column view of `signal_array` |
//!
//! `trim(indices=)` and `set_wind` (each aircraft's own steady wind, read back in `aircraft_wind`)
//! work on some aircraft and leave the others as they are: see [`crate::fleet_trim`].
//!
//! `observations`, `signal_array` and the `signals` views are read-only views of buffers only the
//! Fleet writes; copy them to keep a step's values. Each call borrows the arrays it writes first
//! ([`Buffers`]), so one that Python made read-only or reshaped in place raises `ArgumentError`
//! naming it before anything changes.
//!
//! A long `step(n=...)` runs in passes of [`steps_per_signal_check`] steps over every world and
//! checks for Ctrl-C between two passes. A KeyboardInterrupt stops every world at the same step
//! boundary and fills the arrays for it, so `steps`, `time`, `observations` and `signals` agree
//! with the steps every aircraft actually took. Any call on the Fleet while `step` runs (from
//! another thread, or a signal handler) raises `BusyError` (see [`crate::busy`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use numpy::PyArray2;
use pfc_core::aircraft::Aircraft;
use pfc_core::math::{Real, Vec3};
use pfc_core::wind::ConstantWind;
use pfc_rapier::world::Spawn;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PySlice, PyTuple};

use crate::arrays;
use crate::busy;
use crate::chunk::{self, Buffers, CTRL, Chunk, OBS, Pass, grid_offset};
use crate::contacts;
use crate::definition;
use crate::error::{Error, Result, guard, guard_py};
use crate::fleet_args;
use crate::fleet_shard;
use crate::fleet_trim::{self, DEFAULT_AIRSPEED_MS, DEFAULT_ALTITUDE_M, PerRow};
use crate::flight::{self, Locked};
use crate::signals;
use crate::snapshot::{self, Kind, Owner, Snapshot};
use crate::wind::{self, WindArg};

/// Aircraft-steps in one pass of a long `step` between two checks for Ctrl-C. A trainer's
/// aircraft-step in flight takes about 0.87 µs of one core, so a pass of 2¹⁶ runs for about 28 ms
/// on two cores (64 steps of 1024 aircraft; 0.2 s for a Fleet of one), the longest a
/// KeyboardInterrupt waits. A pass costs at most 17 µs besides its steps (a whole `step(n=0)` call
/// of a one-aircraft Fleet: releasing the interpreter, handing the worlds to rayon): 0.06 %.
pub(crate) const AIRCRAFT_STEPS_PER_SIGNAL_CHECK: u64 = 1 << 16;

/// Steps per pass of a long `step` of `n` aircraft: [`AIRCRAFT_STEPS_PER_SIGNAL_CHECK`] shared
/// out, at least 1.
pub(crate) fn steps_per_signal_check(n: usize) -> u64 {
    (AIRCRAFT_STEPS_PER_SIGNAL_CHECK / n.max(1) as u64).max(1)
}

static NEXT_UID: AtomicU64 = AtomicU64::new(1 << 32);

/// N aircraft of one type, stepped together.
#[pyclass(module = "pfc._pfc")]
pub(crate) struct Fleet {
    chunks: Locked<Vec<Chunk>>,
    aircraft: Arc<Aircraft>,
    n: usize,
    dt: Real,
    seed: u64,
    /// Aircraft 0 is aircraft `first_index` of the whole fleet ([`crate::fleet_shard`]).
    first_index: usize,
    /// The whole fleet's size when this Fleet is a shard of it.
    fleet_size: Option<usize>,
    ccd: bool,
    wind: Vec3,
    threads: usize,
    pool: Option<Arc<rayon::ThreadPool>>,
    uid: u64,
    controls: Py<PyArray2<f32>>,
    /// The controls of the step being run (a copy, reused from step to step).
    ctrl_buf: Vec<f32>,
    obs_buf: Py<PyArray2<f32>>,
    sig_buf: Py<PyArray2<f32>>,
    observations: Py<PyAny>,
    signal_array: Py<PyAny>,
    signals: Py<PyDict>,
    signal_columns: Vec<String>,
}

impl Fleet {
    /// The start of aircraft `i`: that of aircraft `first_index + i` of the whole fleet.
    fn spawn(&self, i: usize) -> Spawn {
        let g = self.first_index + i;
        let offset = grid_offset(g, self.fleet_size.unwrap_or(self.n));
        flight::spawn_on_ground(&self.aircraft, offset)
            .gust_seed(flight::fleet_gust_seed(self.seed, g))
    }

    /// The aircraft count of each world ([`fleet_shard::world_sizes`]).
    fn layout(&self) -> Vec<usize> {
        fleet_shard::world_sizes(self.n, self.threads, self.first_index, self.fleet_size)
    }

    /// What a snapshot of this Fleet must match to be restored into it.
    fn owner(&self) -> Owner {
        Owner {
            kind: Kind::Fleet,
            aircraft: self.n,
            dt: self.dt,
            ccd: self.ccd,
            fingerprint: snapshot::fingerprint([self.aircraft.def()]),
            wind: [self.wind.x, self.wind.y, self.wind.z],
            first_index: self.first_index,
            fleet_size: self.fleet_size,
        }
    }

    /// Fresh worlds with every aircraft at its start.
    fn build(&self) -> Vec<Chunk> {
        let sizes = self.layout();
        let mut chunks = Vec::with_capacity(sizes.len());
        let mut first = 0;
        for count in sizes {
            let mut world = flight::new_world(self.dt, self.seed, self.ccd);
            world.set_weather(Box::new(ConstantWind(self.wind)));
            for i in first..first + count {
                world.spawn(self.aircraft.clone(), &self.spawn(i));
            }
            chunks.push(Chunk {
                world,
                first,
                count,
            });
            first += count;
        }
        chunks
    }

    /// Borrow the observations and signals arrays for one call, and the controls array when
    /// `controls` (the call writes it), checked.
    fn buffers<'py>(&self, py: Python<'py>, controls: bool) -> Result<Buffers<'py>> {
        Buffers::new(
            controls.then(|| self.controls.bind(py)),
            self.obs_buf.bind(py),
            self.sig_buf.bind(py),
            self.n,
            self.signal_columns.len(),
        )
    }

    /// Refill `observations` and `signals` from the worlds (outside `step`).
    fn refresh(&mut self, bufs: &mut Buffers<'_>) -> Result<()> {
        let (o, s) = bufs.outputs()?;
        let s_cols = self.signal_columns.len();
        for c in self.chunks.get_mut().iter() {
            c.write(
                &mut o[c.first * OBS..(c.first + c.count) * OBS],
                &mut s[c.first * s_cols..(c.first + c.count) * s_cols],
            )?;
        }
        Ok(())
    }

    /// Fleet indices from an `indices` argument (see [`fleet_args::indices`]).
    fn indices(&self, indices: Option<&Bound<'_, PyAny>>) -> Result<Vec<usize>> {
        fleet_args::indices(indices, self.n)
    }

    /// One `pass` over every world, in parallel ([`chunk::run_parallel`]).
    fn run_parallel(&mut self, c: &[f32], o: &mut [f32], s: &mut [f32], pass: Pass) -> Result<()> {
        let s_cols = self.signal_columns.len();
        let pool = self.pool.as_deref();
        chunk::run_parallel(self.chunks.get_mut(), pool, (c, o, s), s_cols, pass)
    }

    /// `step`: the controls in `ctrl` (read, checked and clamped), then `n` steps in passes of
    /// [`steps_per_signal_check`] without the interpreter, checking for Ctrl-C between two.
    fn run_steps(
        &mut self,
        py: Python<'_>,
        bufs: &mut Buffers<'_>,
        ctrl: &[f32],
        n: u64,
    ) -> PyResult<()> {
        let (o, s) = bufs.outputs()?;
        let per_pass = steps_per_signal_check(self.n);
        let mut left = n;
        let mut apply = true;
        loop {
            let steps = left.min(per_pass);
            left -= steps;
            let write = left == 0;
            let pass = Pass {
                apply,
                steps,
                write,
            };
            py.detach(|| guard(|| self.run_parallel(ctrl, o, s, pass)))?;
            if write {
                return Ok(());
            }
            apply = false;
            if let Err(interrupt) = py.check_signals() {
                // Every world stopped at the same step: fill the arrays for it, then raise.
                let pass = Pass {
                    apply,
                    steps: 0,
                    write: true,
                };
                py.detach(|| guard(|| self.run_parallel(ctrl, o, s, pass)))?;
                return Err(interrupt);
            }
        }
    }
}

#[pymethods]
impl Fleet {
    #[new]
    #[pyo3(signature = (aircraft=None, n=1024, *, dt=1.0/120.0, seed=0, threads=None, wind=None, ccd=true, first_index=0, fleet_size=None),
           text_signature = "(aircraft='trainer', n=1024, *, dt=0.008333333333333333, seed=0, threads=None, wind=None, ccd=True, first_index=0, fleet_size=None)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        aircraft: Option<&Bound<'_, PyAny>>,
        n: i64,
        dt: f64,
        seed: i128,
        threads: Option<i64>,
        wind: Option<&Bound<'_, PyAny>>,
        ccd: bool,
        first_index: i64,
        fleet_size: Option<i64>,
    ) -> PyResult<Self> {
        let wind = match wind::parse(wind)? {
            WindArg::Constant(v) => v,
            WindArg::Callable(_) => {
                return Err(Error::Wind {
                    reason: "a Fleet steps without the interpreter, so its wind must be a \
                             constant vector (3 floats, m/s); use a Sim for a callable wind"
                        .into(),
                }
                .into());
            }
        };
        let (a, n, dt, seed, (first_index, fleet_size), threads, pool) = guard(|| {
            let a = match aircraft {
                Some(obj) => Arc::new(definition::aircraft(obj)?.1),
                None => Arc::new(pfc_rapier::presets::trainer()),
            };
            let n = fleet_args::n_arg(n)?;
            let dt = flight::dt_arg(dt)?;
            let seed = flight::seed_arg(seed)?;
            let shard = fleet_shard::shard_args(first_index, fleet_size, n)?;
            let (threads, pool) = fleet_args::threads_arg(threads)?;
            Ok((a, n, dt, seed, shard, threads, pool.map(Arc::new)))
        })?;
        let signal_columns: Vec<String> = signals::names_and_units(a.engine_count())
            .into_iter()
            .map(|(name, _)| name)
            .collect();
        let controls = arrays::zeros2(py, n, CTRL);
        let obs_buf = arrays::zeros2(py, n, OBS);
        let sig_buf = arrays::zeros2(py, n, signal_columns.len());
        let observations = arrays::read_only_view(&obs_buf)?;
        let signal_array = arrays::read_only_view(&sig_buf)?;
        let sig_dict = PyDict::new(py);
        for (j, name) in signal_columns.iter().enumerate() {
            let col = signal_array.get_item((PySlice::full(py), j))?;
            sig_dict.set_item(name, col)?;
        }
        let mut fleet = Fleet {
            chunks: Locked::new(Vec::new()),
            aircraft: a,
            n,
            dt,
            seed,
            first_index,
            fleet_size,
            ccd,
            wind,
            threads,
            pool,
            uid: NEXT_UID.fetch_add(1, Ordering::Relaxed),
            controls: controls.unbind(),
            ctrl_buf: Vec::new(),
            obs_buf: obs_buf.unbind(),
            sig_buf: sig_buf.unbind(),
            observations: observations.unbind(),
            signal_array: signal_array.unbind(),
            signals: sig_dict.unbind(),
            signal_columns,
        };
        let chunks = guard_py(|| Ok(fleet.build()))?;
        fleet.chunks = Locked::new(chunks);
        let mut bufs = fleet.buffers(py, false)?;
        fleet.refresh(&mut bufs)?;
        Ok(fleet)
    }

    /// Step every aircraft `n` times with `controls` (float32 [N, 7]: pitch, roll, yaw, throttle,
    /// flaps, brake_left, brake_right, clamped in place to their ranges), or with the controls in
    /// force when omitted.
    /// Fills `observations` and `signals`.
    #[pyo3(signature = (controls=None, n=1))]
    fn step(slf: &Bound<'_, Self>, controls: Option<&Bound<'_, PyAny>>, n: i64) -> PyResult<()> {
        if n < 0 {
            return Err(Error::argument("n", format!("must be >= 0, got {n}")).into());
        }
        let py = slf.py();
        let mut this = busy::write(slf)?;
        let this = &mut *this;
        let mut ctrl = std::mem::take(&mut this.ctrl_buf);
        // The controls (an argument, or the array in force) are read into `ctrl` and checked
        // before the Fleet's arrays are borrowed and anything changes.
        let done = (|| -> PyResult<()> {
            let own = controls.is_none_or(|c| c.is(this.controls.bind(py)));
            if !own && let Some(c) = controls {
                fleet_args::controls(c, this.n, &mut ctrl)?;
            }
            let mut bufs = this.buffers(py, true)?;
            let dst = bufs.controls()?;
            if own {
                ctrl.clear();
                ctrl.extend_from_slice(dst);
                arrays::check_finite("controls", &ctrl, CTRL)?;
            }
            // Clamped to their ranges in the array too: it reads back the commands in force.
            chunk::clamp_control_rows(&mut ctrl);
            dst.copy_from_slice(&ctrl);
            bufs.release_controls(); // the steps fly the copy in `ctrl`
            this.run_steps(py, &mut bufs, &ctrl, n as u64)
        })();
        this.ctrl_buf = ctrl;
        done
    }

    /// Put every aircraft (or those in `indices`) in trimmed flight at `airspeed` (m/s) and
    /// `altitude` (m) on the flight path `flight_path_deg` (deg, climbing positive), each one
    /// float or one per aircraft, over where it is and keeping its heading, engines at the trim
    /// RPM, flap lever at `flaps` (0..1); sets their `controls` rows to the trim. Returns the
    /// trim, or one per aircraft (see [`fleet_trim`]).
    #[pyo3(signature = (airspeed=None, altitude=None, *, flaps=0.0, flight_path_deg=None, indices=None),
           text_signature = "($self, airspeed=50.0, altitude=1000.0, *, flaps=0.0, flight_path_deg=0.0, indices=None)")]
    fn trim<'py>(
        slf: &Bound<'py, Self>,
        airspeed: Option<&Bound<'py, PyAny>>,
        altitude: Option<&Bound<'py, PyAny>>,
        flaps: f64,
        flight_path_deg: Option<&Bound<'py, PyAny>>,
        indices: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let mut this = busy::write(slf)?;
        let this = &mut *this;
        let which = this.indices(indices)?;
        let args = fleet_trim::TrimArgs {
            airspeed: PerRow::parse("airspeed", airspeed, DEFAULT_AIRSPEED_MS, which.len())?,
            altitude: PerRow::parse("altitude", altitude, DEFAULT_ALTITUDE_M, which.len())?,
            flight_path: PerRow::parse("flight_path_deg", flight_path_deg, 0.0, which.len())?,
            flaps,
        };
        let mut bufs = this.buffers(py, true)?;
        let (chunks, a, n) = (this.chunks.get_mut(), &this.aircraft, this.n);
        let trims = guard(|| fleet_trim::trim(chunks, a, n, &which, &args, bufs.controls()?))?;
        this.refresh(&mut bufs)?;
        fleet_trim::result(py, &args, &trims)
    }

    /// Give every aircraft (or those in `indices`) a steady wind of its own on top of the
    /// constructor's: `wind` m/s, world frame, `[K, 3]` or 3 floats for all (see [`fleet_trim`]).
    #[pyo3(signature = (wind, *, indices=None))]
    fn set_wind(
        slf: &Bound<'_, Self>,
        wind: &Bound<'_, PyAny>,
        indices: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let mut this = busy::write(slf)?;
        let this = &mut *this;
        let which = this.indices(indices)?;
        let winds = fleet_trim::winds_arg(wind, which.len())?;
        let (chunks, n) = (this.chunks.get_mut(), this.n);
        Ok(guard(|| fleet_trim::set_winds(chunks, n, &which, &winds))?)
    }

    /// Each aircraft's own steady wind (`set_wind`), float32 [N, 3], m/s, world frame; a copy.
    #[getter]
    fn aircraft_wind<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let this = busy::read(slf)?;
        Ok(fleet_trim::winds_array(
            slf.py(),
            &this.chunks.get(),
            this.n,
        )?)
    }

    /// Start again: every aircraft (or only those in `indices`: integers, or a boolean mask of
    /// length N) back on its grid spot at rest, its
    /// controls zeroed; `seed` changes the gust seeds (aircraft i gets the phase of
    /// seed + first_index + i).
    #[pyo3(signature = (indices=None, *, seed=None))]
    fn reset(
        slf: &Bound<'_, Self>,
        indices: Option<&Bound<'_, PyAny>>,
        seed: Option<i128>,
    ) -> PyResult<()> {
        let mut this = busy::write(slf)?;
        let this = &mut *this;
        // Everything is checked before anything changes: a rejected call leaves the Fleet as it was.
        let new_seed = seed.map(flight::seed_arg).transpose()?;
        let which = this.indices(indices)?;
        let mut bufs = this.buffers(slf.py(), true)?;
        if let Some(s) = new_seed {
            this.seed = s;
        }
        guard(|| {
            if indices.is_none() {
                let mut chunks = this.build();
                fleet_trim::carry_winds(this.chunks.get_mut(), &mut chunks)?;
                *this.chunks.get_mut() = chunks;
                return Ok(());
            }
            for &i in &which {
                let spawn = this.spawn(i);
                let (world, id) = chunk::locate(this.chunks.get_mut(), i, this.n)?;
                world.respawn(id, &spawn)?;
            }
            Ok(())
        })?;
        let ctrl = bufs.controls()?;
        for &i in &which {
            ctrl[i * CTRL..(i + 1) * CTRL].fill(0.0);
        }
        Ok(this.refresh(&mut bufs)?)
    }

    /// Teleport aircraft: `position`, `velocity`, `angular_velocity` are [K, 3] and `attitude`
    /// [K, 4] (x, y, z, w), for the K aircraft in `indices` (integers, or a boolean mask of
    /// length N; all N when omitted). Every row is checked before any aircraft moves.
    #[pyo3(signature = (*, position=None, velocity=None, attitude=None, angular_velocity=None, indices=None))]
    fn set_state(
        slf: &Bound<'_, Self>,
        position: Option<&Bound<'_, PyAny>>,
        velocity: Option<&Bound<'_, PyAny>>,
        attitude: Option<&Bound<'_, PyAny>>,
        angular_velocity: Option<&Bound<'_, PyAny>>,
        indices: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let mut this = busy::write(slf)?;
        let this = &mut *this;
        let which = this.indices(indices)?;
        let rows =
            fleet_args::state_rows(which.len(), position, velocity, attitude, angular_velocity)?;
        let mut bufs = this.buffers(slf.py(), false)?;
        guard(|| {
            for (args, &i) in rows.iter().zip(&which) {
                let (world, id) = chunk::locate(this.chunks.get_mut(), i, this.n)?;
                args.apply(world, id)?;
            }
            Ok(())
        })?;
        Ok(this.refresh(&mut bufs)?)
    }

    /// The exact state of every aircraft, the controls and the seed, for `restore`. The controls
    /// in force must be finite (`restore` puts them back and the next step would refuse them).
    fn snapshot(slf: &Bound<'_, Self>) -> PyResult<Snapshot> {
        let this = busy::read(slf)?;
        let mut controls = Vec::new();
        chunk::read_controls(this.controls.bind(slf.py()), this.n, &mut controls)?;
        fleet_args::check_saveable(&controls)?;
        Ok(guard(|| {
            let worlds = this
                .chunks
                .get()
                .iter()
                .map(|c| c.world.snapshot())
                .collect();
            let (uid, owner) = (this.uid, this.owner());
            Ok(Snapshot::new(worlds, uid, owner, this.seed, controls))
        })?)
    }

    /// Return to a snapshot of this Fleet, or one read back with `Snapshot.from_bytes` from a
    /// Fleet of the same aircraft, n, dt, ccd, wind, first_index and fleet_size (and so the same
    /// worlds); the run continues bit-identically.
    fn restore(slf: &Bound<'_, Self>, snapshot: PyRef<'_, Snapshot>) -> PyResult<()> {
        let mut this = busy::write(slf)?;
        let this = &mut *this;
        let mut bufs = this.buffers(slf.py(), true)?;
        guard(|| {
            snapshot.check(this.uid, &this.owner())?;
            let sizes: Vec<usize> = snapshot.worlds().iter().map(|w| w.aircraft()).collect();
            if sizes != this.layout() {
                return Err(Error::Snapshot {
                    reason: format!(
                        "the snapshot's worlds hold {sizes:?} aircraft, this Fleet's {:?}: a \
                         Fleet's worlds depend on its threads (see world_sizes); build it with \
                         the threads of the Fleet that took the snapshot",
                        this.layout()
                    ),
                });
            }
            for (c, w) in this.chunks.get_mut().iter_mut().zip(snapshot.worlds()) {
                c.world.restore(w);
            }
            this.seed = snapshot.seed();
            Ok(())
        })?;
        bufs.controls()?.copy_from_slice(snapshot.extra());
        Ok(this.refresh(&mut bufs)?)
    }

    /// The commands in force, float32 [N, 7] (`CONTROL_COLUMNS`: pitch, roll, yaw, throttle,
    /// flaps, brake_left, brake_right); writable.
    #[getter]
    fn controls<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        Ok(busy::read(slf)?.controls.bind(slf.py()).clone())
    }

    /// float32 [N, 13], `OBSERVATION_COLUMNS`; read-only, filled by every step.
    #[getter]
    fn observations<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Ok(busy::read(slf)?.observations.bind(slf.py()).clone())
    }

    /// Every signal, float32 [N, S] in the order of `signal_columns`; read-only.
    #[getter]
    fn signal_array<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        Ok(busy::read(slf)?.signal_array.bind(slf.py()).clone())
    }

    /// Signal name → float32 `[N]` view (a column of `signal_array`).
    #[getter]
    fn signals<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        Ok(busy::read(slf)?.signals.bind(slf.py()).clone())
    }

    /// Ground contacts after the last step, one row per aircraft, new arrays at every access.
    #[getter]
    fn contacts<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let this = busy::read(slf)?;
        Ok(contacts::fleet_dict(
            slf.py(),
            &this.chunks.get(),
            &this.aircraft,
        )?)
    }

    /// The signal names, in column order.
    #[getter]
    fn signal_columns<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(slf.py(), &busy::read(slf)?.signal_columns)
    }

    /// Signal name → unit.
    #[getter]
    fn signal_units<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let engines = busy::read(slf)?.aircraft.engine_count();
        signals::units_dict(slf.py(), engines)
    }

    /// Where each aircraft starts, float32 [N, 3], m (a grid on the ground, 50 m apart).
    #[getter]
    fn spawn_positions<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let this = busy::read(slf)?;
        let rows: Vec<Vec<f32>> = (0..this.n)
            .map(|i| {
                let p = this.spawn(i).pose.position;
                vec![p.x, p.y, p.z]
            })
            .collect();
        Ok(
            PyArray2::from_vec2(slf.py(), &rows).map_err(|e| Error::Internal {
                reason: e.to_string(),
            })?,
        )
    }

    /// Number of aircraft.
    #[getter]
    fn n(slf: &Bound<'_, Self>) -> PyResult<usize> {
        Ok(busy::read(slf)?.n)
    }

    /// Number of aircraft (the same as `n`; the name `Sim` uses).
    #[getter]
    fn aircraft_count(slf: &Bound<'_, Self>) -> PyResult<usize> {
        Ok(busy::read(slf)?.n)
    }

    fn __len__(slf: &Bound<'_, Self>) -> PyResult<usize> {
        Ok(busy::read(slf)?.n)
    }

    /// The fixed step, s.
    #[getter]
    fn dt(slf: &Bound<'_, Self>) -> PyResult<f64> {
        Ok(busy::read(slf)?.dt as f64)
    }

    /// The seed: aircraft i has the gust phase of `Sim(seed=seed + first_index + i)`.
    #[getter]
    fn seed(slf: &Bound<'_, Self>) -> PyResult<u64> {
        Ok(busy::read(slf)?.seed)
    }

    /// Aircraft 0 of this Fleet is aircraft `first_index` of the whole fleet (0 unless a shard).
    #[getter]
    fn first_index(slf: &Bound<'_, Self>) -> PyResult<usize> {
        Ok(busy::read(slf)?.first_index)
    }

    /// The size of the whole fleet this Fleet is a shard of (`None`: it is the whole fleet).
    #[getter]
    fn fleet_size(slf: &Bound<'_, Self>) -> PyResult<Option<usize>> {
        Ok(busy::read(slf)?.fleet_size)
    }

    /// The aircraft count of each of its rapier worlds, in index order (see docs/python.md).
    #[getter]
    fn world_sizes<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(slf.py(), busy::read(slf)?.layout())
    }

    /// Continuous collision detection on the aircraft (see `Fleet(ccd=)`).
    #[getter]
    fn ccd(slf: &Bound<'_, Self>) -> PyResult<bool> {
        Ok(busy::read(slf)?.ccd)
    }

    /// Threads the Fleet steps on (its aircraft are split over worlds of at most 64).
    #[getter]
    fn threads(slf: &Bound<'_, Self>) -> PyResult<usize> {
        Ok(busy::read(slf)?.threads)
    }

    /// Simulation time, s.
    #[getter]
    fn time(slf: &Bound<'_, Self>) -> PyResult<f64> {
        let this = busy::read(slf)?;
        let t = this.chunks.get().first().map_or(0.0, |c| c.world.time());
        Ok(t)
    }

    /// Fixed steps taken since the start (or the last full reset).
    #[getter]
    fn steps(slf: &Bound<'_, Self>) -> PyResult<u64> {
        let this = busy::read(slf)?;
        let steps = this.chunks.get().first().map_or(0, |c| c.world.steps());
        Ok(steps)
    }

    /// The validated definition of the aircraft as a dict.
    fn definition<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        definition::to_dict(slf.py(), busy::read(slf)?.aircraft.def())
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let this = busy::read(slf)?;
        let shard = match this.fleet_size {
            Some(s) => format!(", first_index={}, fleet_size={s}", this.first_index),
            None => String::new(),
        };
        Ok(format!(
            "Fleet(aircraft={:?}, n={}, seed={}, dt={}, threads={}{shard})",
            this.aircraft.def().name,
            this.n,
            this.seed,
            this.dt,
            this.threads
        ))
    }
}
