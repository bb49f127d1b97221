//! Python values in, numpy arrays out: vectors, quaternions and `[N, k]` arrays, each checked and
//! named in its errors (`position: expected 3 finite floats, got 2`).
//!
//! Quaternions are `(x, y, z, w)`, scalar last, everywhere in the Python API (the order of
//! scipy's `Rotation.as_quat()` and of rapier/glam).

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pfc_core::math::{Quat, Real, Vec3};
use pyo3::prelude::*;

use crate::error::{Error, Result};

/// A float as Python prints it: `nan`, `inf`, `-1.0`, `0.1`.
pub(crate) fn py_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:?}")
    }
}

/// A finite float argument as the core's scalar, checked in the precision it is stored in: the
/// core computes in float32 ([`Real`]), so a float64 finite in Python but above float32's
/// largest value (about 3.4e38) would become ±inf after the cast; it is refused by name.
pub(crate) fn finite(name: &str, v: f64) -> Result<Real> {
    narrow(name, v)
}

/// `v` as float32, or an error naming `name`: non-finite, or out of float32's range.
pub(crate) fn narrow(name: impl Into<String>, v: f64) -> Result<Real> {
    if !v.is_finite() {
        return Err(Error::argument(
            name,
            format!("must be finite, got {}", py_float(v)),
        ));
    }
    let x = v as Real;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::argument(name, out_of_range(v)))
    }
}

/// The reason for a float64 that overflows float32.
pub(crate) fn out_of_range(v: f64) -> String {
    format!(
        "out of range: {} does not fit in float32 (|x| <= {:e}), the precision pfc computes in",
        py_float(v),
        Real::MAX
    )
}

/// The length `obj` claims (`len(obj)`, or `size` for a numpy array), read without iterating;
/// `None` for an object without one. A claim is not a promise: `range(10**12)` claims 10¹² items,
/// and so does `np.broadcast_to(0.0, 10**12)`, which takes 8 bytes. A conversion that trusted it
/// (pyo3's `Vec` extraction reserves room for `len` items first) would ask for terabytes and
/// abort the process, so every sequence argument is checked with [`check_len`] first.
pub(crate) fn claimed_len(obj: &Bound<'_, PyAny>) -> Option<usize> {
    if let Ok(size) = obj.getattr("size")
        && let Ok(size) = size.extract::<usize>()
        && obj.hasattr("shape").unwrap_or(false)
    {
        return Some(size);
    }
    obj.len().ok()
}

/// An error unless `obj` claims at most `max` items (see [`claimed_len`]); `what` says what the
/// items are, e.g. `engine numbers (MAX_ENGINES)`.
pub(crate) fn check_len(name: &str, obj: &Bound<'_, PyAny>, max: usize, what: &str) -> Result<()> {
    match claimed_len(obj) {
        Some(n) if n > max => Err(Error::argument(
            name,
            format!("expected at most {max} {what}, got {}", describe(obj)),
        )),
        _ => Ok(()),
    }
}

/// A sequence (or any iterable) of at most `max` integers. The length is checked before any item
/// is read, and the items are read one by one, so an iterable that claims no length (or a wrong
/// one) still cannot make the list longer than `max`.
pub(crate) fn ints(name: &str, obj: &Bound<'_, PyAny>, max: usize) -> Result<Vec<i64>> {
    let expected = || {
        Error::argument(
            name,
            format!(
                "expected a sequence of at most {max} integers, got {}",
                describe(obj)
            ),
        )
    };
    if obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(expected());
    }
    check_len(name, obj, max, "integers")?;
    let mut out = Vec::new();
    for (i, item) in obj.try_iter().map_err(|_| expected())?.enumerate() {
        if i == max {
            return Err(expected());
        }
        let item = item.map_err(|e| Error::argument(name, format!("cannot be read: {e}")))?;
        out.push(item.extract::<i64>().map_err(|_| {
            Error::argument(
                format!("{name}[{i}]"),
                format!("expected an integer, got {}", describe(&item)),
            )
        })?);
    }
    Ok(out)
}

/// A Python sequence or array of exactly `N` finite floats.
pub(crate) fn floats<const N: usize>(name: &str, obj: &Bound<'_, PyAny>) -> Result<[f64; N]> {
    let v = float_vec(name, obj, N)?;
    let mut out = [0.0; N];
    out.copy_from_slice(&v);
    Ok(out)
}

