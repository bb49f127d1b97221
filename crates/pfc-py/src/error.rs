//! The exception tree: every Rust error becomes one Python exception, mapped in one `match`.
//!
//! ```text
//! PfcError(Exception)
//! ├── DefinitionError(PfcError, ValueError)    .path .reason .file   a definition that cannot fly
//! ├── PresetError(PfcError, LookupError)       .name .valid          an unknown preset name
//! ├── AircraftFileError(PfcError, OSError)     .file                 an unreadable aircraft file
//! ├── ArgumentError(PfcError, ValueError)      .argument             a bad argument value
//! │   ├── ShapeError(ArgumentError)            .expected .got        wrong array shape or dtype
//! │   └── AircraftIndexError(ArgumentError, IndexError)              no aircraft with that index
//! ├── WindError(PfcError, ValueError)                                a bad wind or wind callable
//! ├── SnapshotError(PfcError, ValueError)                            a snapshot of another sim
//! ├── TrimError(PfcError, RuntimeError)                              no trimmed flight found
//! └── InternalError(PfcError, RuntimeError)                          a bug: a caught Rust panic
//! ```
//!
//! The classes are built with `type(name, bases, namespace)` when the module loads, because pyo3's
//! `create_exception!` takes one base and the tree needs two (`DefinitionError` is also a
//! `ValueError`, so `except ValueError` keeps working). [`Error`] is the Rust side; `From<Error> for
//! PyErr` is the one place that turns it into an exception, and it matches every variant, so a new
//! variant cannot be forgotten. No Rust panic crosses into Python: [`guard`] catches it and raises
//! `InternalError`.

use std::panic::{AssertUnwindSafe, catch_unwind};

use pfc_core::aircraft::DefinitionError as CoreDefinitionError;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// Everything that can go wrong in a binding call.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Error {
    /// A definition that cannot fly: the field's path (`surfaces[3].chord`) and the reason.
    Definition {
        /// Field path.
        path: String,
        /// What is wrong with it.
        reason: String,
        /// The TOML file it came from, if any.
        file: Option<String>,
    },
    /// An unknown preset name.
    Preset {
        /// The name asked for.
        name: String,
        /// The names that exist.
        valid: Vec<String>,
    },
    /// An aircraft file that cannot be read.
    File {
        /// The argument that named it.
        argument: String,
        /// The file.
        filename: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A bad argument value (non-finite, out of range, of the wrong kind).
    Argument {
        /// The argument, e.g. `pitch` or `controls`.
        argument: String,
        /// What is wrong, e.g. `must be finite, got nan`.
        reason: String,
    },
    /// An array of the wrong shape or dtype.
    Shape {
        /// The argument.
        argument: String,
        /// What was expected, e.g. `float32 array of shape (1024, 5)`.
        expected: String,
        /// What was given, e.g. `float64 (1024, 4)`.
        got: String,
    },
    /// An aircraft index out of range.
    AircraftIndex {
        /// The index given.
        index: i64,
        /// How many aircraft there are, when known.
        count: Option<usize>,
    },
    /// A bad wind argument, or a wind callable that returned something other than 3 finite floats.
    Wind {
        /// What is wrong.
        reason: String,
    },
    /// A snapshot that does not fit this simulation.
    Snapshot {
        /// What is wrong.
        reason: String,
    },
    /// The trim search failed.
    Trim {
        /// What is wrong.
        reason: String,
    },
    /// A Rust panic, caught at the boundary. Always a bug in pfc.
    Internal {
        /// The panic message.
        reason: String,
    },
}

/// Result of a binding call.
pub(crate) type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An [`Error::Argument`].
    pub(crate) fn argument(argument: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Argument {
            argument: argument.into(),
            reason: reason.into(),
        }
    }

    /// An [`Error::Shape`].
    pub(crate) fn shape(
        argument: impl Into<String>,
        expected: impl Into<String>,
        got: impl Into<String>,
    ) -> Self {
        Error::Shape {
            argument: argument.into(),
            expected: expected.into(),
            got: got.into(),
        }
    }

    /// A core definition error, optionally from a file.
    pub(crate) fn definition(e: CoreDefinitionError, file: Option<String>) -> Self {
        Error::Definition {
            path: e.path,
            reason: e.reason,
            file,
        }
    }

    /// The exception message.
    pub(crate) fn message(&self) -> String {
        match self {
            Error::Definition { path, reason, file } => match file {
                Some(f) => format!("{path}: {reason} (in '{f}')"),
                None => format!("{path}: {reason}"),
            },
            Error::Preset { name, valid } => format!(
                "aircraft: unknown preset '{name}'; the presets are: {}",
                valid.join(", ")
            ),
            Error::File {
                argument,
                filename,
                reason,
            } => format!("{argument}: cannot read '{filename}': {reason}"),
            Error::Argument { argument, reason } => format!("{argument}: {reason}"),
            Error::Shape {
                argument,
                expected,
                got,
            } => format!("{argument}: expected {expected}, got {got}"),
            Error::AircraftIndex { index, count } => match count {
                Some(n) => format!(
                    "aircraft: no aircraft with index {index}; this simulation has {n} \
                     (indices 0..{n})"
                ),
                None => format!("aircraft: no aircraft with index {index}"),
            },
            Error::Wind { reason } => format!("wind: {reason}"),
            Error::Snapshot { reason } => format!("snapshot: {reason}"),
            Error::Trim { reason } => format!("trim: {reason}"),
            Error::Internal { reason } => {
                format!("internal error (a bug in pfc, please report it): {reason}")
            }
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message())
    }
}

