//! Model assembly, presets, files and validation.
use ride_model::file::{from_toml_str, FileError};
use ride_model::{presets, ModelError};

fn data(name: &str) -> String {
    let path = format!("{}/../../data/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn every_preset_equals_its_file_in_data() {
    assert_eq!(presets::NAMES.len(), 7);
    for name in presets::NAMES {
        let file = from_toml_str(&data(&format!("{name}.toml")))
            .unwrap_or_else(|e| panic!("data/{name}.toml: {e}"));
        let preset = presets::by_name(name).unwrap();
        assert_eq!(file, preset, "data/{name}.toml differs from the preset");
        assert_eq!(preset.name(), *name);
    }
    assert!(presets::by_name("nope").is_none());
}

#[test]
fn the_new_presets_have_the_papers_values_and_roles() {
    let paper = presets::paper_8dof();
    let sq = presets::seat_quarter_car();
    assert_eq!(sq.dof_names(), ["st", "cf", "s", "u"]);
    let d = presets::driver_rigid_seat();
    assert_eq!(d.dof_names(), ["h", "ut", "lt", "tp"]);
    for m in [&sq, &d] {
        for p in m.parameters() {
            // Every value is the paper's, under the paper's name; c_u is the (zero) tire damper.
            assert_eq!(
                paper.get(&p.name).unwrap(),
                p.value,
                "{} {}",
                m.name(),
                p.name
            );
        }
    }
    let r = sq.roles();
    assert_eq!(
        (r.head, r.seat_surface, r.seat_base),
        (None, Some(0), Some(1))
    );
    let r = d.roles();
    assert_eq!((r.head, r.seat_surface, r.seat_base), (Some(0), None, None));
    // The driver sits on the base: k_tp and c_tp join tp to the road.
    let mats = d.assemble();
    assert_eq!(mats.road_stiffness, [0.0, 0.0, 0.0, 90000.0]);
    assert_eq!(mats.road_damping, [0.0, 0.0, 0.0, 2064.0]);
    let mats = sq.assemble();
    assert_eq!(mats.road_stiffness, [0.0, 0.0, 0.0, 160000.0]);
    assert_eq!(mats.stiffness[(0, 1)], -18000.0);
}

#[test]
fn paper_preset_has_the_seed_values_and_names() {
    let m = presets::paper_8dof();
    assert_eq!(m.dof_names(), ["h", "ut", "lt", "tp", "st", "cf", "s", "u"]);
    let expect = [
        ("m_h", 5.31),
        ("m_ut", 28.49),
        ("m_lt", 8.62),
        ("m_tp", 12.78),
        ("m_st", 1.0),
        ("m_cf", 15.0),
        ("m_s", 270.0),
        ("m_u", 27.0),
        ("k_h", 310000.0),
        ("k_ut", 183000.0),
        ("k_lt", 162800.0),
        ("k_tp", 90000.0),
        ("k_st", 18000.0),
        ("k_cf", 31000.0),
        ("k_s", 20000.0),
        ("k_u", 160000.0),
        ("c_h", 400.0),
        ("c_ut", 4750.0),
        ("c_lt", 4585.0),
        ("c_tp", 2064.0),
        ("c_st", 200.0),
        ("c_cf", 830.0),
        ("c_s", 2000.0),
        ("c_u", 0.0),
    ];
    assert_eq!(m.parameters().len(), expect.len());
    for (name, value) in expect {
        assert_eq!(m.get(name).unwrap(), value, "{name}");
    }
}

#[test]
fn assembly_matches_the_papers_equations() {
    // Hand-written Eqs. (1)-(8) with the Eq. (4) erratum corrected (c_lt in the lt-tp term).
    let m = presets::paper_8dof();
    let a = m.assemble();
    let k = [
        310000.0, 183000.0, 162800.0, 90000.0, 18000.0, 31000.0, 20000.0, 160000.0,
    ];
    let c = [400.0, 4750.0, 4585.0, 2064.0, 200.0, 830.0, 2000.0, 0.0];
    for i in 0..8 {
        let above_k = if i > 0 { k[i - 1] } else { 0.0 };
        let above_c = if i > 0 { c[i - 1] } else { 0.0 };
        assert_eq!(a.stiffness[(i, i)], above_k + k[i]);
        assert_eq!(a.damping[(i, i)], above_c + c[i]);
        if i < 7 {
            assert_eq!(a.stiffness[(i, i + 1)], -k[i]);
            assert_eq!(a.damping[(i, i + 1)], -c[i]);
        }
    }
    assert_eq!(a.stiffness.asymmetry(), 0.0);
    assert_eq!(a.damping.asymmetry(), 0.0);
    assert_eq!(
        a.road_stiffness,
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 160000.0]
    );
    assert!(a.is_tridiagonal());
}

