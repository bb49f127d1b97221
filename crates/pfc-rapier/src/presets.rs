//! Aircraft presets: TOML definitions shipped inside the crate, and loading your own files.
//!
//! | name | what | notes |
//! |---|---|---|
//! | `trainer` | Cessna 172 class, 1043 kg, 16.2 m², 2.5 kN | the default aircraft everywhere; tricycle gear; flaps lever |
//! | `glider` | sailplane, 400 kg, AR 18.75 | `num_engines = 0` |
//! | `twin` | light twin, 2000 kg, two 2.5 kN engines on the wings | engine 1 left, engine 2 right |
//!
//! **[`load`]`(name)` is the way to get a preset**: it takes any name of [`NAMES`] and fails with
//! the list of valid names otherwise. [`trainer`] is a convenience that calls it for the default
//! aircraft; [`load_def`] gives a definition to edit, [`load_file`] your own TOML file.
//!
//! The files live in `crates/pfc-rapier/presets/*.toml` and are embedded with `include_str!`. Every
//! load validates the definition; an error names the file, the field and the reason:
//! `my.toml: surfaces[0].chord: must be > 0, got -1.0`.
//!
//! ```
//! use pfc_rapier::presets;
//! let trainer = presets::load("trainer")?;
//! assert_eq!(trainer.def().mass, 1043.0);
//! let err = presets::load("cessna").unwrap_err();
//! assert!(err.to_string().contains("trainer, glider, twin"));
//! # Ok::<(), pfc_rapier::Error>(())
//! ```

use std::io::Read;
use std::path::Path;

use pfc_core::aircraft::{Aircraft, AircraftDef};

use crate::error::Error;

/// Every preset: its name and its embedded TOML text, the default first. [`NAMES`], [`DEFAULT`],
/// [`source`] and the unknown-preset error all derive from this one list.
const PRESETS: [(&str, &str); 3] = [
    ("trainer", include_str!("../presets/trainer.toml")),
    ("glider", include_str!("../presets/glider.toml")),
    ("twin", include_str!("../presets/twin.toml")),
];

const fn preset_names() -> [&'static str; PRESETS.len()] {
    let mut names = [""; PRESETS.len()];
    let mut i = 0;
    while i < PRESETS.len() {
        names[i] = PRESETS[i].0;
        i += 1;
    }
    names
}

const NAME_LIST: [&str; PRESETS.len()] = preset_names();

/// The preset names, the default first.
pub const NAMES: &[&str] = &NAME_LIST;
/// The default aircraft.
pub const DEFAULT: &str = NAME_LIST[0];

/// The embedded TOML text of a preset.
pub fn source(name: &str) -> Option<&'static str> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}

/// Parse and validate TOML text; `origin` names it in errors (a file name or path).
pub fn parse(text: &str, origin: &str) -> Result<(AircraftDef, Aircraft), Error> {
    let wrap = |error| Error::Definition {
        source: origin.to_string(),
        error,
    };
    let def = AircraftDef::from_toml_str(text).map_err(wrap)?;
    let aircraft = def.validate().map_err(wrap)?;
    Ok((def, aircraft))
}

/// A preset parsed and validated; an unknown name is an error listing [`NAMES`].
fn preset(name: &str) -> Result<(AircraftDef, Aircraft), Error> {
    let text = source(name).ok_or_else(|| Error::UnknownPreset {
        name: name.to_string(),
        valid: NAMES,
    })?;
    parse(text, &format!("{name}.toml"))
}

/// A preset's definition, validated, for editing before [`AircraftDef::validate`].
pub fn load_def(name: &str) -> Result<AircraftDef, Error> {
    preset(name).map(|(d, _)| d)
}

/// A preset, validated and ready to fly. An unknown name is an error listing the valid names.
pub fn load(name: &str) -> Result<Aircraft, Error> {
    preset(name).map(|(_, a)| a)
}

/// Largest aircraft file read, bytes (4 MiB). The presets are under 10 kB, and a definition at
/// every list limit of `validate` stays well under this; the cap keeps a path such as
/// `/dev/zero` or a mistaken multi-gigabyte file from filling memory before parsing starts.
pub const MAX_DEFINITION_FILE_BYTES: u64 = 4 << 20;

/// The text of an aircraft file, refused with [`std::io::ErrorKind::InvalidData`] when it is
/// longer than [`MAX_DEFINITION_FILE_BYTES`] (read at most one byte past the cap, so an endless
/// file ends the read too) or not UTF-8.
pub fn read_definition_file(path: &Path) -> std::io::Result<String> {
    let mut text = String::new();
    std::fs::File::open(path)?
        .take(MAX_DEFINITION_FILE_BYTES + 1)
        .read_to_string(&mut text)?;
    if text.len() as u64 > MAX_DEFINITION_FILE_BYTES {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "longer than {MAX_DEFINITION_FILE_BYTES} bytes (MAX_DEFINITION_FILE_BYTES), not an aircraft file"
            ),
        ));
    }
    Ok(text)
}

/// A definition from a TOML file, validated. Errors name the file's path.
pub fn load_file(path: impl AsRef<Path>) -> Result<Aircraft, Error> {
    let path = path.as_ref();
    let text = read_definition_file(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    parse(&text, &path.display().to_string()).map(|(_, a)| a)
}

/// The default aircraft, the `trainer`: a convenience for `load("trainer")` (the embedded file is
/// checked by the tests, so this cannot fail). [`load`] is the way for every preset.
pub fn trainer() -> Aircraft {
    load(DEFAULT).expect("the embedded trainer preset is valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_loads_and_nothing_else_does() {
        assert_eq!(NAMES, ["trainer", "glider", "twin"]);
        assert_eq!(DEFAULT, "trainer");
        for name in NAMES {
            assert!(load(name).is_ok(), "{name}");
            assert!(load_def(name).is_ok(), "{name}");
        }
        match load("cessna") {
            Err(Error::UnknownPreset { name, valid }) => {
                assert_eq!(name, "cessna");
                assert_eq!(valid, NAMES);
            }
            other => panic!("{other:?}"),
        }
    }
}
