//! The `wind` argument: `None` (calm), a constant vector, a callable `(position, time) -> vector`,
//! or an object with a `wind(position, time)` method.
//!
//! Vectors are m/s in the world frame and point where the air moves (a wind *from* the west is
//! `(+speed, 0, 0)`); `pfc.wind_from(speed, from_deg)` builds one from a meteorological direction.
//! The source is read on the first step, then about every 0.5 s of simulated time (docs/model.md
//! §6): every 61 steps at 1/120 s, because the core's f32 timer is still a hair above zero after 60
//! (docs/python.md, "Wind"). `position` is a float64 array of shape (3,), m, and `time` the
//! simulation time at the end of the step, s. An exception raised by the callable stops
//! the step and propagates out of `step()` unchanged; a return value that is not 3 finite floats
//! raises `WindError`.

use std::sync::{Arc, Mutex};

use numpy::PyArray1;
use pfc_core::math::{Real, Vec3};
use pfc_core::wind::{ConstantWind, WeatherSource};
use pyo3::prelude::*;
use pyo3::types::PySequence;

use crate::error::{Error, Result};

/// A wind argument, checked.
#[derive(Debug)]
pub(crate) enum WindArg {
    /// The same vector everywhere, m/s.
    Constant(Vec3),
    /// A Python callable `(position, time) -> vector`.
    Callable(Py<PyAny>),
}

impl WindArg {
    /// Calm air.
    pub(crate) fn calm() -> Self {
        WindArg::Constant(Vec3::zeros())
    }

    /// True when stepping needs the interpreter (the wind is Python code).
    pub(crate) fn is_python(&self) -> bool {
        matches!(self, WindArg::Callable(_))
    }
}

/// Three finite floats from a Python value, or a description of what it was.
fn vec3_of(obj: &Bound<'_, PyAny>) -> std::result::Result<Vec3, String> {
    let describe = |o: &Bound<'_, PyAny>| -> String {
        if let Ok(shape) = o.getattr("shape") {
            return format!("an array of shape {shape}");
        }
        if let Ok(n) = o.len() {
            return format!("a {} of length {n}", type_name(o));
        }
        type_name(o)
    };
    // The length it claims is checked before anything is read: `range(10**12)` is refused here,
    // not handed to a conversion that reserves room for 10¹² floats (see `arrays::claimed_len`).
    if crate::arrays::claimed_len(obj) != Some(3) {
        return Err(describe(obj));
    }
    let v: Vec<f64> = if obj.cast::<PySequence>().is_ok() {
        // Item by item, at most one past 3: a sequence whose iteration does not end where its
        // length says stops here as well.
        let mut v = Vec::with_capacity(3);
        for item in obj.try_iter().map_err(|_| describe(obj))?.take(4) {
            v.push(
                item.and_then(|i| i.extract::<f64>())
                    .map_err(|_| describe(obj))?,
            );
        }
        v
    } else {
        // A numpy array (of 3 values, checked above) or scalar.
        obj.call_method0("tolist")
            .and_then(|l| l.extract::<Vec<f64>>())
            .map_err(|_| describe(obj))?
    };
    if v.len() != 3 {
        return Err(describe(obj));
    }
    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
        return Err(format!(
            "a non-finite component {}",
            crate::arrays::py_float(*bad)
        ));
    }
    // Checked in float32, the precision the wind is stored in (1e39 would become inf).
    if let Some(bad) = v.iter().find(|x| !(**x as Real).is_finite()) {
        return Err(format!("a component {}", crate::arrays::out_of_range(*bad)));
    }
    Ok(Vec3::new(v[0] as Real, v[1] as Real, v[2] as Real))
}

fn type_name(o: &Bound<'_, PyAny>) -> String {
    o.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "object".into())
}

/// Check a `wind` argument.
pub(crate) fn parse(obj: Option<&Bound<'_, PyAny>>) -> Result<WindArg> {
    let Some(obj) = obj else {
        return Ok(WindArg::calm());
    };
    if obj.is_none() {
        return Ok(WindArg::calm());
    }
    if let Ok(m) = obj.getattr("wind")
        && m.is_callable()
    {
        return Ok(WindArg::Callable(m.unbind()));
    }
    if obj.is_callable() {
        return Ok(WindArg::Callable(obj.clone().unbind()));
    }
    vec3_of(obj).map(WindArg::Constant).map_err(|got| Error::Wind {
        reason: format!(
            "expected None, 3 floats (m/s, world frame), a callable (position, time) -> vector or \
             an object with a wind(position, time) method, got {got}"
        ),
    })
}

/// The first Python error a callable wind raised during a step, kept until the step returns.
pub(crate) type ErrorSlot = Arc<Mutex<Option<PyErr>>>;

/// A [`WeatherSource`] that calls Python. The interpreter is attached for each read (cheap when
/// already attached), so this also works from a thread that released it.
pub(crate) struct PyWeather {
    callable: Py<PyAny>,
    error: ErrorSlot,
}

impl PyWeather {
    /// A source calling `callable`, parking its errors in `error`.
    pub(crate) fn new(callable: Py<PyAny>, error: ErrorSlot) -> Self {
        Self { callable, error }
    }
}

impl WeatherSource for PyWeather {
    fn wind(&mut self, position: Vec3, time: Real) -> Vec3 {
        if self.error.lock().map(|e| e.is_some()).unwrap_or(true) {
            return Vec3::zeros();
        }
        Python::attach(|py| {
            let pos = PyArray1::from_vec(
                py,
                vec![position.x as f64, position.y as f64, position.z as f64],
            );
            let result = self
                .callable
                .bind(py)
                .call1((pos, time as f64))
                .and_then(|r| {
                    vec3_of(&r).map_err(|got| {
                        Error::Wind {
                            reason: format!(
                                "the wind callable must return 3 finite floats (m/s, world \
                                 frame), got {got}"
                            ),
                        }
                        .into()
                    })
                });
            match result {
                Ok(v) => v,
                Err(e) => {
                    if let Ok(mut slot) = self.error.lock()
                        && slot.is_none()
                    {
                        *slot = Some(e);
                    }
                    Vec3::zeros()
                }
            }
        })
    }
}

/// Build the weather source of a wind argument.
pub(crate) fn source(
    arg: &WindArg,
    py: Python<'_>,
    error: &ErrorSlot,
) -> Box<dyn WeatherSource + Send> {
    match arg {
        WindArg::Constant(v) => Box::new(ConstantWind(*v)),
        WindArg::Callable(f) => Box::new(PyWeather::new(f.clone_ref(py), error.clone())),
    }
}

/// Take the error a Python wind parked during a step, if any.
pub(crate) fn take_error(slot: &ErrorSlot) -> Option<PyErr> {
    slot.lock().ok().and_then(|mut e| e.take())
}

/// `pfc.wind_from(speed, from_deg)`: the wind vector (m/s, world frame) of a horizontal wind of
/// `speed` m/s blowing from compass direction `from_deg` (0 = from −Z "north", 90 = from +X
/// "east"); a westerly (270) blows toward +X.
#[pyfunction]
pub(crate) fn wind_from(speed: f64, from_deg: f64) -> PyResult<(f64, f64, f64)> {
    crate::arrays::finite("speed", speed)?;
    crate::arrays::finite("from_deg", from_deg)?;
    let w = ConstantWind::from_direction(speed as Real, from_deg as Real).0;
    Ok((w.x as f64, w.y as f64, w.z as f64))
}