#[test]
fn state_space_with_tire_damper_reproduces_second_order_equations() {
    // x = [q; q̇ − M⁻¹ b_c y]; check q̈ from the realisation equals M⁻¹(−Kq − Cq̇ + b y + b_c ẏ)
    // at an arbitrary point (q, q̇, y, ẏ).
    let mut m = presets::paper_8dof();
    m.set("c_u", 150.0).unwrap();
    let mm = m.assemble();
    let ss = m.state_space();
    let n = 8;
    let q: Vec<f64> = (0..n).map(|i| 0.01 * (i as f64 + 1.0)).collect();
    let qd: Vec<f64> = (0..n).map(|i| -0.2 + 0.05 * i as f64).collect();
    let (y, yd) = (0.003, -0.4);
    let mut x = vec![0.0; 2 * n];
    for i in 0..n {
        x[i] = q[i];
        x[n + i] = qd[i] - mm.road_damping[i] / mm.mass[i] * y;
    }
    for i in 0..n {
        let mut want = mm.road_stiffness[i] * y + mm.road_damping[i] * yd;
        for j in 0..n {
            want -= mm.stiffness[(i, j)] * q[j] + mm.damping[(i, j)] * qd[j];
        }
        want /= mm.mass[i];
        let mut got = ss.acc_d[i] * y + ss.acc_e[i] * yd;
        for (j, xj) in x.iter().enumerate() {
            got += ss.acc_c[(i, j)] * xj;
        }
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{i}: {got} vs {want}"
        );
        // and q̇ = [0 I] x + M⁻¹ b_c y
        let mut qdot = ss.b[i] * y;
        for (j, xj) in x.iter().enumerate() {
            qdot += ss.a[(i, j)] * xj;
        }
        assert!((qdot - qd[i]).abs() < 1e-15);
    }
}

#[test]
fn invalid_values_are_refused_and_the_model_is_unchanged() {
    let mut m = presets::paper_8dof();
    let before = m.clone();
    assert_eq!(
        m.set("m_h", -1.0),
        Err(ModelError::NonPositiveMass {
            name: "m_h".into(),
            value: -1.0
        })
    );
    assert!(matches!(
        m.set("m_h", f64::NAN),
        Err(ModelError::NonPositiveMass { .. })
    ));
    assert!(matches!(
        m.set("k_tp", -5.0),
        Err(ModelError::NegativeCoefficient { .. })
    ));
    assert!(matches!(
        m.set("c_tp", f64::INFINITY),
        Err(ModelError::NegativeCoefficient { .. })
    ));
    match m.set("k_x", 1.0) {
        Err(ModelError::UnknownParameter { name, known }) => {
            assert_eq!(name, "k_x");
            assert!(known.contains(&"k_h".to_string()));
        }
        other => panic!("{other:?}"),
    }
    // A zero tire spring leaves the whole chain floating.
    match m.set("k_u", 0.0) {
        Err(ModelError::NotGrounded { dofs }) => assert_eq!(dofs.len(), 8),
        other => panic!("{other:?}"),
    }
    // A zero neck spring leaves the head floating.
    match m.set("k_h", 0.0) {
        Err(ModelError::NotGrounded { dofs }) => assert_eq!(dofs, ["h"]),
        other => panic!("{other:?}"),
    }
    assert_eq!(m, before);
    // A zero damper is fine.
    m.set("c_h", 0.0).unwrap();
}

#[test]
fn file_errors_name_the_problem() {
    let dup = r#"
name = "x"
[[dof]]
name = "a"
mass_kg = 1.0
[[spring]]
name = "m_a"
between = ["a", "road"]
stiffness_n_m = 1.0
"#;
    assert_eq!(
        from_toml_str(dup),
        Err(FileError::Model(ModelError::DuplicateName {
            name: "m_a".into()
        }))
    );
    let unknown_dof = dup.replace("\"m_a\"", "\"k\"").replace("[\"a\"", "[\"b\"");
    assert!(matches!(
        from_toml_str(&unknown_dof),
        Err(FileError::Model(ModelError::UnknownDof { .. }))
    ));
    let typo = dup.replace("mass_kg", "mas_kg");
    match from_toml_str(&typo) {
        Err(e @ FileError::UnknownKey { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with(
                    "line 5, column 1: unknown key `mas_kg` in [[dof]]; did you mean `mass_kg`?"
                ),
                "{msg}"
            );
            assert!(msg.contains("allowed keys: name, description, mass_kg, mass_name"));
        }
        other => panic!("{other:?}"),
    }
    let floating = "name = \"x\"\n[[dof]]\nname = \"a\"\nmass_kg = 1.0\n";
    assert!(matches!(
        from_toml_str(floating),
        Err(FileError::Model(ModelError::NotGrounded { .. }))
    ));
    let empty = "name = \"x\"\n";
    assert_eq!(
        from_toml_str(empty),
        Err(FileError::Model(ModelError::Empty))
    );
}

