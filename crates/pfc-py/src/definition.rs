//! The `aircraft` argument: a preset name, a path to a TOML file, or a dict of the same schema.
//!
//! A string that names a preset is that preset. Any other string, or an `os.PathLike`, is a path to
//! a TOML file, except that a plain word (no `.toml`, no path separator, no such file) is taken for
//! a mistyped preset and raises `PresetError` with the list of presets. A dict is converted to a
//! TOML table and read with the same rules as a file: omitted keys take their defaults, an unknown
//! key is an error naming it, and `None` means "the default".
//!
//! Every error names the field by its path, the way the core's validation does:
//! `surfaces[3].chord: must be > 0, got -1.0`.

use std::path::PathBuf;

use pfc_core::aircraft::AircraftDef;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyMapping, PyString, PyTuple};

use crate::error::{Error, Result};

/// Names of the presets shipped in the wheel (embedded in pfc-rapier), the default first.
pub(crate) fn preset_names() -> Vec<String> {
    pfc_rapier::presets::NAMES
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// A preset's definition, or `None` when no preset has that name. A preset that does not parse
/// (a bug in the wheel) is an error, not "no such preset".
fn preset(name: &str) -> Result<Option<AircraftDef>> {
    match pfc_rapier::presets::source(name) {
        Some(text) => from_toml_text(text, Some(&format!("{name}.toml"))).map(Some),
        None => Ok(None),
    }
}

/// Turn a Python value into a TOML value; `path` names it in errors.
fn to_toml(obj: &Bound<'_, PyAny>, path: &str) -> Result<Option<toml::Value>> {
    let bad = |what: String| Error::Definition {
        path: path.to_string(),
        reason: what,
        file: None,
    };
    if obj.is_none() {
        return Ok(None);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(b.is_true())));
    }
    if obj.is_instance_of::<PyInt>() {
        let v: i64 = obj
            .extract()
            .map_err(|_| bad(format!("integer out of range: {obj}")))?;
        return Ok(Some(toml::Value::Integer(v)));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(Some(toml::Value::Float(f.value())));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Some(toml::Value::String(s.to_string())));
    }
    if let Some(d) = as_dict(obj)? {
        let d = &d;
        let mut t = toml::Table::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                bad(format!(
                    "keys must be strings, got {}",
                    k.get_type()
                        .name()
                        .map(|n| n.to_string())
                        .unwrap_or_default()
                ))
            })?;
            let sub = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            if let Some(v) = to_toml(&v, &sub)? {
                t.insert(key, v);
            }
        }
        return Ok(Some(toml::Value::Table(t)));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in obj.try_iter().map_err(|e| bad(e.to_string()))?.enumerate() {
            let item = item.map_err(|e| bad(e.to_string()))?;
            let sub = format!("{path}[{i}]");
            match to_toml(&item, &sub)? {
                Some(v) => out.push(v),
                None => {
                    return Err(Error::Definition {
                        path: sub,
                        reason: "None is not allowed inside a list".into(),
                        file: None,
                    });
                }
            }
        }
        return Ok(Some(toml::Value::Array(out)));
    }
    // numpy arrays and scalars.
    if obj.hasattr("tolist").unwrap_or(false) {
        let l = obj.call_method0("tolist").map_err(|e| bad(e.to_string()))?;
        if !l.is(obj) {
            return to_toml(&l, path);
        }
    }
    let type_name = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    Err(bad(format!(
        "cannot use a value of type {type_name} in an aircraft definition (use numbers, strings, \
         booleans, lists and dicts)"
    )))
}

/// Deserialize a TOML table into a definition, with the failing field's path.
fn from_table(table: toml::Table, file: Option<&str>) -> Result<AircraftDef> {
    let value = toml::Value::Table(table);
    serde_path_to_error::deserialize::<_, AircraftDef>(value).map_err(|e| {
        let path = e.path().to_string();
        let path = if path == "." {
            "aircraft".to_string()
        } else {
            path
        };
        let reason = e.inner().message().trim().to_string();
        Error::Definition {
            path,
            reason,
            file: file.map(str::to_string),
        }
    })
}

/// Parse TOML text (a file's contents) into a definition. Syntax errors name the line.
pub(crate) fn from_toml_text(text: &str, file: Option<&str>) -> Result<AircraftDef> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
        Error::Definition {
            path: line.map_or_else(|| "toml".into(), |l| format!("line {l}")),
            reason: e.message().trim().to_string(),
            file: file.map(str::to_string),
        }
    })?;
    from_table(table, file)
}

fn from_file(path: PathBuf) -> Result<AircraftDef> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| Error::File {
        argument: "aircraft".into(),
        filename: shown.clone(),
        reason: e.to_string(),
    })?;
    from_toml_text(&text, Some(&shown))
}

