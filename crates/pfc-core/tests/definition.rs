//! The aircraft definition: validation errors that name the field and the reason, mirrored panel
//! expansion, and the TOML loader.

mod common;

use common::assert_close;
use pfc_core::aircraft::{AircraftDef, DefinitionError, SurfaceDef};
use pfc_core::controls::ControlAxis;
use pfc_core::math::{Real, Vec3};

fn with_surface(s: SurfaceDef) -> AircraftDef {
    let mut def = AircraftDef::default();
    def.surfaces.push(s);
    def
}

#[track_caller]
fn error_of(def: &AircraftDef) -> DefinitionError {
    def.validate().expect_err("the definition must be rejected")
}

#[test]
fn negative_chord_names_the_field_and_the_value() {
    let e = error_of(&with_surface(SurfaceDef {
        chord: -1.0,
        ..Default::default()
    }));
    assert_eq!(e.to_string(), "surfaces[0].chord: must be > 0, got -1.0");
    assert_eq!(e.path, "surfaces[0].chord");
}

#[test]
fn the_index_is_the_offending_surface() {
    let mut def = AircraftDef::default();
    def.surfaces.push(SurfaceDef::default());
    def.surfaces.push(SurfaceDef::default());
    def.surfaces.push(SurfaceDef {
        span: 0.0,
        ..Default::default()
    });
    assert_eq!(
        error_of(&def).to_string(),
        "surfaces[2].span: must be > 0, got 0.0"
    );
}

#[test]
fn stall_angle_on_the_wrong_side_of_alpha0() {
    let e = error_of(&with_surface(SurfaceDef {
        stall_angle_high_deg: -5.0,
        ..Default::default()
    }));
    assert_eq!(
        e.to_string(),
        "surfaces[0].stall_angle_high_deg: must be above zero_lift_aoa_deg (0.0), got -5.0"
    );
    let e = error_of(&with_surface(SurfaceDef {
        zero_lift_aoa_deg: -2.0,
        stall_angle_low_deg: -1.0,
        ..Default::default()
    }));
    assert_eq!(
        e.to_string(),
        "surfaces[0].stall_angle_low_deg: must be below zero_lift_aoa_deg (-2.0), got -1.0"
    );
}

#[test]
fn efficiency_zero_is_rejected_because_induced_drag_divides_by_it() {
    let e = error_of(&with_surface(SurfaceDef {
        efficiency: 0.0,
        ..Default::default()
    }));
    assert_eq!(e.path, "surfaces[0].efficiency");
    assert!(
        e.reason.starts_with("must be in (0, 1], got 0.0"),
        "{}",
        e.reason
    );
    assert!(e.reason.contains("divides"), "{}", e.reason);
}

#[test]
fn nan_position_is_rejected() {
    let e = error_of(&with_surface(SurfaceDef {
        position: [1.0, Real::NAN, 0.0],
        ..Default::default()
    }));
    assert_eq!(
        e.to_string(),
        "surfaces[0].position[1]: must be finite, got NaN"
    );
}

#[test]
fn mounts_must_match_the_engine_count() {
    let mut def = AircraftDef::default();
    def.engine.num_engines = 2;
    def.engine.mounts = vec![[1.0, 0.0, 0.0]];
    assert_eq!(
        error_of(&def).to_string(),
        "engine.mounts: must be empty or give one mount per engine (2), got 1"
    );
    def.engine.mounts.push([-1.0, 0.0, 0.0]);
    assert!(def.validate().is_ok());
}

#[test]
fn idle_rpm_must_be_below_max_rpm() {
    let mut def = AircraftDef::default();
    def.engine.idle_rpm = 2700.0;
    assert_eq!(
        error_of(&def).to_string(),
        "engine.idle_rpm: must be below engine.max_rpm (2700.0), got 2700.0"
    );
}

#[test]
fn inertia_must_satisfy_the_triangle_inequality() {
    let mut def = AircraftDef {
        inertia: [1.0, 1.0, 3.0],
        ..Default::default()
    };
    let e = error_of(&def);
    assert_eq!(e.path, "inertia");
    assert!(e.reason.contains("triangle inequality"), "{}", e.reason);
    assert!(e.reason.contains("[1.0, 1.0, 3.0]"), "{}", e.reason);
    def.inertia = [1.0, 2.0, 3.0];
    assert!(def.validate().is_ok(), "equality is a flat plate: allowed");
}

