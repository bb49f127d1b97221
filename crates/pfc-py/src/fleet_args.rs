//! The checked arguments of `pfc.Fleet`: its size, its threads, the `controls` of `step`, the
//! `indices=` of its methods, the rows of `set_state`, and the controls a snapshot saves.
//!
//! Every limit is checked before anything is allocated or changed, so a refused call raises an
//! `ArgumentError` naming the argument and leaves the Fleet (or the interpreter) as it was,
//! instead of a Rust panic (an allocation that cannot succeed) or a hang (a pool of 100 000
//! threads).

use numpy::{PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use pfc_core::math::Vec3;

use crate::arrays;
use crate::chunk::{CONTROL_COLUMNS, CTRL};
use crate::error::{Error, Result};
use crate::flight::StateArgs;

/// Most aircraft in one Fleet. Each aircraft holds a rapier body and its colliders, its share of
/// a world and its rows of the float32 arrays, a few kilobytes in all: 2²⁰ aircraft already take
/// gigabytes, and far larger counts (2⁴⁰) cannot be allocated at all.
pub(crate) const MAX_FLEET: usize = 1 << 20;

/// Most threads of a Fleet's own pool (`threads=`). A Fleet splits into worlds of at most 64
/// aircraft, so more threads than this buy nothing on any machine pfc runs on, while a pool of
/// 100 000 threads takes minutes to start (or never does).
pub(crate) const MAX_THREADS: usize = 256;

/// A checked `n` argument: in 1..=[`MAX_FLEET`].
pub(crate) fn n_arg(n: i64) -> Result<usize> {
    if n < 1 {
        return Err(Error::argument("n", format!("must be >= 1, got {n}")));
    }
    if n as u64 > MAX_FLEET as u64 {
        return Err(Error::argument(
            "n",
            format!("must be <= {MAX_FLEET} aircraft (MAX_FLEET, memory), got {n}"),
        ));
    }
    Ok(n as usize)
}

/// A `controls` argument of `Fleet.step`: a float32 array of shape (n, 7), any layout, writable
/// or not, every value finite; copied into `out`. It may be a view of the Fleet's own controls
/// array (`controls[:]`, `.view()`, `.reshape(...)`): it is read completely here, before the
/// Fleet writes that array.
pub(crate) fn controls(obj: &Bound<'_, PyAny>, n: usize, out: &mut Vec<f32>) -> Result<()> {
    let expected = format!("float32 array of shape ({n}, {CTRL})");
    let arr = obj
        .cast::<PyArray2<f32>>()
        .map_err(|_| Error::shape("controls", expected.clone(), arrays::describe(obj)))?;
    if arr.shape() != [n, CTRL] {
        return Err(Error::shape(
            "controls",
            expected,
            format!("float32 {}", arrays::shape_str(arr.shape())),
        ));
    }
    let src = arr
        .try_readonly()
        .map_err(|e| Error::argument("controls", format!("cannot be read now: {e}")))?;
    out.clear();
    match src.as_slice() {
        Ok(values) => out.extend_from_slice(values),
        Err(_) => out.extend(src.as_array().iter().copied()),
    }
    arrays::check_finite("controls", out, CTRL)
}

/// A checked `threads` argument and the pool it asks for (`None`: rayon's global pool).
pub(crate) fn threads_arg(threads: Option<i64>) -> Result<(usize, Option<rayon::ThreadPool>)> {
    let t = match threads {
        None => return Ok((rayon::current_num_threads(), None)),
        Some(t) if (1..=MAX_THREADS as i64).contains(&t) => t as usize,
        Some(t) => {
            return Err(Error::argument(
                "threads",
                format!("must be in 1..={MAX_THREADS} or None (all cores), got {t}"),
            ));
        }
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(t)
        .thread_name(|i| format!("pfc-fleet-{i}"))
        .build()
        .map_err(|e| Error::argument("threads", e.to_string()))?;
    Ok((t, Some(pool)))
}

/// Fleet indices from an `indices` argument (all `n` when `None`): integers in `0..n`, or a
/// boolean mask of length `n` (numpy's meaning: the aircraft where it is true).
pub(crate) fn indices(indices: Option<&Bound<'_, PyAny>>, n: usize) -> Result<Vec<usize>> {
    let Some(obj) = indices else {
        return Ok((0..n).collect());
    };
    let bad = |_| {
        Error::argument(
            "indices",
            "expected a sequence of integers or a boolean mask",
        )
    };
    // Checked before numpy reads it: a sequence that claims more entries than any Fleet has
    // aircraft (`range(10**12)`) is refused instead of converted.
    crate::arrays::check_len("indices", obj, MAX_FLEET, "indices (MAX_FLEET)")?;
    let np = obj.py().import("numpy").map_err(bad)?;
    let arr = np
        .call_method1("asarray", (obj,))
        .and_then(|a| a.call_method1("reshape", (-1,)))
        .map_err(bad)?;
    let is_bool = arr
        .getattr("dtype")
        .and_then(|d| d.getattr("kind"))
        .and_then(|k| k.extract::<String>())
        .map_err(bad)?
        == "b";
    if is_bool {
        let mask: Vec<bool> = arr
            .call_method0("tolist")
            .and_then(|l| l.extract())
            .map_err(bad)?;
        if mask.len() != n {
            return Err(Error::argument(
                "indices",
                format!(
                    "a boolean mask must have one entry per aircraft ({n}), got {}",
                    mask.len()
                ),
            ));
        }
        return Ok((0..n).filter(|&i| mask[i]).collect());
    }
    let list: Vec<i64> = arr
        .call_method0("tolist")
        .and_then(|l| l.extract())
        .map_err(bad)?;
    list.into_iter()
        .map(|i| {
            if i >= 0 && (i as usize) < n {
                Ok(i as usize)
            } else {
                Err(Error::AircraftIndex {
                    argument: "indices",
                    index: i,
                    count: Some(n),
                })
            }
        })
        .collect()
}

/// The `k` rows of a `Fleet.set_state` call: `position`, `velocity`, `angular_velocity` `[k, 3]`
/// and `attitude` `[k, 4]` (x, y, z, w), each optional; every row is checked here, before any
/// aircraft moves.
pub(crate) fn state_rows(
    k: usize,
    position: Option<&Bound<'_, PyAny>>,
    velocity: Option<&Bound<'_, PyAny>>,
    attitude: Option<&Bound<'_, PyAny>>,
    angular_velocity: Option<&Bound<'_, PyAny>>,
) -> Result<Vec<StateArgs>> {
    let rows3 = |name: &str, a: Option<&Bound<'_, PyAny>>| {
        a.map(|a| arrays::rows(name, a, k, 3)).transpose()
    };
    let p = rows3("position", position)?;
    let v = rows3("velocity", velocity)?;
    let q = attitude
        .map(|a| arrays::rows("attitude", a, k, 4))
        .transpose()?;
    let w = rows3("angular_velocity", angular_velocity)?;
    let v3 = |x: &Option<Vec<f32>>, r: usize| {
        x.as_ref()
            .map(|x| Vec3::new(x[3 * r], x[3 * r + 1], x[3 * r + 2]))
    };
    let mut rows = Vec::with_capacity(k);
    for r in 0..k {
        let attitude = match &q {
            Some(q) => Some(arrays::quat_from(
                &format!("attitude[{r}]"),
                [q[4 * r], q[4 * r + 1], q[4 * r + 2], q[4 * r + 3]].map(f64::from),
            )?),
            None => None,
        };
        rows.push(StateArgs {
            position: v3(&p, r),
            velocity: v3(&v, r),
            attitude,
            angular_velocity: v3(&w, r),
        });
    }
    Ok(rows)
}

/// An error unless every value of the controls in force (`[N, 7]`, row by row) is finite: a
/// snapshot saves them, and the first step after `restore` would refuse a non-finite one.
pub(crate) fn check_saveable(controls: &[f32]) -> Result<()> {
    let Some(k) = controls.iter().position(|v| !v.is_finite()) else {
        return Ok(());
    };
    let (i, c) = (k / CTRL, k % CTRL);
    Err(Error::Snapshot {
        reason: format!(
            "cannot save the controls in force: aircraft {i}'s {} (controls[{i}, {c}]) is {}; \
             set it to a finite value first",
            CONTROL_COLUMNS[c],
            arrays::py_float(f64::from(controls[k]))
        ),
    })
}