/// A Python sequence or array of exactly `n` floats, each finite in float32 (named `name[i]` in
/// the error).
pub(crate) fn float_vec(name: &str, obj: &Bound<'_, PyAny>, n: usize) -> Result<Vec<f64>> {
    // A sequence that claims another length is refused before numpy reads (or allocates) it.
    if claimed_len(obj).is_some_and(|len| len != n) {
        return Err(Error::shape(
            name,
            format!("{n} floats (shape ({n},))"),
            describe(obj),
        ));
    }
    let np = obj.py().import("numpy").map_err(internal)?;
    let arr = np.call_method1("asarray", (obj, "float64")).map_err(|_| {
        Error::argument(
            name,
            format!("expected {n} finite floats, got {}", describe(obj)),
        )
    })?;
    let arr = arr
        .cast_into::<numpy::PyArrayDyn<f64>>()
        .map_err(|_| Error::argument(name, format!("expected {n} finite floats")))?;
    let shape = arr.shape().to_vec();
    if shape != [n] {
        return Err(Error::shape(
            name,
            format!("{n} floats (shape ({n},))"),
            format!("shape {}", shape_str(&shape)),
        ));
    }
    let ro = arr.try_readonly().map_err(|e| unreadable(name, e))?;
    let view = ro.as_array();
    let mut out = Vec::with_capacity(n);
    for (i, v) in view.iter().enumerate() {
        narrow(format!("{name}[{i}]"), *v)?;
        out.push(*v);
    }
    Ok(out)
}

/// A 3-vector argument (m, m/s or rad/s, world frame).
pub(crate) fn vec3(name: &str, obj: &Bound<'_, PyAny>) -> Result<Vec3> {
    let [x, y, z] = floats::<3>(name, obj)?;
    Ok(Vec3::new(x as Real, y as Real, z as Real))
}

/// Shortest length of a quaternion that we normalize rather than reject.
const MIN_QUAT_NORM: f64 = 1.0e-6;

/// A quaternion argument `(x, y, z, w)`, normalized.
pub(crate) fn quat(name: &str, obj: &Bound<'_, PyAny>) -> Result<Quat> {
    let q = floats::<4>(name, obj)?;
    quat_from(name, q)
}

/// Largest distance from 1 of the norm of a quaternion normalized in float32 that we accept;
/// beyond it (components whose squares overflow or underflow float32) the quaternion is
/// normalized in float64 first.
const UNIT_TOLERANCE: Real = 1.0e-3;

/// A unit quaternion from `(x, y, z, w)` (each finite in float32). A zero or near-zero
/// quaternion (norm below [`MIN_QUAT_NORM`]) is refused: it has no direction.
pub(crate) fn quat_from(name: &str, [x, y, z, w]: [f64; 4]) -> Result<Quat> {
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    if norm < MIN_QUAT_NORM {
        return Err(Error::argument(
            name,
            format!("a quaternion (x, y, z, w) must not be zero, got norm {norm}"),
        ));
    }
    let q = Quat::new_normalize(nalgebra::Quaternion::new(
        w as Real, x as Real, y as Real, z as Real,
    ));
    let c = q.quaternion().coords;
    if c.iter().all(|v| v.is_finite()) && (c.norm() - 1.0).abs() <= UNIT_TOLERANCE {
        return Ok(q);
    }
    // The squares left float32's range: normalize in float64, where they fit.
    let [x, y, z, w] = [x / norm, y / norm, z / norm, w / norm].map(|v| v as Real);
    Ok(Quat::new_unchecked(nalgebra::Quaternion::new(w, x, y, z)))
}

/// `(x, y, z, w)` of a quaternion.
pub(crate) fn quat_xyzw(q: &Quat) -> [Real; 4] {
    let c = q.quaternion().coords; // nalgebra stores (i, j, k, w)
    [c.x, c.y, c.z, c.w]
}

/// A float64 numpy array of a vector.
pub(crate) fn array<'py, const N: usize>(
    py: Python<'py>,
    v: [Real; N],
) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_iter(py, v.iter().map(|x| *x as f64))
}

/// A float64 numpy array of a 3-vector.
pub(crate) fn array3<'py>(py: Python<'py>, v: &Vec3) -> Bound<'py, PyArray1<f64>> {
    array(py, [v.x, v.y, v.z])
}

