//! # pfc-py: the Python bindings of pfc
//!
//! This crate is the native module `pfc._pfc` of the `pfc` wheel. It is private: the public
//! package `python/pfc/__init__.py` re-exports it with an explicit `__all__`, and the hand-written
//! stub `python/pfc/_pfc.pyi` documents every name (checked by `mypy.stubtest`). Two pure-Python
//! modules complete it: `pfc.errors` (the exception classes this crate raises) and `pfc.types`
//! (the `TypedDict`s of the dicts it returns). The user guide is `docs/python.md`.
//!
//! The binding is thin: one file per concept, each a translation between Python values and the
//! Rust API of `pfc-core` and `pfc-rapier`.
//!
//! | file | Python names |
//! |---|---|
//! | `error.rs` | raises the classes of `python/pfc/errors.py`, mapped from the Rust errors in one `match` |
//! | `busy.rs` | one call at a time: a `Sim` or `Fleet` called during its own call raises `BusyError` |
//! | `definition.rs` | the `aircraft` argument (preset, TOML path, dict); `aircraft_definition`, `presets`, `PRESETS` |
//! | `wind.rs` | the `wind` argument (vector, callable, object); `wind_from` |
//! | `signals.rs` | signal names and units; `SIGNAL_UNITS` |
//! | `aero.rs` | `surface_coefficients` (the core's `aero::coefficients`) |
//! | `arrays.rs` | vectors, quaternions `(x, y, z, w)` and `[N, k]` arrays in and out |
//! | `flight.rs` | what `Sim` and `Fleet` share: spawning, trim, teleports, gust seeds |
//! | `sim.rs` | `Sim` |
//! | `chunk.rs` | one world of a `Fleet`; `OBSERVATION_COLUMNS`, `CONTROL_COLUMNS` |
//! | `fleet.rs` | `Fleet` |
//! | `fleet_shard.rs` | how a `Fleet` splits into worlds; a shard of a larger fleet (`first_index`, `fleet_size`) |
//! | `fleet_args.rs`, `fleet_trim.rs` | `Fleet`'s checked arguments; `Fleet.trim(indices=)` and `Fleet.set_wind` |
//! | `contacts.rs` | `Sim.contacts` and `Fleet.contacts`: touchdown and crash events |
//! | `snapshot.rs`, `snapshot_bytes.rs` | `Snapshot`: where it restores; its bytes (`to_bytes`, `from_bytes`, pickle) |
//! | `pilot.rs` | `Pilot`, pfc-rapier's scripted mission |
//!
//! Nothing in the crate is public: Python reaches the classes and functions through pyo3's
//! registration in the module function below, so rustc reports any item no binding uses.
//!
//! Build it with `pip install .` (or `maturin develop`) at the repository root. No Rust panic
//! reaches Python: each entry point runs under `error::guard`, which turns a panic into
//! `pfc.InternalError`.

mod aero;
mod arrays;
mod busy;
mod chunk;
mod contacts;
mod definition;
mod error;
mod fleet;
mod fleet_args;
mod fleet_shard;
mod fleet_trim;
mod flight;
mod pilot;
mod signals;
mod sim;
mod snapshot;
mod snapshot_bytes;
mod wind;

use pyo3::prelude::*;

/// The native module `pfc._pfc`.
#[pymodule]
fn _pfc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    error::register(m)?;
    m.add_class::<sim::Sim>()?;
    m.add_class::<fleet::Fleet>()?;
    m.add_class::<snapshot::Snapshot>()?;
    m.add_class::<pilot::Pilot>()?;
    m.add_function(wrap_pyfunction!(definition::aircraft_definition, m)?)?;
    m.add_function(wrap_pyfunction!(definition::presets, m)?)?;
    m.add_function(wrap_pyfunction!(aero::surface_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(wind::wind_from, m)?)?;
    m.add_function(wrap_pyfunction!(flight::attitude_quat, m)?)?;
    m.add(
        "OBSERVATION_COLUMNS",
        pyo3::types::PyTuple::new(m.py(), chunk::OBSERVATION_COLUMNS)?,
    )?;
    m.add(
        "CONTROL_COLUMNS",
        pyo3::types::PyTuple::new(m.py(), chunk::CONTROL_COLUMNS)?,
    )?;
    m.add("SIGNAL_UNITS", signals::units_table(m.py())?)?;
    m.add(
        "PRESETS",
        pyo3::types::PyTuple::new(m.py(), pfc_rapier::presets::NAMES)?,
    )?;
    // The default scene's runway: its threshold at the origin, its centreline x = 0, along -Z.
    m.add("RUNWAY_LENGTH_M", pfc_rapier::world::RUNWAY_LENGTH_M)?;
    m.add("RUNWAY_WIDTH_M", pfc_rapier::world::RUNWAY_WIDTH_M)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