#[test]
fn other_fields_are_checked_too() {
    let def = AircraftDef {
        mass: 0.0,
        ..Default::default()
    };
    assert_eq!(error_of(&def).to_string(), "mass: must be > 0, got 0.0");
    let def = AircraftDef {
        max_control_deflection_deg: 50.0,
        ..Default::default()
    };
    assert_eq!(
        error_of(&def).to_string(),
        "max_control_deflection_deg: must be in [0.0, 45.0], got 50.0"
    );
    let mut def = AircraftDef::default();
    def.wind.gust_vertical_scale = 3.0;
    assert_eq!(error_of(&def).path, "wind.gust_vertical_scale");
    let mut def = AircraftDef::default();
    def.colliders.push(pfc_core::aircraft::ColliderDef {
        half_extents: [1.0, -1.0, 1.0],
        ..Default::default()
    });
    assert_eq!(
        error_of(&def).to_string(),
        "colliders[0].half_extents[1]: must be > 0, got -1.0"
    );
}

#[test]
fn collider_fields_must_belong_to_its_kind() {
    use pfc_core::aircraft::{ColliderDef, ColliderKind};
    let with_collider = |c: ColliderDef| AircraftDef {
        colliders: vec![c],
        ..Default::default()
    };
    let e = error_of(&with_collider(ColliderDef {
        kind: ColliderKind::Ball,
        radius: 0.3,
        half_extents: [1.0, 1.0, 1.0],
        ..Default::default()
    }));
    assert_eq!(
        e.to_string(),
        "colliders[0].half_extents: does not apply to a ball collider (it has radius)"
    );
    let e = error_of(&with_collider(ColliderDef {
        kind: ColliderKind::Ball,
        half_height: 1.0,
        ..Default::default()
    }));
    assert_eq!(
        e.to_string(),
        "colliders[0].half_height: does not apply to a ball collider (it has radius)"
    );
    let e = error_of(&with_collider(ColliderDef {
        kind: ColliderKind::Capsule,
        half_extents: [0.1, 0.1, 0.1],
        ..Default::default()
    }));
    assert_eq!(
        e.to_string(),
        "colliders[0].half_extents: does not apply to a capsule collider \
         (it has half_height and radius)"
    );
    // Its own fields, and the others at their defaults, are fine.
    let capsule = with_collider(ColliderDef {
        kind: ColliderKind::Capsule,
        radius: 0.2,
        half_height: 1.0,
        ..Default::default()
    });
    assert!(capsule.validate().is_ok());
}

#[test]
fn mirrored_surface_expands_to_a_reflected_twin() {
    let s = SurfaceDef {
        position: [2.0, 0.5, -1.0],
        rotation_deg: [4.0, 0.0, 5.0], // incidence and dihedral
        control_axis: ControlAxis::Aileron,
        ..Default::default()
    };
    let a = with_surface(s.clone()).validate().unwrap();
    let p = a.panels();
    assert_eq!(p.len(), 2);
    assert!(!p[0].mirrored && p[1].mirrored);
    assert_eq!((p[0].surface, p[1].surface), (0, 0));
    assert_eq!(p[0].position, Vec3::new(2.0, 0.5, -1.0));
    assert_eq!(p[1].position, Vec3::new(-2.0, 0.5, -1.0));
    assert_eq!(
        p[1].axis,
        ControlAxis::Aileron,
        "the twin is an aileron too"
    );
    // The twin's frame is the reflection x → −x of the panel's.
    let reflect = |v: Vec3| Vec3::new(-v.x, v.y, v.z);
    common::assert_vec_close(
        p[1].frame.forward,
        reflect(p[0].frame.forward),
        1e-6,
        "forward",
    );
    common::assert_vec_close(
        p[1].frame.normal,
        reflect(p[0].frame.normal),
        1e-6,
        "normal",
    );
    // Dihedral: the right panel's normal leans inboard (−X), the left one's too (+X).
    assert!(p[0].frame.normal.x < -0.05 && p[1].frame.normal.x > 0.05);
    assert_close(p[0].aero.area, 36.0, 1e-5, "area c·b");
    assert_close(p[0].aero.aspect_ratio, 8.0 / 4.5, 1e-6, "AR = b/c");
    // Not mirrored: one panel.
    let one = with_surface(SurfaceDef { mirror: false, ..s })
        .validate()
        .unwrap();
    assert_eq!(one.panels().len(), 1);
}

#[test]
fn fin_rotation_puts_the_normal_to_the_right() {
    let a = with_surface(SurfaceDef {
        rotation_deg: [0.0, 0.0, -90.0],
        mirror: false,
        ..Default::default()
    })
    .validate()
    .unwrap();
    let f = a.panels()[0].frame;
    common::assert_vec_close(f.normal, Vec3::x(), 1e-6, "fin normal +X");
    common::assert_vec_close(f.forward, -Vec3::z(), 1e-6, "fin forward −Z");
}

