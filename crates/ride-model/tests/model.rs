//! Model assembly, presets, files and validation.
use ride_model::file::{from_toml_str, FileError};
use ride_model::{presets, ModelError};

fn data(name: &str) -> String {
    let path = format!("{}/../../data/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn paper_preset_equals_paper_file() {
    let file = from_toml_str(&data("paper-8dof.toml")).unwrap();
    assert_eq!(file, presets::paper_8dof());
}

#[test]
fn quarter_car_preset_equals_file() {
    let file = from_toml_str(&data("quarter-car.toml")).unwrap();
    assert_eq!(file, presets::quarter_car());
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
        Err(FileError::Syntax(msg)) => assert!(msg.contains("mas_kg"), "{msg}"),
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