/// A `[n, k]` float array argument, converted to float32 (any real dtype is accepted), each value
/// checked finite in float32 (a float64 1e39 is refused, not turned into inf).
pub(crate) fn rows<'py>(
    name: &str,
    obj: &Bound<'py, PyAny>,
    n: usize,
    k: usize,
) -> Result<Vec<f32>> {
    // A sequence that claims the wrong number of items is refused before numpy reads (or
    // allocates) it.
    if claimed_len(obj).is_some_and(|len| len != n * k && len != n) {
        return Err(Error::shape(
            name,
            format!("a float array of shape ({n}, {k})"),
            describe(obj),
        ));
    }
    let np = obj.py().import("numpy").map_err(internal)?;
    let arr = np.call_method1("asarray", (obj, "float64")).map_err(|_| {
        Error::shape(
            name,
            format!("a float array of shape ({n}, {k})"),
            describe(obj),
        )
    })?;
    let arr = arr.cast_into::<numpy::PyArrayDyn<f64>>().map_err(|_| {
        Error::shape(
            name,
            format!("a float array of shape ({n}, {k})"),
            "another object",
        )
    })?;
    let shape = arr.shape().to_vec();
    if shape != [n, k] {
        return Err(Error::shape(
            name,
            format!("a float array of shape ({n}, {k})"),
            format!("shape {}", shape_str(&shape)),
        ));
    }
    let ro = arr.try_readonly().map_err(|e| unreadable(name, e))?;
    ro.as_array()
        .iter()
        .enumerate()
        .map(|(i, v)| narrow(format!("{name}[{}, {}]", i / k, i % k), *v))
        .collect()
}

/// Every value finite; the error names the row and column.
pub(crate) fn check_finite(name: &str, values: &[f32], k: usize) -> Result<()> {
    // A branch-free pass first (the compiler runs it in vector lanes), and the search for the
    // first bad value only when there is one: a Fleet's controls are checked every step.
    if values.iter().fold(true, |ok, v| ok & v.is_finite()) {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::argument(
            format!("{name}[{}, {}]", i / k, i % k),
            format!("must be finite, got {}", py_float(f64::from(values[i]))),
        )),
    }
}

/// `(1024, 5)`.
pub(crate) fn shape_str(shape: &[usize]) -> String {
    match shape {
        [a] => format!("({a},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Most dimensions of a numpy array (numpy's `NPY_MAXDIMS`, 64 since numpy 2).
const MAX_DIMS: usize = 64;

/// `float64 (1024, 4)` for an array, the type name otherwise.
pub(crate) fn describe(obj: &Bound<'_, PyAny>) -> String {
    if let (Ok(dtype), Ok(shape)) = (obj.getattr("dtype"), obj.getattr("shape")) {
        // A numpy shape has at most 64 dimensions; anything claiming more is not read.
        let shape: Vec<usize> = match shape.len() {
            Ok(dims) if dims <= MAX_DIMS => shape.extract().unwrap_or_default(),
            _ => Vec::new(),
        };
        return format!("{dtype} {}", shape_str(&shape));
    }
    if let Ok(n) = obj.len() {
        return format!(
            "a {} of length {n}",
            obj.get_type()
                .name()
                .map(|s| s.to_string())
                .unwrap_or_default()
        );
    }
    obj.get_type()
        .name()
        .map(|s| s.to_string())
        .unwrap_or_else(|_| "an object".into())
}

/// A numpy array argument that Rust code (another pfc call, in another thread) is writing now.
fn unreadable(name: &str, e: numpy::BorrowError) -> Error {
    Error::argument(name, format!("cannot be read now: {e}"))
}

/// A read-only view of `a` (a Fleet's `observations` and `signal_array`).
pub(crate) fn read_only_view<'py>(a: &Bound<'py, PyArray2<f32>>) -> PyResult<Bound<'py, PyAny>> {
    let v = a.call_method0("view")?;
    v.getattr("flags")?.setattr("writeable", false)?;
    Ok(v)
}

/// A float32 `[n, k]` array of zeros.
pub(crate) fn zeros2<'py>(py: Python<'py>, n: usize, k: usize) -> Bound<'py, PyArray2<f32>> {
    PyArray2::zeros(py, [n, k], false)
}

/// Wrap an unexpected Python failure (e.g. numpy missing) as an internal error.
pub(crate) fn internal(e: PyErr) -> Error {
    Error::Internal {
        reason: e.to_string(),
    }
}
