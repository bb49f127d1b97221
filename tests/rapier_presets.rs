//! Presets load and validate; broken files get errors that name the file, the field and the reason.

use pfc::rapier::{Error, presets};

#[test]
fn every_preset_loads_and_validates() {
    for name in presets::NAMES {
        let a = presets::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(a.def().name, *name);
        assert!(!a.panels().is_empty());
        assert!(
            !a.def().colliders.is_empty(),
            "{name} has no colliders to stand on"
        );
        let def = presets::load_def(name).unwrap();
        assert_eq!(&def.validate().unwrap(), &a);
    }
    assert_eq!(presets::NAMES[0], presets::DEFAULT);
}

#[test]
fn the_trainer_matches_the_cessna_172_class_numbers() {
    let t = presets::trainer();
    let d = t.def();
    assert_eq!(d.mass, 1043.0);
    assert_eq!(d.airflow, pfc::core::aircraft::AirflowMode::PerSurface);
    assert!(d.flaps.enabled);
    let wing: Vec<_> = t
        .panels()
        .iter()
        .filter(|p| p.frame.normal.y > 0.9 && p.position.z.abs() < 1.0)
        .collect();
    let area: f32 = wing.iter().map(|p| p.aero.area).sum();
    let span = wing
        .iter()
        .map(|p| p.position.x.abs() + 0.5 * 2.0 * p.half_span.norm())
        .fold(0.0, f32::max)
        * 2.0;
    assert!((area - 16.2).abs() < 0.05, "wing area {area}");
    assert!((span - 11.0).abs() < 0.05, "span {span}");
    for p in &wing {
        assert!((p.aero.aspect_ratio - 11.0 * 11.0 / 16.2).abs() < 0.01);
    }
    assert!(
        t.panels()
            .iter()
            .filter(|p| p.axis != pfc::core::controls::ControlAxis::None)
            .all(|p| p.aero.flap_fraction > 0.0)
    );
    assert_eq!(
        d.engine.max_thrust_per_engine * d.engine.num_engines as f32,
        2500.0
    );
}

#[test]
fn the_glider_has_no_engine_and_a_high_aspect_ratio() {
    let g = presets::load("glider").unwrap();
    assert_eq!(g.engine_count(), 0);
    assert!(g.panels().iter().any(|p| p.aero.aspect_ratio > 15.0));
}

#[test]
fn the_twin_has_two_engines_on_the_wings() {
    let t = presets::load("twin").unwrap();
    assert_eq!(t.engine_count(), 2);
    let m = t.engine_mounts();
    assert!(m[0].x < -1.0 && m[1].x > 1.0);
}

#[test]
fn an_unknown_preset_lists_the_valid_names() {
    let e = presets::load("cessna").unwrap_err();
    assert!(matches!(e, Error::UnknownPreset { .. }));
    assert_eq!(
        e.to_string(),
        "unknown preset `cessna`; valid presets: trainer, glider, twin"
    );
}

#[test]
fn a_broken_file_names_the_file_the_field_and_the_reason() {
    let dir = std::env::temp_dir().join(format!("pfc-rapier-presets-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = presets::source("trainer")
        .unwrap()
        .replacen("chord = 1.0\n", "chord = -1.0\n", 1);
    let path = dir.join("broken_trainer.toml");
    std::fs::write(&path, text).unwrap();
    let e = presets::load_file(&path).unwrap_err();
    let Error::Definition { source, error } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(source, &path.display().to_string());
    assert_eq!(error.path, "surfaces[2].chord");
    assert_eq!(error.reason, "must be > 0, got -1.0");
    assert_eq!(
        e.to_string(),
        format!(
            "{}: surfaces[2].chord: must be > 0, got -1.0",
            path.display()
        )
    );

    // A TOML mistake: an unknown field, with its line.
    let path2 = dir.join("typo.toml");
    std::fs::write(&path2, "name = \"x\"\nmass = 900.0\nwingspan = 3.0\n").unwrap();
    let e = presets::load_file(&path2).unwrap_err();
    let msg = e.to_string();
    assert!(msg.starts_with(&path2.display().to_string()), "{msg}");
    assert!(msg.contains("line 3") && msg.contains("wingspan"), "{msg}");

    // A file that is not there.
    let e = presets::load_file(dir.join("missing.toml")).unwrap_err();
    assert!(matches!(e, Error::Io { .. }), "{e:?}");

    // A file one byte over the cap is refused before it is parsed (and an endless one, such as
    // /dev/zero, stops there instead of filling memory).
    let big = dir.join("big.toml");
    let len = presets::MAX_DEFINITION_FILE_BYTES as usize + 1;
    std::fs::write(&big, " ".repeat(len)).unwrap();
    let e = presets::load_file(&big).unwrap_err();
    assert!(
        e.to_string().ends_with(
            "longer than 4194304 bytes (MAX_DEFINITION_FILE_BYTES), not an aircraft file"
        ),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
