//! ride-freq against independent oracles: closed forms, a second method inside ride, and
//! high-precision reference data made by mpmath/numpy (tests/data/make_reference.py).
//!
//! Tolerances: FRFs 1e-9 relative (the contract; observed ≈ 1e-13), band RMS by quadrature
//! 1e-6 relative of the exact band integral (observed ≈ 1e-12), closed forms 1e-10.
mod common;

use common::{assert_rel, crel, reference};
use num_complex::Complex64 as C64;
use ride_freq::spectral::spectral;
use ride_freq::{
    exact, Band, DirectSolver, FrequencyGrid, FrequencyResponse, Method, ModalForm, SpectralOptions,
};
use ride_iso::RoadPsd;
use ride_model::{file::from_toml_str, presets, Model};
use std::f64::consts::PI;

const FRF_TOL: f64 = 1e-9;

fn sdof(m: f64, c: f64, k: f64) -> Model {
    from_toml_str(&format!(
        "name = \"sdof\"\n[[dof]]\nname = \"x\"\nmass_kg = {m:?}\n\
         [[spring]]\nname = \"k\"\nbetween = [\"x\", \"road\"]\nstiffness_n_m = {k:?}\n\
         [[damper]]\nname = \"c\"\nbetween = [\"road\", \"x\"]\ndamping_n_s_m = {c:?}\n"
    ))
    .unwrap()
}