#[cfg(feature = "toml")]
mod toml_loader {
    use super::*;
    use pfc_core::aero::LiftModel;
    use pfc_core::aircraft::{AirflowMode, ColliderDef, ColliderKind};
    use pfc_core::atmosphere::AtmosphereModel;

    #[test]
    fn omitted_fields_take_their_defaults() {
        let text = r#"
            name = "trainer"
            mass = 1043.0

            [engine]
            max_rpm = 2600.0

            [[surfaces]]
            name = "wing"
            chord = 1.5
            lift_model = "khan_nahon"
        "#;
        let def = AircraftDef::from_toml_str(text).unwrap();
        assert_eq!(def.name, "trainer");
        assert_eq!(def.mass, 1043.0);
        assert_eq!(def.engine.max_rpm, 2600.0);
        assert_eq!(def.engine.idle_rpm, 800.0, "engine.idle_rpm defaulted");
        assert_eq!(def.max_control_deflection_deg, 25.0);
        assert_eq!(def.wind, pfc_core::wind::WindParams::default());
        let s = &def.surfaces[0];
        assert_eq!((s.chord, s.span, s.lift_slope), (1.5, 8.0, 5.5));
        assert_eq!(s.lift_model, LiftModel::KhanNahon);
        assert!(s.mirror);
        assert!(def.validate().is_ok());
        assert_eq!(
            AircraftDef::from_toml_str("").unwrap(),
            AircraftDef::default()
        );
    }

    #[test]
    fn unknown_field_is_an_error_that_names_it() {
        let text = "[[surfaces]]\nname = \"wing\"\nchordd = 1.5\n";
        let e = AircraftDef::from_toml_str(text).unwrap_err();
        assert!(e.to_string().contains("chordd"), "{e}");
        assert!(e.to_string().ends_with("(line 3)"), "{e}");
        assert_eq!(
            e.to_string(),
            "surfaces[0].chordd: unknown field, did you mean 'chord'? (line 3)"
        );
        let e = AircraftDef::from_toml_str("[engine]\nmax_rmp = 1.0\n").unwrap_err();
        assert!(e.to_string().contains("max_rmp"), "{e}");
        assert_eq!(
            e.to_string(),
            "engine.max_rmp: unknown field, did you mean 'max_rpm'? (line 2)"
        );
        let e = AircraftDef::from_toml_str("mass = \"heavy\"\n").unwrap_err();
        assert!(e.to_string().ends_with("(line 1)"), "{e}");
        assert_eq!(
            e.to_string(),
            "mass: invalid type: string \"heavy\", expected f32 (line 1)"
        );
        assert_eq!(e.path, "mass");
    }

    /// A definition long enough that the slip sits deep in it, as in a real file.
    const TRAINER_HEAD: &str = r#"name = "trainer"
mass = 1043.0
inertia = [1825.0, 2667.0, 1285.0]

[engine]
num_engines = 1
max_thrust_per_engine = 3000.0
max_rpm = 2700.0

[[surfaces]]
name = "wing"
chord = 1.5
span = 5.4
position = [2.7, 0.0, 0.0]
control_axis = "aileron"
"#;

    #[test]
    fn an_unknown_field_gives_its_path_a_suggestion_and_the_line() {
        // The head is lines 1–15; the misspelt key is on line 16.
        let text = format!("{TRAINER_HEAD}flap_fractoin = 0.25\n");
        let e = AircraftDef::from_toml_str(&text).unwrap_err();
        assert_eq!(
            e.to_string(),
            "surfaces[0].flap_fractoin: unknown field, did you mean 'flap_fraction'? (line 16)"
        );
        assert_eq!(e.path, "surfaces[0].flap_fractoin");
        // The second [[surfaces]] table (line 17) is index 1; its slip is on line 19.
        let text = format!("{TRAINER_HEAD}\n[[surfaces]]\nname = \"tail\"\nchrod = 1.0\n");
        let e = AircraftDef::from_toml_str(&text).unwrap_err();
        assert_eq!(
            e.to_string(),
            "surfaces[1].chrod: unknown field, did you mean 'chord'? (line 19)"
        );
    }

    #[test]
    fn an_unknown_field_far_from_every_name_lists_the_expected_ones() {
        let e = AircraftDef::from_toml_str("[wind]\nturbulence = 1.0\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "wind.turbulence: unknown field, expected one of 'wind_scale', \
             'wind_surface_fraction', 'wind_gradient_height', 'gust_intensity', \
             'gust_vertical_scale' (line 2)"
        );
    }

