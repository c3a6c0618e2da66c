//! Issue 8, numerical edge cases: stiffness ratios of 1e8 (a very stiff and a very light part in
//! one model) keep the matrix exponential and the FRF accurate, checked against closed forms that
//! share no code with ride; an undamped model is refused by the modal route and by spectra.
use num_complex::Complex64 as C64;
use ride_freq::{FrequencyGrid, FrequencyResponse, Method, SpectralOptions, SpectralPlan};
use ride_model::{file::from_toml_str, Model};
use std::f64::consts::PI;

/// Two DOFs each on its own road spring and damper: `a` very stiff (k = 1e9 N/m, m = 1 kg,
/// ω = 3.2e4 rad/s), `b` very soft (k = 10 N/m): stiffness ratio 1e8.
fn decoupled() -> Model {
    from_toml_str(
        r#"
name = "stiff-and-soft"
[[dof]]
name = "a"
mass_kg = 1.0
[[dof]]
name = "b"
mass_kg = 1.0
[[spring]]
name = "k_a"
between = ["a", "road"]
stiffness_n_m = 1e9
[[spring]]
name = "k_b"
between = ["b", "road"]
stiffness_n_m = 10.0
[[damper]]
name = "c_a"
between = ["a", "road"]
damping_n_s_m = 3000.0
[[damper]]
name = "c_b"
between = ["b", "road"]
damping_n_s_m = 0.5
"#,
    )
    .unwrap()
}

/// e^{At} of the SDOF `ẍ + 2ζω ẋ + ω² x = 0` (state [x, ẋ]), underdamped, in closed form.
fn sdof_exp(w: f64, z: f64, t: f64) -> [[f64; 2]; 2] {
    let wd = w * (1.0 - z * z).sqrt();
    let (s, c, e) = ((wd * t).sin(), (wd * t).cos(), (-z * w * t).exp());
    let zw = z * w;
    [
        [e * (c + zw / wd * s), e * s / wd],
        [-e * w * w / wd * s, e * (c - zw / wd * s)],
    ]
}

#[test]
fn expm_of_a_1e8_stiffness_ratio_matches_the_closed_form_per_block() {
    let model = decoupled();
    let ss = model.state_space();
    // The road damper moves the state to q̇ − M⁻¹ b_c y, but A is still [[0, I], [−K/m, −C/m]].
    let params: [(f64, f64); 2] = [(1e9, 3000.0), (10.0, 0.5)];
    for h in [1.0 / 200.0, 1e-3, 1e-5] {
        let a = ride_model::Matrix::from_fn(4, 4, |i, j| ss.a[(i, j)] * h);
        let e = ride_time::expm(&a).unwrap();
        for (d, &(k, c)) in params.iter().enumerate() {
            let w = k.sqrt();
            let z = c / (2.0 * w);
            let want = sdof_exp(w, z, h);
            let idx = [d, 2 + d];
            // Compared in the balanced coordinates (x, ẋ/ω), where the block's entries are of one
            // size, e^{−ζωh}: relative to that size the error is a few ulps.
            let bal = [1.0, 1.0 / w];
            let size = (0..2)
                .flat_map(|r| (0..2).map(move |s| (r, s)))
                .map(|(r, s)| (want[r][s] * bal[r] / bal[s]).abs())
                .fold(0.0, f64::max);
            for r in 0..2 {
                for s in 0..2 {
                    let got = e[(idx[r], idx[s])] * bal[r] / bal[s];
                    let want = want[r][s] * bal[r] / bal[s];
                    assert!(
                        (got - want).abs() <= 1e-12 * size,
                        "h = {h}, dof {d}, ({r},{s}): {got} vs {want} (block size {size})"
                    );
                }
            }
            // The blocks stay decoupled.
            let other = [1 - d, 3 - d];
            for &i in &idx {
                for &j in &other {
                    assert_eq!(e[(i, j)], 0.0, "coupling ({i},{j})");
                }
            }
        }
    }
}

#[test]
fn frf_of_a_1e8_stiffness_ratio_matches_the_sdof_closed_form() {
    let model = decoupled();
    let grid = FrequencyGrid::log(1e-3, 1e5, 801);
    for method in [Method::Direct, Method::Modal] {
        let r = FrequencyResponse::compute(&model, &grid, method).unwrap();
        for (i, &f) in grid.0.iter().enumerate() {
            let w = 2.0 * PI * f;
            for (d, &(k, c)) in [(1e9f64, 3000.0f64), (10.0, 0.5)].iter().enumerate() {
                let want = C64::new(k, c * w) / C64::new(k - w * w, c * w);
                let got = r.at(i, d);
                let tol = if method == Method::Direct {
                    1e-12
                } else {
                    1e-9
                };
                assert!(
                    (got - want).norm() <= tol * want.norm(),
                    "{method:?} dof {d} at {f} Hz: {got} vs {want}"
                );
            }
        }
    }
}

