//! Target `toml_definition`: the TOML loader and validation
//! ([`AircraftDef::from_toml_str`], [`AircraftDef::validate`], [`AircraftDef::to_toml_string`]).
//!
//! A definition file is user input: `pfc fly --aircraft my.toml` and `presets::load_file` read
//! whatever is on disk. The input bytes are read as UTF-8 (invalid sequences replaced), and:
//!
//! 1. **Loading never panics.** An error names a path and a reason, both non-empty (the loader
//!    finds paths from byte spans, where a slice at a wrong offset would panic).
//! 2. **Validation never panics** on anything the loader accepts, and what it builds is
//!    consistent: the [`Aircraft`] keeps the definition, has at most [`MAX_PANELS`] panels and one
//!    mount per engine, and [`State::new`] / [`Output::new`] size their buffers from it.
//! 3. **Writing and reading back loses nothing.** Every loaded definition, valid or not, is
//!    written with [`AircraftDef::to_toml_string`] (which must not fail: TOML holds NaN and the
//!    infinities) and read back with [`AircraftDef::from_toml_str`] to the same value: equal
//!    under `PartialEq` when it holds no NaN, and with the same `Debug` text (every float's shortest
//!    round-trip digits, `NaN` for a NaN) always. Validation then gives the same outcome on both:
//!    equal aircraft, or the same error. The written text is a fixed point: writing the read-back
//!    definition gives the same text.

use pfc_core::aircraft::{Aircraft, AircraftDef, MAX_PANELS};
use pfc_core::model::{Output, State};

/// Run the target on one input (see the [module](self) docs).
pub fn toml_definition(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let def = match AircraftDef::from_toml_str(&text) {
        Ok(def) => def,
        Err(e) => {
            assert!(!e.path.is_empty() && !e.reason.is_empty(), "{e:?}");
            return;
        }
    };
    let outcome = def.validate();
    if let Ok(aircraft) = &outcome {
        check_aircraft(&def, aircraft);
    }

    let written = def
        .to_toml_string()
        .unwrap_or_else(|e| panic!("a loaded definition does not write: {e}\n{def:?}"));
    let back = AircraftDef::from_toml_str(&written)
        .unwrap_or_else(|e| panic!("written TOML does not load: {e}\n{written}"));
    assert_eq!(
        format!("{back:?}"),
        format!("{def:?}"),
        "the round trip changed the definition:\n{written}"
    );
    // A NaN is unequal to itself; the Debug text above compares it. (A name holding "NaN" only
    // skips this second, stricter comparison.)
    if !format!("{def:?}").contains("NaN") {
        assert_eq!(
            back, def,
            "the round trip changed the definition:\n{written}"
        );
    }
    assert_eq!(
        back.validate(),
        outcome,
        "the round trip changed validation:\n{written}"
    );
    let rewritten = back.to_toml_string().expect("it wrote once");
    assert_eq!(rewritten, written, "the written TOML is not a fixed point");
}

/// Property 2: what validation built fits the definition.
fn check_aircraft(def: &AircraftDef, aircraft: &Aircraft) {
    assert_eq!(aircraft.def(), def);
    let mirrored = def.surfaces.iter().filter(|s| s.mirror).count();
    assert_eq!(aircraft.panels().len(), def.surfaces.len() + mirrored);
    assert!(aircraft.panels().len() <= MAX_PANELS);
    assert_eq!(aircraft.engine_mounts().len(), def.engine.num_engines);
    let state = State::new(aircraft);
    let out = Output::new(aircraft);
    assert_eq!(state.engines.len(), def.engine.num_engines);
    assert_eq!(
        out.impulses.len(),
        aircraft.panels().len() + 1 + def.engine.num_engines
    );
}