    #[test]
    fn an_unknown_enum_value_names_the_value_and_suggests_one() {
        let e = AircraftDef::from_toml_str("airflow = \"per_surfce\"\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "airflow: unknown value 'per_surfce', did you mean 'per_surface'? (line 1)"
        );
    }

    #[test]
    fn a_duplicate_table_names_the_key_and_its_path() {
        // The second [engine] header is on line 17 (after the 15-line head and a blank line).
        let text = format!("{TRAINER_HEAD}\n[engine]\nidle_rpm = 700.0\n");
        let e = AircraftDef::from_toml_str(&text).unwrap_err();
        assert_eq!(e.to_string(), "engine: duplicate key 'engine' (line 17)");
        assert_eq!(e.path, "engine");
    }

    #[test]
    fn a_duplicate_key_in_a_table_names_the_key_and_its_path() {
        // `chord` again, on line 16, in the first [[surfaces]] table.
        let text = format!("{TRAINER_HEAD}chord = 1.6\n");
        let e = AircraftDef::from_toml_str(&text).unwrap_err();
        assert_eq!(
            e.to_string(),
            "surfaces[0].chord: duplicate key 'chord' (line 16)"
        );
        let e = AircraftDef::from_toml_str("mass = 1.0\nmass = 2.0\n").unwrap_err();
        assert_eq!(e.to_string(), "mass: duplicate key 'mass' (line 2)");
    }

    #[test]
    fn a_syntax_error_keeps_its_line_as_the_path() {
        let e = AircraftDef::from_toml_str("mass = = 1.0\n").unwrap_err();
        assert_eq!(e.path, "line 1");
    }

    #[test]
    fn a_collider_field_of_another_kind_is_refused_with_its_path() {
        let text = r#"
            [[colliders]]
            name = "wheel"
            kind = "ball"
            radius = 0.3

            [[colliders]]
            name = "fuselage"
            kind = "cuboid"
            half_extents = [0.5, 0.5, 2.0]
            radius = -0.3
        "#;
        let def = AircraftDef::from_toml_str(text).unwrap();
        assert_eq!(
            error_of(&def).to_string(),
            "colliders[1].radius: does not apply to a cuboid collider (it has half_extents)"
        );
    }

    #[test]
    fn round_trip_through_toml() {
        let mut def = common::light_aircraft_def();
        def.name = "round trip".into();
        def.airflow = AirflowMode::PerSurface;
        def.atmosphere.model = AtmosphereModel::Isa;
        def.engine.num_engines = 2;
        def.engine.mounts = vec![[-2.0, 0.0, -0.5], [2.0, 0.0, -0.5]];
        def.flaps.enabled = true;
        def.input_shaper.pitch_scale = 0.6;
        def.surfaces[1].lift_model = LiftModel::KhanNahon;
        def.surfaces[2].zero_lift_aoa_deg = -1.25;
        def.colliders.push(ColliderDef {
            name: "gear".into(),
            kind: ColliderKind::Ball,
            radius: 0.3,
            position: [0.0, -1.2, -1.0],
            ..Default::default()
        });
        let text = def.to_toml_string().unwrap();
        assert!(text.contains("[[surfaces]]"), "{text}");
        let back = AircraftDef::from_toml_str(&text).unwrap();
        assert_eq!(back, def);
        assert_eq!(
            AircraftDef::from_toml_str(&AircraftDef::default().to_toml_string().unwrap()).unwrap(),
            AircraftDef::default()
        );
    }

    #[test]
    fn center_of_mass_is_canonical_and_centre_of_mass_is_accepted() {
        use pfc_core::aircraft::AirflowMode;
        let american = "center_of_mass = [0.0, -0.25, 0.5]\nairflow = \"center_of_mass\"\n";
        let british = "centre_of_mass = [0.0, -0.25, 0.5]\nairflow = \"centre_of_mass\"\n";
        let a = AircraftDef::from_toml_str(american).unwrap();
        let b = AircraftDef::from_toml_str(british).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.center_of_mass, [0.0, -0.25, 0.5]);
        assert_eq!(a.airflow, AirflowMode::CentreOfMass);
        // Written back, both use the one canonical spelling.
        let text = b.to_toml_string().unwrap();
        assert!(text.contains("center_of_mass = ["), "{text}");
        assert!(text.contains("airflow = \"center_of_mass\""), "{text}");
        assert!(!text.contains("centre"), "{text}");
    }
}