fn quarter_car() -> Model {
    let text = std::fs::read_to_string(format!(
        "{}/../../data/quarter-car.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    from_toml_str(&text).unwrap()
}

fn both_methods(model: &Model, grid: &FrequencyGrid) -> [FrequencyResponse; 2] {
    [
        FrequencyResponse::compute(model, grid, Method::Direct).unwrap(),
        FrequencyResponse::compute(model, grid, Method::Modal).unwrap(),
    ]
}

#[test]
fn sdof_base_excitation_transmissibility_closed_form() {
    // |X/Y| = sqrt((k² + (cω)²) / ((k − mω²)² + (cω)²)), phase = atan2(cω, k) − atan2(cω, k − mω²).
    let (m, c, k) = (80.0, 1500.0, 60000.0);
    let model = sdof(m, c, k);
    let grid = FrequencyGrid::log(0.05, 200.0, 301);
    for resp in both_methods(&model, &grid) {
        for (i, f) in grid.0.iter().enumerate() {
            let w = 2.0 * PI * f;
            let want = C64::new(k, c * w) / C64::new(k - m * w * w, c * w);
            let got = resp.at(i, 0);
            assert!(crel(got, want) <= FRF_TOL, "{f} Hz: {got} vs {want}");
        }
    }
}

#[test]
fn quarter_car_transmissibility_closed_form() {
    // Z = [[m_s s² + c s + k, −(c s + k)], [−(c s + k), m_u s² + c s + k + k_u]], F = [0, k_u].
    let (ms, mu, ks, cs, ku) = (270.0, 27.0, 20000.0, 2000.0, 160000.0);
    let model = quarter_car();
    let grid = FrequencyGrid::log(0.05, 200.0, 301);
    for resp in both_methods(&model, &grid) {
        for (i, f) in grid.0.iter().enumerate() {
            let s = C64::new(0.0, 2.0 * PI * f);
            let link = cs * s + ks;
            let a = ms * s * s + link;
            let d = mu * s * s + link + ku;
            let det = a * d - link * link;
            let hs = link * ku / det;
            let hu = a * ku / det;
            assert!(crel(resp.at(i, 0), hs) <= FRF_TOL, "s at {f} Hz");
            assert!(crel(resp.at(i, 1), hu) <= FRF_TOL, "u at {f} Hz");
        }
    }
}

#[test]
fn static_transmissibility_is_one_for_every_dof() {
    let mut stiff = presets::paper_8dof();
    stiff.set("k_h", 1e9).unwrap();
    stiff.set("m_st", 1e-3).unwrap();
    let mut road_damped = presets::paper_8dof();
    road_damped.set("c_u", 300.0).unwrap();
    for model in [
        presets::paper_8dof(),
        quarter_car(),
        sdof(1.0, 0.1, 10.0),
        stiff,
        road_damped,
    ] {
        let grid = FrequencyGrid(vec![0.0]);
        // The direct solve is exact to rounding; the modal sum meets the FRF contract (1e-9) even
        // for a stiffness ratio of 1e9 (observed 3e-11 there, 1e-15 for the paper's values).
        for (resp, tol) in both_methods(&model, &grid).iter().zip([1e-12, FRF_TOL]) {
            for d in 0..model.len() {
                let h = resp.at(0, d);
                assert!(
                    (h - C64::new(1.0, 0.0)).norm() < tol,
                    "{} dof {d}: H(0) = {h}",
                    model.name()
                );
            }
        }
    }
}

#[test]
fn paper_frf_matches_mpmath_reference() {
    let (header, rows) = reference("paper8_frf.csv");
    assert_eq!(header.len(), 17);
    let model = presets::paper_8dof();
    let grid = FrequencyGrid(rows.iter().map(|r| r[0]).collect());
    let mut worst = [0.0f64; 2];
    for (mi, resp) in both_methods(&model, &grid).iter().enumerate() {
        for (i, row) in rows.iter().enumerate() {
            for d in 0..8 {
                let want = C64::new(row[1 + 2 * d], row[2 + 2 * d]);
                let r = crel(resp.at(i, d), want);
                worst[mi] = worst[mi].max(r);
                assert!(
                    r <= FRF_TOL,
                    "method {mi} dof {} at {} Hz: {} vs {want}",
                    header[1 + 2 * d],
                    row[0],
                    resp.at(i, d)
                );
            }
        }
    }
    // The chain recursion is componentwise accurate: hold it to much more than the contract.
    assert!(worst[0] < 1e-12, "direct worst {:e}", worst[0]);
}

#[test]
fn direct_and_modal_agree_over_five_decades() {
    for model in [presets::paper_8dof(), quarter_car()] {
        let grid = FrequencyGrid::log(0.01, 1000.0, 2001);
        let [d, m] = both_methods(&model, &grid);
        for i in 0..grid.0.len() {
            for k in 0..model.len() {
                let r = crel(m.at(i, k), d.at(i, k));
                assert!(
                    r <= FRF_TOL,
                    "{} dof {k} at {} Hz: {r:e}",
                    model.name(),
                    grid.0[i]
                );
            }
        }
    }
}

#[test]
fn chain_recursion_agrees_with_dense_lu() {
    let mut model = presets::paper_8dof();
    model.set("c_u", 120.0).unwrap();
    let mats = model.assemble();
    let chain = DirectSolver::new(&mats);
    let dense = DirectSolver::dense(&mats);
    assert!(chain.is_chain() && !dense.is_chain());
    for f in FrequencyGrid::log(0.01, 1000.0, 401).0 {
        let w = 2.0 * PI * f;
        let (a, b) = (chain.solve(w).unwrap(), dense.solve(w).unwrap());
        for d in 0..8 {
            assert!(
                crel(a[d], b[d]) < 1e-10,
                "dof {d} at {f} Hz: {} vs {}",
                a[d],
                b[d]
            );
        }
    }
}

#[test]
fn general_network_uses_dense_lu_and_agrees_with_modal() {
    // A seat belt: a spring and damper from the upper torso straight to the seat frame, so K and C
    // are no longer tridiagonal.
    let text = std::fs::read_to_string(format!(
        "{}/../../data/paper-8dof.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
        + "\n[[spring]]\nname = \"k_belt\"\nbetween = [\"ut\", \"cf\"]\nstiffness_n_m = 5000.0\n\
           [[damper]]\nname = \"c_belt\"\nbetween = [\"ut\", \"cf\"]\ndamping_n_s_m = 150.0\n";
    let model = from_toml_str(&text).unwrap();
    assert!(!DirectSolver::new(&model.assemble()).is_chain());
    let grid = FrequencyGrid::log(0.05, 300.0, 801);
    let [d, m] = both_methods(&model, &grid);
    for i in 0..grid.0.len() {
        for k in 0..model.len() {
            assert!(
                crel(m.at(i, k), d.at(i, k)) <= FRF_TOL,
                "dof {k} at {} Hz",
                grid.0[i]
            );
        }
    }
}

#[test]
fn residues_reconstruct_the_response_and_the_plain_sum_agrees_at_low_frequency() {
    // Reconstruction: the plain pole–residue sum (no deflation) equals the direct solve where no
    // cancellation occurs, and the residues of a real system come in conjugate pairs.
    let model = presets::paper_8dof();
    let modal = ModalForm::new(&model).unwrap();
    let solver = DirectSolver::new(&model.assemble());
    for f in [0.0, 0.3, 1.1, 2.4, 7.0, 12.0] {
        let w = 2.0 * PI * f;
        let plain = modal.evaluate_plain(w);
        let direct = solver.solve(w).unwrap();
        for d in 0..8 {
            assert!(crel(plain[d], direct[d]) < 1e-10, "dof {d} at {f} Hz");
        }
    }
    let poles = modal.poles();
    for (k, p) in poles.iter().enumerate() {
        let j = (0..poles.len())
            .min_by(|&a, &b| {
                (poles[a] - p.conj())
                    .norm()
                    .total_cmp(&(poles[b] - p.conj()).norm())
            })
            .unwrap();
        for d in 0..8 {
            let (a, b) = (modal.residue(d, k), modal.residue(d, j).conj());
            assert!(
                (a - b).norm() <= 1e-9 * a.norm().max(1e-300),
                "pole {k} dof {d}"
            );
        }
    }
}

#[test]
fn modes_match_mpmath_eigenvalues() {
    let (_, rows) = reference("paper8_modes.csv");
    let model = presets::paper_8dof();
    let modes = ModalForm::new(&model).unwrap().modes(&model).unwrap();
    let mut pairs: Vec<&Vec<f64>> = rows.iter().filter(|r| r[1] > 0.0).collect();
    pairs.sort_by(|a, b| a[2].total_cmp(&b[2]));
    assert_eq!(modes.oscillatory.len(), pairs.len());
    for (m, r) in modes.oscillatory.iter().zip(pairs) {
        assert_rel("Re λ", m.eigenvalue.re, r[0], 1e-10);
        assert_rel("Im λ", m.eigenvalue.im, r[1], 1e-10);
        assert_rel("f_n", m.frequency_hz, r[2], 1e-10);
        assert_rel("zeta", m.damping_ratio, r[3], 1e-10);
        // Shapes are normalised: largest entry exactly 1.
        let big = m.shape.iter().map(|c| c.norm()).fold(0.0, f64::max);
        assert!((big - 1.0).abs() < 1e-12);
    }
    let mut real: Vec<f64> = rows.iter().filter(|r| r[1] == 0.0).map(|r| r[0]).collect();
    real.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    assert_eq!(modes.real_poles_per_s.len(), real.len());
    for (a, b) in modes.real_poles_per_s.iter().zip(real) {
        assert_rel("real pole", *a, b, 1e-10);
    }
    let (_, und) = reference("paper8_undamped.csv");
    assert_eq!(modes.undamped_hz.len(), und.len());
    for (a, b) in modes.undamped_hz.iter().zip(und) {
        assert_rel("undamped", *a, b[0], 1e-10);
    }
}

#[test]
fn mode_shapes_are_null_vectors_of_the_dynamic_stiffness() {
    // Reconstruction check: (M λ² + C λ + K) φ = 0 to rounding, relative to the terms' size.
    let model = presets::paper_8dof();
    let mats = model.assemble();
    let modes = ModalForm::new(&model).unwrap().modes(&model).unwrap();
    for m in &modes.oscillatory {
        let l = m.eigenvalue;
        for i in 0..8 {
            let mut acc = l * l * mats.mass[i] * m.shape[i];
            let mut scale = (l * l * mats.mass[i] * m.shape[i]).norm();
            for j in 0..8 {
                let t = (l * mats.damping[(i, j)] + mats.stiffness[(i, j)]) * m.shape[j];
                acc += t;
                scale += t.norm();
            }
            assert!(
                acc.norm() <= 1e-12 * scale,
                "mode {} Hz row {i}",
                m.frequency_hz
            );
        }
    }
}

#[test]
fn band_rms_matches_mpmath_reference_by_quadrature_and_closed_form() {
    let (_, rows) = reference("paper8_band_rms.csv");
    let model = presets::paper_8dof();
    let modal = ModalForm::new(&model).unwrap();
    for row in &rows {
        let road = RoadPsd::from_gd0(row[0], row[1])
            .unwrap()
            .at_speed(row[2])
            .unwrap();
        let band = Band::Hz {
            f1_hz: row[3],
            f2_hz: row[4],
        };
        let q = spectral(
            &model,
            &road,
            &SpectralOptions {
                band,
                rel_tol: 1e-6,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(q.converged);
        for d in 0..8 {
            assert_rel(
                &format!("quadrature dof {d} case {row:?}"),
                q.rms_m_s2[d],
                row[5 + d],
                1e-6,
            );
            // The reported estimate is an upper bound of the true error here.
            assert!(
                ((q.rms_m_s2[d] - row[5 + d]) / row[5 + d]).abs() <= q.rms_rel_error[d].max(1e-13)
            );
        }
        if row[1] == 2.0 {
            let ms =
                exact::mean_square_white_velocity(&modal, &road, band, &model.dof_names()).unwrap();
            for d in 0..8 {
                assert_rel(
                    &format!("closed form dof {d}"),
                    ms[d].sqrt(),
                    row[5 + d],
                    1e-10,
                );
            }
        }
    }
}

#[test]
fn full_band_closed_form_matches_mpmath_reference() {
    let (_, rows) = reference("paper8_fullband_rms.csv");
    let model = presets::paper_8dof();
    for row in &rows {
        let road = RoadPsd::from_gd0(row[0], row[1])
            .unwrap()
            .at_speed(row[2])
            .unwrap();
        let r = spectral(
            &model,
            &road,
            &SpectralOptions {
                band: Band::Full,
                ..Default::default()
            },
        )
        .unwrap();
        for d in 0..8 {
            assert_rel(
                &format!("full band dof {d}"),
                r.rms_m_s2[d],
                row[3 + d],
                1e-10,
            );
        }
        assert_rel("seat", r.seat.unwrap(), row[3 + 4] / row[3 + 5], 1e-10);
        assert_rel("stht", r.stht.unwrap(), row[3] / row[3 + 4], 1e-10);
    }
}

/// ∫_{ω1}^{ω2} |jω H(jω)|² dω for the SDOF base-excitation model, by hand: |jωH|² =
/// ω²(k² + c²ω²)/((k − mω²)² + c²ω²) = c²/m² + (Aω² + B)/(m²ω⁴ + pω² + k²), the quartic splits into
/// (ω² + αω + β)(ω² − αω + β)·m², and each quadratic integrates to a log and an arctangent.
fn sdof_velocity_integral(m: f64, c: f64, k: f64, w1: f64, w2: f64) -> f64 {
    let p = c * c - 2.0 * k * m;
    let r = c * c / (m * m);
    let a = k * k - r * p; // coefficient of ω² in the remainder
    let b = -r * k * k; // constant of the remainder
    let beta = k / m;
    let alpha = ((4.0 * k * m - c * c) / (m * m)).sqrt(); // underdamped
                                                          // (Aω² + B)/m² / ((ω²+αω+β)(ω²−αω+β)) = (Eω + F)/(ω²+αω+β) + (−Eω + F)/(ω²−αω+β)
    let f = b / (m * m) / (2.0 * beta);
    let e = (2.0 * f - a / (m * m)) / (2.0 * alpha);
    let q = (4.0 * beta - alpha * alpha).sqrt();
    let anti = |w: f64| {
        r * w
            + (e / 2.0) * ((w * w + alpha * w + beta) / (w * w - alpha * w + beta)).ln()
            + (f - e * alpha / 2.0) * (2.0 / q) * ((2.0 * w + alpha) / q).atan()
            + (f - e * alpha / 2.0) * (2.0 / q) * ((2.0 * w - alpha) / q).atan()
    };
    anti(w2) - anti(w1)
}

#[test]
fn sdof_band_rms_equals_hand_closed_form() {
    let (m, c, k) = (80.0, 1500.0, 60000.0);
    let model = sdof(m, c, k);
    let modal = ModalForm::new(&model).unwrap();
    let road = RoadPsd::from_gd0(256e-6, 2.0)
        .unwrap()
        .at_speed(15.0)
        .unwrap();
    let level = road.white_velocity_level().unwrap();
    for (f1, f2) in [(0.5, 80.0), (0.1, 10.0), (2.0, 3.0), (0.01, 1000.0)] {
        let want = (level / (2.0 * PI)
            * sdof_velocity_integral(m, c, k, 2.0 * PI * f1, 2.0 * PI * f2))
        .sqrt();
        let band = Band::Hz {
            f1_hz: f1,
            f2_hz: f2,
        };
        let q = spectral(
            &model,
            &road,
            &SpectralOptions {
                band,
                rel_tol: 1e-6,
                ..Default::default()
            },
        )
        .unwrap();
        assert_rel(
            &format!("quadrature {f1}-{f2} Hz"),
            q.rms_m_s2[0],
            want,
            1e-6,
        );
        let ms = exact::mean_square_white_velocity(&modal, &road, band, &["x"]).unwrap();
        assert_rel(
            &format!("closed form {f1}-{f2} Hz"),
            ms[0].sqrt(),
            want,
            1e-10,
        );
    }
}

#[test]
fn parseval_the_psd_integrates_to_the_mean_square() {
    // Independent of the adaptive rule: a composite Simpson rule on a fine log grid of the PSD.
    let model = presets::paper_8dof();
    let road = RoadPsd::from_gd0(1e-4, 2.5)
        .unwrap()
        .at_speed(20.0)
        .unwrap();
    let mut plan = ride_freq::SpectralPlan::new(&model).unwrap();
    let r = plan
        .evaluate(
            &road,
            &SpectralOptions {
                band: Band::Hz {
                    f1_hz: 1.0,
                    f2_hz: 30.0,
                },
                ..Default::default()
            },
        )
        .unwrap();
    let n = 20000;
    let (u1, u2) = (1f64.ln(), 30f64.ln());
    let h = (u2 - u1) / n as f64;
    let mut acc = [0.0; 8];
    let mut psd = vec![0.0; 8];
    for i in 0..=n {
        let u = u1 + h * i as f64;
        let wgt = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        plan.acceleration_psd(&road, u.exp(), &mut psd);
        for d in 0..8 {
            acc[d] += wgt * psd[d] * u.exp() * h / 3.0;
        }
    }
    for d in 0..8 {
        assert_rel(&format!("dof {d}"), r.rms_m_s2[d], acc[d].sqrt(), 1e-8);
    }
}

#[test]
fn unstable_or_undamped_models_are_refused_for_spectra() {
    // An undamped SDOF: poles on the imaginary axis, the spectral RMS is infinite.
    let model = sdof(10.0, 0.0, 1000.0);
    let road = RoadPsd::from_gd0(1e-4, 2.0)
        .unwrap()
        .at_speed(10.0)
        .unwrap();
    let err = spectral(&model, &road, &SpectralOptions::default()).unwrap_err();
    assert!(
        matches!(err, ride_freq::FreqError::Unstable { .. }),
        "{err}"
    );
    // The direct FRF at the undamped resonance is singular, and reported as such.
    let f0 = (1000.0f64 / 10.0).sqrt() / (2.0 * PI);
    let r = FrequencyResponse::compute(&model, &FrequencyGrid(vec![f0]), Method::Direct);
    assert!(r.is_err() || r.unwrap().at(0, 0).norm() > 1e12);
}

#[test]
fn batched_kernels_equal_the_one_at_a_time_kernels() {
    // Same arithmetic in structure-of-arrays lanes: the chain recursion is bit-identical; the modal
    // batch differs from the scalar sum only in how 1/(jω − λ) is rounded. Odd lengths exercise the
    // padded short batches.
    let model = presets::paper_8dof();
    let solver = DirectSolver::new(&model.assemble());
    let modal = ModalForm::new(&model).unwrap();
    for count in [1, 7, 15, 16, 37] {
        let omegas: Vec<f64> = FrequencyGrid::log(0.05, 500.0, count.max(2))
            .0
            .iter()
            .take(count)
            .map(|f| 2.0 * PI * f)
            .collect();
        let mut batch = vec![C64::new(0.0, 0.0); count * 8];
        let mut scratch = solver.scratch();
        assert!(solver.solve_batch(&omegas, &mut batch, &mut scratch));
        let mut mbatch = vec![C64::new(0.0, 0.0); count * 8];
        modal.evaluate_batch(&omegas, &mut mbatch, &mut modal.scratch());
        for (i, &w) in omegas.iter().enumerate() {
            let one = solver.solve(w).unwrap();
            let m1 = modal.evaluate(w);
            for d in 0..8 {
                assert_eq!(
                    batch[i * 8 + d],
                    one[d],
                    "chain, {count} points, #{i} dof {d}"
                );
                assert!(
                    crel(mbatch[i * 8 + d], m1[d]) < 1e-14,
                    "modal, {count} points, #{i} dof {d}"
                );
            }
        }
    }
}

#[test]
fn weighted_band_rms_equals_simpson_on_the_weighted_psd() {
    // Independent of the adaptive rule and its breakpoints: composite Simpson in ln f of
    // |W(j2πf)|²·PSD(f), for Wk and Wd on a w = 2 and a w = 2.5 road.
    let model = presets::paper_8dof();
    let mut plan = ride_freq::SpectralPlan::new(&model).unwrap();
    for (curve, w) in [
        (ride_iso::WeightingCurve::Wk, 2.0),
        (ride_iso::WeightingCurve::Wd, 2.5),
    ] {
        let weighting = ride_iso::Weighting::new(curve);
        let road = RoadPsd::from_gd0(1e-3, w).unwrap().at_speed(25.0).unwrap();
        let band = Band::Hz {
            f1_hz: 0.5,
            f2_hz: 80.0,
        };
        let r = plan
            .evaluate(
                &road,
                &SpectralOptions {
                    band,
                    weighting: Some(curve),
                    ..Default::default()
                },
            )
            .unwrap();
        let n = 40000;
        let (u1, u2) = (0.5f64.ln(), 80f64.ln());
        let h = (u2 - u1) / n as f64;
        let mut acc = [0.0; 8];
        let mut psd = vec![0.0; 8];
        for i in 0..=n {
            let f = (u1 + h * i as f64).exp();
            let wgt = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            plan.acceleration_psd(&road, f, &mut psd);
            for d in 0..8 {
                acc[d] += wgt * psd[d] * weighting.magnitude_squared(f) * f * h / 3.0;
            }
        }
        for d in 0..8 {
            assert_rel(
                &format!("{curve} dof {d}"),
                r.rms_m_s2[d],
                acc[d].sqrt(),
                1e-8,
            );
        }
        // Weighting lowers every RMS here (|W| ≤ 1.06 and < 1 over most of the band).
        let plain = plan
            .evaluate(
                &road,
                &SpectralOptions {
                    band,
                    ..Default::default()
                },
            )
            .unwrap();
        assert!((0..8).all(|d| r.rms_m_s2[d] < plain.rms_m_s2[d]));
    }
}