fn from_name(name: &str) -> Result<AircraftDef> {
    if let Some(def) = preset(name)? {
        return Ok(def);
    }
    let looks_like_path = name.ends_with(".toml")
        || name.contains('/')
        || name.contains(std::path::MAIN_SEPARATOR)
        || std::path::Path::new(name).exists();
    if looks_like_path {
        from_file(PathBuf::from(name))
    } else {
        Err(Error::Preset {
            name: name.to_string(),
            valid: preset_names(),
        })
    }
}

/// `obj` as a dict when it is any `collections.abc.Mapping` (a dict itself, or a copy of e.g. a
/// `types.MappingProxyType`), `None` otherwise.
fn as_dict<'py>(obj: &Bound<'py, PyAny>) -> Result<Option<Bound<'py, PyDict>>> {
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(Some(d.clone()));
    }
    if obj.cast::<PyMapping>().is_err() {
        return Ok(None);
    }
    let d = PyDict::new(obj.py());
    let items = obj
        .call_method0("items")
        .and_then(|it| it.try_iter())
        .map_err(|e| Error::argument("aircraft", format!("cannot read the mapping: {e}")))?;
    for item in items {
        let (k, v): (Bound<'py, PyAny>, Bound<'py, PyAny>) = item
            .and_then(|i| i.extract())
            .map_err(|e| Error::argument("aircraft", format!("cannot read the mapping: {e}")))?;
        d.set_item(k, v)
            .map_err(|e| Error::argument("aircraft", format!("cannot read the mapping: {e}")))?;
    }
    Ok(Some(d))
}

/// The unvalidated definition an `aircraft` argument describes.
pub(crate) fn definition(obj: &Bound<'_, PyAny>) -> Result<AircraftDef> {
    if let Ok(s) = obj.cast::<PyString>() {
        return from_name(&s.to_string());
    }
    if let Some(d) = as_dict(obj)? {
        return match to_toml(d.as_any(), "")? {
            Some(toml::Value::Table(t)) => from_table(t, None),
            _ => Err(Error::argument("aircraft", "expected a dict")),
        };
    }
    if let Ok(p) = obj.extract::<PathBuf>() {
        return from_file(p);
    }
    let type_name = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    Err(Error::argument(
        "aircraft",
        format!("expected a preset name, a path to a TOML file or a dict, got {type_name}"),
    ))
}

/// The validated aircraft an `aircraft` argument describes.
pub(crate) fn aircraft(
    obj: &Bound<'_, PyAny>,
) -> Result<(AircraftDef, pfc_core::aircraft::Aircraft)> {
    let def = definition(obj)?;
    let file = obj
        .cast::<PyString>()
        .ok()
        .map(|s| s.to_string())
        .filter(|s| pfc_rapier::presets::source(s).is_none())
        .or_else(|| {
            obj.extract::<PathBuf>()
                .ok()
                .filter(|_| !obj.is_instance_of::<PyDict>())
                .map(|p| p.display().to_string())
        });
    let aircraft = def.validate().map_err(|e| Error::definition(e, file))?;
    Ok((def, aircraft))
}

/// `f` (a widened f32) as the f64 with the f32's shortest decimal representation.
fn shortest_f32(f: f64) -> f64 {
    let narrow = f as f32;
    if narrow as f64 == f {
        narrow.to_string().parse().unwrap_or(f)
    } else {
        f
    }
}

/// A TOML value as a Python object.
fn to_python<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        // The definition's fields are f32: show 0.2, not 0.20000000298023224.
        toml::Value::Float(f) => shortest_f32(*f).into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(to_python(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, to_python(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A definition as a Python dict, every field present (the schema of the TOML files).
pub(crate) fn to_dict<'py>(py: Python<'py>, def: &AircraftDef) -> PyResult<Bound<'py, PyAny>> {
    let v = toml::Value::try_from(def).map_err(|e| {
        PyErr::from(Error::Internal {
            reason: format!("cannot convert the definition: {e}"),
        })
    })?;
    to_python(py, &v)
}

/// `pfc.aircraft_definition(aircraft)`: the full definition (defaults filled in) as a dict.
#[pyfunction]
pub(crate) fn aircraft_definition<'py>(
    py: Python<'py>,
    aircraft: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (def, _) = crate::error::guard(|| self::aircraft(aircraft))?;
    to_dict(py, &def)
}

/// `pfc.presets()`: the names of the built-in aircraft (a new list of `pfc.PRESETS`).
#[pyfunction]
pub(crate) fn presets() -> Vec<String> {
    preset_names()
}
