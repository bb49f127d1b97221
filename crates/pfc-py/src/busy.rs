//! One call at a time: a `Sim` or `Fleet` called while one of its own calls runs raises
//! `pfc.BusyError`, not pyo3's bare `RuntimeError: Already borrowed`.
//!
//! pyo3 guards every `#[pyclass]` object with a borrow flag, the run-time form of Rust's rule that
//! a value has either one `&mut` or any number of `&`. A method borrows the object for as long as
//! it runs, `&mut` for one that changes it (`step`, `trim`, `reset`, ...). Two ways lead to a
//! second borrow while the first is held:
//!
//! - *re-entrancy*: the running call calls Python, and that Python calls the object again. A
//!   `Sim`'s wind callback runs inside `step`, so `wind=lambda p, t: sim.state` reads the Sim in
//!   the middle of its own step; a signal handler that touches a Fleet runs between the chunks of
//!   a long `step` (see `crate::fleet`).
//! - *threads*: a long `step` releases the interpreter, so another Python thread can run and call
//!   the same object, e.g. read `fleet.observations` while the worlds are half stepped.
//!
//! Either way the second call is refused, before it reads or changes anything, and the first goes
//! on undisturbed. Every method of `Sim` and `Fleet` (and `Pilot.fly`'s `sim` argument) takes its
//! object as `&Bound<Self>` and borrows it through [`read`] or [`write`] below: the same borrow
//! pyo3 takes for a `&self` or `&mut self` method, at the same cost (one flag; `sim.step()` takes
//! 2.72 µs a call with either, timed in one process against the build before the change), with
//! the error mapped to [`Error::Busy`], which names the class. A `Snapshot` is frozen (immutable), so it is
//! never busy; a `Pilot` calls no Python while it flies, so nothing can re-enter it.

use pyo3::PyClass;
use pyo3::prelude::*;
use pyo3::pyclass::boolean_struct::False;

use crate::error::Error;

/// Borrow `slf` for reading, or raise `BusyError` when a call that changes it is running.
pub(crate) fn read<'py, T: PyClass>(slf: &Bound<'py, T>) -> PyResult<PyRef<'py, T>> {
    slf.try_borrow().map_err(|_| busy::<T>())
}

/// Borrow `slf` to change it, or raise `BusyError` when any other call on it is running.
pub(crate) fn write<'py, T: PyClass<Frozen = False>>(
    slf: &Bound<'py, T>,
) -> PyResult<PyRefMut<'py, T>> {
    slf.try_borrow_mut().map_err(|_| busy::<T>())
}

/// The `BusyError` of class `T`, named by its Python name (`Sim`).
fn busy<T: PyClass>() -> PyErr {
    Error::Busy {
        object: <T as PyClass>::NAME,
    }
    .into()
}