/// One misspelt key per table: refused with the table, the key, its place and the closest key.
#[test]
fn unknown_keys_get_a_did_you_mean() {
    let good = data("quarter-car.toml");
    let cases = [
        (
            "name = \"quarter-car\"",
            "nmae = \"quarter-car\"",
            "the top level",
            "nmae",
            Some("name"),
        ),
        (
            "mass_kg = 270.0",
            "mass = 270.0",
            "[[dof]]",
            "mass",
            Some("mass_kg"),
        ),
        (
            "stiffness_n_m = 20000.0",
            "stifness_n_m = 20000.0",
            "[[spring]]",
            "stifness_n_m",
            Some("stiffness_n_m"),
        ),
        (
            "damping_n_s_m = 2000.0",
            "Damping_N_s_m = 2000.0",
            "[[damper]]",
            "Damping_N_s_m",
            Some("damping_n_s_m"),
        ),
        (
            "between = [\"s\", \"u\"]\nstiffness_n_m = 20000.0",
            "betwen = [\"s\", \"u\"]\nstiffness_n_m = 20000.0",
            "[[spring]]",
            "betwen",
            Some("between"),
        ),
        (
            "mass_kg = 27.0",
            "mass_kg = 27.0\ncolour = \"red\"",
            "[[dof]]",
            "colour",
            None,
        ),
    ];
    for (from, to, table_want, key_want, suggestion_want) in cases {
        assert!(good.contains(from), "{from}");
        let text = good.replacen(from, to, 1);
        let bad_line = text.lines().position(|l| l.starts_with(key_want)).unwrap() + 1;
        match from_toml_str(&text) {
            Err(FileError::UnknownKey {
                line,
                column,
                table,
                key,
                suggestion,
                allowed,
            }) => {
                assert_eq!((line, column), (bad_line, 1), "{key_want}");
                assert_eq!(table, table_want);
                assert_eq!(key, key_want);
                assert_eq!(suggestion, suggestion_want, "{key_want}");
                assert!(!allowed.contains(&key.as_str()));
            }
            other => panic!("{key_want}: {other:?}"),
        }
    }
    let roles = "name = \"x\"\n[roles]\nhed = \"a\"\n[[dof]]\nname = \"a\"\nmass_kg = 1.0\n";
    assert!(matches!(
        from_toml_str(roles),
        Err(FileError::UnknownKey {
            table: "[roles]",
            suggestion: Some("head"),
            line: 3,
            ..
        })
    ));
}

#[test]
fn syntax_and_type_errors_carry_line_and_column() {
    let text = "name = \"x\"\n[[dof]]\nname = \"a\"\nmass_kg = \"heavy\"\n";
    match from_toml_str(text) {
        Err(
            e @ FileError::Syntax {
                line: 4,
                column: 11,
                ..
            },
        ) => {
            let msg = e.to_string();
            assert!(msg.starts_with("line 4, column 11: invalid type"), "{msg}");
            assert!(msg.contains("mass_kg = \"heavy\""), "{msg}");
            assert!(!msg.contains('\n'), "one line: {msg}");
        }
        other => panic!("{other:?}"),
    }
    let missing = "name = \"x\"\n[[dof]]\nname = \"a\"\n";
    match from_toml_str(missing) {
        Err(e @ FileError::Syntax { line: 2, .. }) => {
            assert!(e.to_string().contains("missing field `mass_kg`"), "{e}")
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        from_toml_str("name = \"x\"\nname = \"y\"\n"),
        Err(FileError::Syntax { line: 2, .. })
    ));
    assert!(matches!(
        from_toml_str("name = \"x\n"),
        Err(FileError::Syntax { line: 1, .. })
    ));
    // Integers are numbers; nan and inf are TOML floats and refused by validation.
    let int = "name = \"x\"\n[[dof]]\nname = \"a\"\nmass_kg = 2\n[[spring]]\nname = \"k\"\nbetween = [\"a\", \"road\"]\nstiffness_n_m = 100\n";
    assert_eq!(from_toml_str(int).unwrap().get("m_a").unwrap(), 2.0);
    for bad in ["nan", "inf", "-inf", "-1.0", "0.0"] {
        let t = int.replace("mass_kg = 2", &format!("mass_kg = {bad}"));
        assert!(
            matches!(
                from_toml_str(&t),
                Err(FileError::Model(ModelError::NonPositiveMass { .. }))
            ),
            "{bad}"
        );
    }
    let t = int.replace("stiffness_n_m = 100", "stiffness_n_m = nan");
    assert!(matches!(
        from_toml_str(&t),
        Err(FileError::Model(ModelError::NegativeCoefficient { .. }))
    ));
}