impl From<CoreDefinitionError> for Error {
    fn from(e: CoreDefinitionError) -> Self {
        Error::definition(e, None)
    }
}

/// pfc-rapier's errors, variant by variant.
impl From<pfc_rapier::Error> for Error {
    fn from(e: pfc_rapier::Error) -> Self {
        use pfc_rapier::Error as R;
        match e {
            R::Definition { source, error } => Error::definition(error, Some(source)),
            R::UnknownPreset { name, valid } => Error::Preset {
                name,
                valid: valid.iter().map(|s| s.to_string()).collect(),
            },
            R::Io { path, message } => Error::File {
                argument: "aircraft".into(),
                filename: path.display().to_string(),
                reason: message,
            },
            R::Trim {
                airspeed_ms,
                reason,
            } => Error::Trim {
                reason: format!("no level flight at {airspeed_ms} m/s: {reason}"),
            },
            R::UnknownAircraft(id) => Error::AircraftIndex {
                index: i64::from(id.0),
                count: None,
            },
            R::Signal(e) => Error::Snapshot {
                reason: e.to_string(),
            },
        }
    }
}

/// The exception classes, created once per interpreter.
pub(crate) struct Classes {
    pub(crate) pfc: Py<PyType>,
    pub(crate) definition: Py<PyType>,
    pub(crate) preset: Py<PyType>,
    pub(crate) file: Py<PyType>,
    pub(crate) argument: Py<PyType>,
    pub(crate) shape: Py<PyType>,
    pub(crate) aircraft_index: Py<PyType>,
    pub(crate) wind: Py<PyType>,
    pub(crate) snapshot: Py<PyType>,
    pub(crate) trim: Py<PyType>,
    pub(crate) internal: Py<PyType>,
}

static CLASSES: PyOnceLock<Classes> = PyOnceLock::new();

