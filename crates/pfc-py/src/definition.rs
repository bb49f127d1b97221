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
//!
//! The conversion walks the dict recursively, so it is bounded before it starts each level: at most
//! [`MAX_DEFINITION_DEPTH`] nested dicts and lists, at most [`MAX_DEFINITION_ITEMS`] entries in
//! each (checked against the length a container claims before it is read, and counted while a
//! mapping is read), and no container inside itself (`d["self"] = d`). Each raises a
//! `DefinitionError` with the path where it happened, instead of overflowing the stack.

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

/// Deepest nesting of tables and lists in a definition dict. The schema nests four deep (the
/// definition, `surfaces`, one surface, its `position`); the limit leaves room for more, and stops
/// a list nested 200 000 deep before the conversion's recursion overflows the stack.
pub(crate) const MAX_DEFINITION_DEPTH: usize = 16;

/// Most entries in one table or list of a definition dict: far more than any aircraft needs (its
/// surfaces expand to at most 256 panels, `MAX_PANELS`), and checked before the entries are read,
/// so a mapping or array that claims 10¹² of them is refused at once.
pub(crate) const MAX_DEFINITION_ITEMS: usize = 4096;

/// Where the conversion is: the field path (`surfaces[3].chord`) and the Python objects of the
/// tables and lists it is inside, outermost first (by address, to find one that contains itself).
struct Walk<'a> {
    path: &'a str,
    parents: &'a [usize],
}

impl Walk<'_> {
    fn error(&self, reason: impl Into<String>) -> Error {
        Error::Definition {
            path: if self.path.is_empty() {
                "aircraft".into()
            } else {
                self.path.to_string()
            },
            reason: reason.into(),
            file: None,
        }
    }

    /// A table or list with more than [`MAX_DEFINITION_ITEMS`] entries; `got` ends the message.
    fn too_long(&self, got: &str) -> Error {
        self.error(format!(
            "too long: a dict or list of a definition has at most {MAX_DEFINITION_ITEMS} entries \
             (MAX_DEFINITION_ITEMS){got}"
        ))
    }

    /// Step into a table or list `obj` that claims `len` entries: an error if it is one of its
    /// own parents, nests too deep or is too long; else the parents it gives its entries.
    fn enter(&self, obj: &Bound<'_, PyAny>, len: Option<usize>) -> Result<Vec<usize>> {
        let id = obj.as_ptr() as usize;
        if self.parents.contains(&id) {
            return Err(self.error(
                "the definition contains itself: this dict or list is also one of its own \
                 parents, so it has no end",
            ));
        }
        if self.parents.len() >= MAX_DEFINITION_DEPTH {
            return Err(self.error(format!(
                "nested too deep: a definition nests at most {MAX_DEFINITION_DEPTH} dicts and \
                 lists (MAX_DEFINITION_DEPTH)"
            )));
        }
        if let Some(n) = len.filter(|n| *n > MAX_DEFINITION_ITEMS) {
            return Err(self.too_long(&format!(", got {n}")));
        }
        let mut parents = self.parents.to_vec();
        parents.push(id);
        Ok(parents)
    }
}

/// Turn a Python value into a TOML value.
fn to_toml(obj: &Bound<'_, PyAny>, at: &Walk<'_>) -> Result<Option<toml::Value>> {
    let path = at.path;
    let bad = |what: String| at.error(what);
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
    if obj.cast::<PyDict>().is_ok() || obj.cast::<PyMapping>().is_ok() {
        let parents = at.enter(obj, crate::arrays::claimed_len(obj))?;
        let d = as_dict(obj, at)?;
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
            let inner = Walk {
                path: &sub,
                parents: &parents,
            };
            if let Some(v) = to_toml(&v, &inner)? {
                t.insert(key, v);
            }
        }
        return Ok(Some(toml::Value::Table(t)));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let parents = at.enter(obj, obj.len().ok())?;
        let mut out = Vec::new();
        for (i, item) in obj.try_iter().map_err(|e| bad(e.to_string()))?.enumerate() {
            let item = item.map_err(|e| bad(e.to_string()))?;
            let sub = format!("{path}[{i}]");
            let inner = Walk {
                path: &sub,
                parents: &parents,
            };
            match to_toml(&item, &inner)? {
                Some(v) => out.push(v),
                None => {
                    return Err(inner.error("None is not allowed inside a list"));
                }
            }
        }
        return Ok(Some(toml::Value::Array(out)));
    }
    // numpy arrays and scalars, their size checked before `tolist` builds the list.
    if obj.hasattr("tolist").unwrap_or(false) {
        at.enter(obj, crate::arrays::claimed_len(obj))?;
        let l = obj.call_method0("tolist").map_err(|e| bad(e.to_string()))?;
        if !l.is(obj) {
            return to_toml(&l, at);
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
    let text = pfc_rapier::presets::read_definition_file(&path).map_err(|e| Error::File {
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

/// A `collections.abc.Mapping` `obj` as a dict: itself, or a copy of a `types.MappingProxyType`
/// or any other mapping, read through `items()` at most [`MAX_DEFINITION_ITEMS`] entries far (a
/// mapping whose `items()` never ends, or is longer than it claims, stops there).
fn as_dict<'py>(obj: &Bound<'py, PyAny>, at: &Walk<'_>) -> Result<Bound<'py, PyDict>> {
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(d.clone());
    }
    let unreadable = |e: PyErr| at.error(format!("cannot read the mapping: {e}"));
    let d = PyDict::new(obj.py());
    let items = obj
        .call_method0("items")
        .and_then(|it| it.try_iter())
        .map_err(unreadable)?;
    for (i, item) in items.enumerate() {
        if i == MAX_DEFINITION_ITEMS {
            return Err(at.too_long(""));
        }
        let (k, v): (Bound<'py, PyAny>, Bound<'py, PyAny>) =
            item.and_then(|i| i.extract()).map_err(unreadable)?;
        d.set_item(k, v).map_err(unreadable)?;
    }
    Ok(d)
}

/// The unvalidated definition an `aircraft` argument describes.
pub(crate) fn definition(obj: &Bound<'_, PyAny>) -> Result<AircraftDef> {
    if let Ok(s) = obj.cast::<PyString>() {
        return from_name(&s.to_string());
    }
    if obj.cast::<PyMapping>().is_ok() {
        let root = Walk {
            path: "",
            parents: &[],
        };
        return match to_toml(obj, &root)? {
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
