//! Aircraft presets: TOML definitions shipped inside the crate, and loading your own files.
//!
//! | name | what | notes |
//! |---|---|---|
//! | `trainer` | Cessna 172 class, 1043 kg, 16.2 m², 2.5 kN | the default aircraft everywhere; tricycle gear; flaps lever |
//! | `glider` | sailplane, 400 kg, AR 18.75 | `num_engines = 0` |
//! | `twin` | light twin, 2000 kg, two 2.5 kN engines on the wings | engine 1 left, engine 2 right |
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

use std::path::Path;

use pfc_core::aircraft::{Aircraft, AircraftDef};

use crate::error::Error;

/// The preset names, the default first.
pub const NAMES: &[&str] = &["trainer", "glider", "twin"];
/// The default aircraft.
pub const DEFAULT: &str = "trainer";

/// The embedded TOML text of a preset.
pub fn source(name: &str) -> Option<&'static str> {
    Some(match name {
        "trainer" => include_str!("../presets/trainer.toml"),
        "glider" => include_str!("../presets/glider.toml"),
        "twin" => include_str!("../presets/twin.toml"),
        _ => return None,
    })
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

/// A preset's definition, validated, for editing before [`AircraftDef::validate`].
pub fn load_def(name: &str) -> Result<AircraftDef, Error> {
    let text = source(name).ok_or_else(|| Error::UnknownPreset {
        name: name.to_string(),
        valid: NAMES,
    })?;
    parse(text, &format!("{name}.toml")).map(|(d, _)| d)
}

/// A preset, validated and ready to fly. An unknown name is an error listing the valid names.
pub fn load(name: &str) -> Result<Aircraft, Error> {
    let text = source(name).ok_or_else(|| Error::UnknownPreset {
        name: name.to_string(),
        valid: NAMES,
    })?;
    parse(text, &format!("{name}.toml")).map(|(_, a)| a)
}

/// A definition from a TOML file, validated. Errors name the file's path.
pub fn load_file(path: impl AsRef<Path>) -> Result<Aircraft, Error> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    parse(&text, &path.display().to_string()).map(|(_, a)| a)
}

/// The default aircraft, the `trainer` (the embedded file is checked by the tests, so this cannot
/// fail).
pub fn trainer() -> Aircraft {
    load(DEFAULT).expect("the embedded trainer preset is valid")
}