/// `type(name, bases, {"__module__": "pfc", "__doc__": doc, attr: default, ...})`.
fn make_class<'py>(
    py: Python<'py>,
    name: &str,
    doc: &str,
    bases: &[Bound<'py, PyAny>],
    attrs: &[(&str, Bound<'py, PyAny>)],
) -> PyResult<Py<PyType>> {
    let ns = PyDict::new(py);
    ns.set_item("__module__", "pfc")?;
    ns.set_item("__doc__", doc)?;
    for (k, v) in attrs {
        ns.set_item(*k, v)?;
    }
    let builtins = py.import("builtins")?;
    let t = builtins
        .getattr("type")?
        .call1((name, PyTuple::new(py, bases)?, ns))?;
    Ok(t.cast_into::<PyType>()?.unbind())
}

fn build(py: Python<'_>) -> PyResult<Classes> {
    let b = py.import("builtins")?;
    let value_error = b.getattr("ValueError")?;
    let lookup_error = b.getattr("LookupError")?;
    let os_error = b.getattr("OSError")?;
    let index_error = b.getattr("IndexError")?;
    let runtime_error = b.getattr("RuntimeError")?;
    let none = py.None().into_bound(py);
    let empty = PyTuple::empty(py).into_any();
    let s = |x: &str| x.into_pyobject(py).map(|v| v.into_any());

    let pfc = make_class(
        py,
        "PfcError",
        "Base class of every error pfc raises.",
        &[py.get_type::<PyException>().into_any()],
        &[],
    )?;
    let pfc_b = pfc.bind(py).clone().into_any();
    let definition = make_class(
        py,
        "DefinitionError",
        "An aircraft definition that cannot fly. `path` names the field (e.g. `surfaces[3].chord`), \
         `reason` says what is wrong, `file` is the TOML file it came from (or None).",
        &[pfc_b.clone(), value_error.clone()],
        &[("path", s("")?), ("reason", s("")?), ("file", none.clone())],
    )?;
    let preset = make_class(
        py,
        "PresetError",
        "An unknown preset name. `name` is the name asked for, `valid` the presets that exist.",
        &[pfc_b.clone(), lookup_error],
        &[("name", s("")?), ("valid", empty.clone())],
    )?;
    let file = make_class(
        py,
        "AircraftFileError",
        "An aircraft file that cannot be read; `file` is the file.",
        &[pfc_b.clone(), os_error],
        &[("file", s("")?)],
    )?;
    let argument = make_class(
        py,
        "ArgumentError",
        "A bad argument value; `argument` names the argument.",
        &[pfc_b.clone(), value_error.clone()],
        &[("argument", s("")?)],
    )?;
    let argument_b = argument.bind(py).clone().into_any();
    let shape = make_class(
        py,
        "ShapeError",
        "An array of the wrong shape or dtype; `expected` and `got` describe both.",
        std::slice::from_ref(&argument_b),
        &[("expected", s("")?), ("got", s("")?)],
    )?;
    let aircraft_index = make_class(
        py,
        "AircraftIndexError",
        "No aircraft with that index in this simulation.",
        &[argument_b, index_error],
        &[],
    )?;
    let wind = make_class(
        py,
        "WindError",
        "A bad wind argument, or a wind callable that returned something other than 3 finite floats.",
        &[pfc_b.clone(), value_error.clone()],
        &[],
    )?;
    let snapshot = make_class(
        py,
        "SnapshotError",
        "A snapshot that does not fit this simulation.",
        &[pfc_b.clone(), value_error],
        &[],
    )?;
    let trim = make_class(
        py,
        "TrimError",
        "No trimmed level flight found at the requested airspeed and altitude.",
        &[pfc_b.clone(), runtime_error.clone()],
        &[],
    )?;
    let internal = make_class(
        py,
        "InternalError",
        "A bug in pfc: a Rust panic caught before it could reach Python.",
        &[pfc_b, runtime_error],
        &[],
    )?;
    Ok(Classes {
        pfc,
        definition,
        preset,
        file,
        argument,
        shape,
        aircraft_index,
        wind,
        snapshot,
        trim,
        internal,
    })
}

/// The exception classes of this interpreter.
pub(crate) fn classes(py: Python<'_>) -> PyResult<&Classes> {
    CLASSES.get_or_try_init(py, || build(py))
}

/// Put the classes in the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let c = classes(m.py())?;
    for t in [
        &c.pfc,
        &c.definition,
        &c.preset,
        &c.file,
        &c.argument,
        &c.shape,
        &c.aircraft_index,
        &c.wind,
        &c.snapshot,
        &c.trim,
        &c.internal,
    ] {
        let t = t.bind(m.py());
        m.add(t.name()?, t)?;
    }
    Ok(())
}

fn raise(py: Python<'_>, e: &Error) -> PyResult<PyErr> {
    let c = classes(py)?;
    let msg = e.message();
    let (class, attrs): (&Py<PyType>, Vec<(&str, Bound<'_, PyAny>)>) = match e {
        Error::Definition { path, reason, file } => (
            &c.definition,
            vec![
                ("path", path.into_pyobject(py)?.into_any()),
                ("reason", reason.into_pyobject(py)?.into_any()),
                ("file", file.clone().into_pyobject(py)?.into_any()),
            ],
        ),
        Error::Preset { name, valid } => (
            &c.preset,
            vec![
                ("name", name.into_pyobject(py)?.into_any()),
                ("valid", PyTuple::new(py, valid)?.into_any()),
            ],
        ),
        Error::File { filename, .. } => (
            &c.file,
            vec![("file", filename.into_pyobject(py)?.into_any())],
        ),
        Error::Argument { argument, .. } => (
            &c.argument,
            vec![("argument", argument.into_pyobject(py)?.into_any())],
        ),
        Error::Shape {
            argument,
            expected,
            got,
        } => (
            &c.shape,
            vec![
                ("argument", argument.into_pyobject(py)?.into_any()),
                ("expected", expected.into_pyobject(py)?.into_any()),
                ("got", got.into_pyobject(py)?.into_any()),
            ],
        ),
        Error::AircraftIndex { .. } => (
            &c.aircraft_index,
            vec![("argument", "aircraft".into_pyobject(py)?.into_any())],
        ),
        Error::Wind { .. } => (&c.wind, vec![]),
        Error::Snapshot { .. } => (&c.snapshot, vec![]),
        Error::Trim { .. } => (&c.trim, vec![]),
        Error::Internal { .. } => (&c.internal, vec![]),
    };
    let exc = class.bind(py).call1((msg,))?;
    for (k, v) in attrs {
        exc.setattr(k, v)?;
    }
    Ok(PyErr::from_value(exc))
}

impl From<Error> for PyErr {
    fn from(e: Error) -> Self {
        Python::attach(|py| raise(py, &e).unwrap_or_else(|err| err))
    }
}

/// The text of a caught panic payload.
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a Rust panic with no message".to_string()
    }
}

/// Run `f`, turning a Rust panic into [`Error::Internal`]: no panic crosses into Python.
pub(crate) fn guard<T>(f: impl FnOnce() -> Result<T>) -> Result<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| {
        Err(Error::Internal {
            reason: panic_message(p.as_ref()),
        })
    })
}

/// [`guard`] for code that returns a `PyResult` (and may already carry a Python exception).
pub(crate) fn guard_py<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| {
        Err(Error::Internal {
            reason: panic_message(p.as_ref()),
        }
        .into())
    })
}