#[test]
fn names_are_checked_and_the_size_is_bounded() {
    let base = "name = \"x\"\n[[dof]]\nname = \"a\"\nmass_kg = 1.0\n[[spring]]\nname = \"k\"\nbetween = [\"a\", \"road\"]\nstiffness_n_m = 1.0\n";
    for (from, to) in [
        ("name = \"a\"", "name = \"\""),
        ("name = \"a\"", "name = \"a,b\""),
        ("name = \"a\"", "name = \"1a\""),
        ("name = \"k\"", "name = \"k k\""),
    ] {
        let t = base.replace(from, to).replace("[\"a\"", "[\"a,b\"");
        assert!(
            matches!(
                from_toml_str(&t),
                Err(FileError::Model(ModelError::InvalidName { .. }))
            ),
            "{to}: {:?}",
            from_toml_str(&t)
        );
    }
    let road = base.replace("[\"a\", \"road\"]", "[\"road\", \"road\"]");
    assert_eq!(
        from_toml_str(&road),
        Err(FileError::Model(ModelError::RoadToRoad {
            element: "k".into()
        }))
    );
    let mut big = String::from("name = \"big\"\n");
    for i in 0..=ride_model::MAX_DOFS {
        big += &format!("[[dof]]\nname = \"d{i}\"\nmass_kg = 1.0\n");
    }
    assert!(matches!(
        from_toml_str(&big),
        Err(FileError::Model(ModelError::TooManyDofs {
            found: 257,
            max: 256
        }))
    ));
    let huge = " ".repeat(ride_model::file::MAX_FILE_BYTES + 1);
    assert!(matches!(
        from_toml_str(&huge),
        Err(FileError::TooLarge { .. })
    ));
}

#[test]
fn suggestions_are_close_or_absent() {
    use ride_model::file::{edit_distance, suggest, DOF_KEYS, SPRING_KEYS};
    assert_eq!(edit_distance("mass_kg", "mass_kg"), 0);
    assert_eq!(edit_distance("mas_kg", "mass_kg"), 1);
    assert_eq!(edit_distance("masskg", "mass_kg"), 1);
    assert_eq!(edit_distance("amss_kg", "mass_kg"), 1, "transposition");
    assert_eq!(edit_distance("", "abc"), 3);
    assert_eq!(suggest("MASS_KG", DOF_KEYS), Some("mass_kg"));
    assert_eq!(suggest("stiffness", SPRING_KEYS), Some("stiffness_n_m"));
    assert_eq!(suggest("k", SPRING_KEYS), None);
    assert_eq!(suggest("temperature", SPRING_KEYS), None);
}

#[test]
fn values_beyond_the_physical_range_are_refused_and_the_model_kept() {
    let mut m = presets::quarter_car();
    let before = m.clone();
    for (name, value) in [
        ("m_s", 1e-7),
        ("m_s", 1e8),
        ("k_s", 1e13),
        ("c_s", 1e11),
        ("m_s", 1e-308),
    ] {
        match m.set(name, value) {
            Err(e @ ModelError::OutOfRange { .. }) => {
                assert!(
                    e.to_string().starts_with(&format!("parameter {name} = ")),
                    "{e}"
                )
            }
            other => panic!("{name} = {value}: {other:?}"),
        }
        assert_eq!(m, before);
    }
    // The ends of the ranges are allowed.
    for (name, value) in [("m_s", 1e-6), ("m_u", 1e7), ("k_s", 1e12), ("c_s", 1e10)] {
        m.set(name, value).unwrap();
    }
    assert_eq!(ride_model::ParameterKind::Mass.range(), (1e-6, 1e7));
}