/// A coupled 2-DOF: a 1 g mass on a very stiff mount (k1 = 1e9 N/m, 160 kHz) on a 100 kg body on a
/// soft spring (k2 = 10 N/m, 0.05 Hz): stiffness ratio 1e8, mass ratio 1e5; against Cramer's rule
/// on the 2×2 dynamic stiffness written out here.
#[test]
fn frf_of_a_light_mass_on_a_stiff_mount_matches_cramers_rule() {
    let (m1, m2, k1, k2, c1, c2) = (1e-3, 100.0, 1e9, 10.0, 20.0, 5.0);
    let model = from_toml_str(&format!(
        "name = \"sensor\"\n[[dof]]\nname = \"x1\"\nmass_kg = {m1:e}\n[[dof]]\nname = \"x2\"\nmass_kg = {m2:e}\n\
         [[spring]]\nname = \"k1\"\nbetween = [\"x1\", \"x2\"]\nstiffness_n_m = {k1:e}\n\
         [[spring]]\nname = \"k2\"\nbetween = [\"x2\", \"road\"]\nstiffness_n_m = {k2:e}\n\
         [[damper]]\nname = \"c1\"\nbetween = [\"x1\", \"x2\"]\ndamping_n_s_m = {c1:e}\n\
         [[damper]]\nname = \"c2\"\nbetween = [\"x2\", \"road\"]\ndamping_n_s_m = {c2:e}\n"
    ))
    .unwrap();
    assert_eq!(k1 / k2, 1e8);
    let grid = FrequencyGrid::log(1e-3, 1e6, 901);
    let direct = FrequencyResponse::compute(&model, &grid, Method::Direct).unwrap();
    let modal = FrequencyResponse::compute(&model, &grid, Method::Modal).unwrap();
    for (i, &f) in grid.0.iter().enumerate() {
        let w = 2.0 * PI * f;
        let z1 = C64::new(k1, c1 * w);
        let z2 = C64::new(k2, c2 * w);
        // [[z1 − m1ω², −z1], [−z1, z1 + z2 − m2ω²]] x = [0, z2] y
        let a11 = z1 - m1 * w * w;
        // det = a11 (z1 + z2 − m2ω²) − z1², expanded so that the z1² terms cancel exactly.
        let det = z1 * (z2 - m2 * w * w) - m1 * w * w * (z1 + z2 - m2 * w * w);
        let x1 = z1 * z2 / det;
        let x2 = a11 * z2 / det;
        for (d, want) in [x1, x2].into_iter().enumerate() {
            let got = direct.at(i, d);
            assert!(
                (got - want).norm() <= 1e-11 * want.norm(),
                "direct x{} at {f} Hz: {got} vs {want}",
                d + 1
            );
            let got = modal.at(i, d);
            assert!(
                (got - want).norm() <= 1e-8 * want.norm(),
                "modal x{} at {f} Hz: {got} vs {want}",
                d + 1
            );
        }
    }
}

#[test]
fn an_undamped_model_is_refused_by_the_modal_route_and_by_spectra() {
    let mut model = ride_model::presets::quarter_car();
    model.set("c_s", 0.0).unwrap();
    let grid = FrequencyGrid::log(0.1, 100.0, 50);
    // The direct solve is fine off the natural frequencies…
    let r = FrequencyResponse::compute(&model, &grid, Method::Direct).unwrap();
    assert!(r
        .values
        .iter()
        .all(|v| v.re.is_finite() && v.im.is_finite()));
    // …the pole-residue form and every spectral RMS are refused with the pole.
    let e = FrequencyResponse::compute(&model, &grid, Method::Modal).unwrap_err();
    assert!(matches!(e, ride_freq::FreqError::Unstable { .. }), "{e}");
    let road = ride_iso::RoadPsd::from_class(ride_iso::RoadClass::E, 2.0)
        .unwrap()
        .at_speed(20.0)
        .unwrap();
    let refused = SpectralPlan::new(&model)
        .and_then(|mut p| p.evaluate(&road, &SpectralOptions::default()).map(|_| ()));
    match refused {
        Err(e @ ride_freq::FreqError::Unstable { .. }) => {
            assert!(e.to_string().contains("undamped"), "{e}")
        }
        other => panic!("{other:?}"),
    }
}
