//! Issue 13 point 3: the seated body's driving-point functions against their oracles: the static
//! mass at 0 Hz, `ride frf`'s STHT, the rigid-seat preset, the impedance's definition and a
//! one-mass body whose peak is known in closed form.
use ride_analysis::biodynamics::{self, BiodynamicsConfig, DrivingPoint, PEAK_TOLERANCE_HZ};
use ride_analysis::frf::{Frf, FrfConfig, GridSpec, Spacing};
use ride_model::{file::from_toml_str, presets};

fn grid(fmin: f64, fmax: f64, points: usize) -> GridSpec {
    GridSpec::Range {
        fmin_hz: fmin,
        fmax_hz: fmax,
        points,
        spacing: Spacing::Log,
    }
}

#[test]
fn apparent_mass_at_zero_frequency_is_the_body_mass() {
    let m = presets::paper_8dof();
    let mut dp = DrivingPoint::new(&m).unwrap();
    let want = 5.31 + 28.49 + 8.62 + 12.78;
    assert!((dp.body().static_mass_kg() - want).abs() < 1e-12);
    let (mass, stht) = dp.at(1e-6).unwrap();
    assert!((mass.norm() / want - 1.0).abs() < 1e-9, "{mass}");
    assert!((stht.norm() - 1.0).abs() < 1e-9);
    let r = biodynamics::run(&m, &BiodynamicsConfig::default()).unwrap();
    assert_eq!(r.body_dofs, ["h", "ut", "lt", "tp"]);
    assert_eq!(r.driven_by, "st");
    assert_eq!(r.points.len(), 400);
    for p in &r.points {
        let w = 2.0 * std::f64::consts::PI * p.frequency_hz;
        assert!((p.impedance_mag_n_s_m / (w * p.apparent_mass_mag_kg) - 1.0).abs() < 1e-12);
        let dphase = p.impedance_phase_deg - p.apparent_mass_phase_deg;
        assert!(((dphase - 90.0 + 180.0).rem_euclid(360.0) - 180.0).abs() < 1e-9);
        assert!((p.normalised_apparent_mass - p.apparent_mass_mag_kg / want).abs() < 1e-12);
    }
}

#[test]
fn stht_equals_frfs_stht_mag_and_the_rigid_seat_preset() {
    let m = presets::paper_8dof();
    let g = grid(0.2, 40.0, 101);
    let b = biodynamics::run(&m, &BiodynamicsConfig { grid: g.clone() }).unwrap();
    let frf = Frf::new(
        &m,
        &FrfConfig {
            grid: g.clone(),
            ..FrfConfig::default()
        },
    )
    .unwrap();
    let header = frf.header();
    let col = header.iter().position(|h| h == "stht_mag").unwrap();
    let mut rows = Vec::new();
    frf.for_each_row(|row: &[f64]| -> Result<(), ride_analysis::AnalysisError> {
        rows.push(row[col]);
        Ok(())
    })
    .unwrap();
    for (p, f) in b.points.iter().zip(&rows) {
        assert!(
            (p.stht_mag / f - 1.0).abs() < 1e-12,
            "{} vs {f}",
            p.stht_mag
        );
    }
    // driver-rigid-seat is the same body on its base.
    let rigid = biodynamics::run(
        &presets::driver_rigid_seat(),
        &BiodynamicsConfig { grid: g },
    )
    .unwrap();
    assert_eq!(rigid.driven_by, "road");
    for (a, r) in b.points.iter().zip(&rigid.points) {
        assert!((a.apparent_mass_mag_kg / r.apparent_mass_mag_kg - 1.0).abs() < 1e-12);
        assert!((a.stht_mag / r.stht_mag - 1.0).abs() < 1e-12);
    }
    assert!(
        (b.apparent_mass_peak.frequency_hz - rigid.apparent_mass_peak.frequency_hz).abs() < 2e-6
    );
}

#[test]
fn peaks_are_located_on_the_analytic_response() {
    // One mass on a spring and a damper over the seat: M/m = (k + jωc)/(k − mω² + jωc), whose
    // modulus peaks at ω² = (k/m)(√(1 + 8ζ²) − 1)/(4ζ²).
    let (mass, k, c): (f64, f64, f64) = (60.0, 60000.0, 1200.0);
    let model = from_toml_str(&format!(
        "name = \"body\"\n[[dof]]\nname = \"h\"\nmass_kg = {mass:?}\n\
         [[spring]]\nname = \"k\"\nbetween = [\"h\", \"road\"]\nstiffness_n_m = {k:?}\n\
         [[damper]]\nname = \"c\"\nbetween = [\"h\", \"road\"]\ndamping_n_s_m = {c:?}\n\
         [roles]\nhead = \"h\"\n"
    ))
    .unwrap();
    let zeta: f64 = c / (2.0 * (k * mass).sqrt());
    let w2 = k / mass * ((1.0 + 8.0 * zeta * zeta).sqrt() - 1.0) / (4.0 * zeta * zeta);
    let f_peak = w2.sqrt() / (2.0 * std::f64::consts::PI);
    let r = biodynamics::run(
        &model,
        &BiodynamicsConfig {
            grid: grid(0.5, 20.0, 37),
        },
    )
    .unwrap();
    assert!(
        (r.apparent_mass_peak.frequency_hz - f_peak).abs() <= PEAK_TOLERANCE_HZ,
        "{} vs {f_peak}",
        r.apparent_mass_peak.frequency_hz
    );
    assert!((r.stht_peak.frequency_hz - f_peak).abs() <= PEAK_TOLERANCE_HZ);
    let w = 2.0 * std::f64::consts::PI * f_peak;
    let exact =
        mass * ((k * k + (c * w).powi(2)) / ((k - mass * w * w).powi(2) + (c * w).powi(2))).sqrt();
    assert!((r.apparent_mass_peak.magnitude_kg / exact - 1.0).abs() < 1e-12);
    // The 8-DOF chain: the peak beats a fine grid around it and is a local maximum.
    let m = presets::paper_8dof();
    let r = biodynamics::run(&m, &BiodynamicsConfig::default()).unwrap();
    let fine = biodynamics::run(
        &m,
        &BiodynamicsConfig {
            grid: grid(4.0, 5.0, 20001),
        },
    )
    .unwrap();
    let best = fine
        .points
        .iter()
        .map(|p| p.apparent_mass_mag_kg)
        .fold(0.0, f64::max);
    assert!(r.apparent_mass_peak.magnitude_kg >= best * (1.0 - 1e-12));
    let mut dp = DrivingPoint::new(&m).unwrap();
    let f0 = r.apparent_mass_peak.frequency_hz;
    for df in [-1e-4, 1e-4] {
        assert!(dp.at(f0 + df).unwrap().0.norm() <= r.apparent_mass_peak.magnitude_kg);
    }
}

#[test]
fn models_without_a_body_are_refused() {
    for preset in ["quarter-car", "seat-quarter-car"] {
        let e = biodynamics::run(
            &presets::by_name(preset).unwrap(),
            &BiodynamicsConfig::default(),
        )
        .unwrap_err();
        assert!(e.is_input(), "{e}");
        assert_eq!(e.field(), Some("model_spec"));
    }
}

#[test]
fn the_design_triangle_trades_comfort_against_working_space_and_road_holding() {
    use ride_analysis::triangle::{design_triangle, TriangleConfig, VALUES};
    let m = presets::paper_8dof();
    let t = design_triangle(&m, &TriangleConfig::default()).unwrap();
    assert_eq!(t.tables.len(), 4);
    // The nominal point is the middle value of every default sweep, and equals ride spectral's.
    for table in &t.tables {
        assert_eq!(table.points.len(), VALUES);
        let mid = table.points[VALUES / 2];
        assert!((mid.value / table.nominal - 1.0).abs() < 1e-15);
        assert!((mid.working_space_rms_m / t.nominal.working_space_rms_m - 1.0).abs() < 1e-12);
    }
    let spectral = ride_analysis::spectral::run(
        &m,
        &ride_analysis::spectral::SpectralConfig {
            weighting: Some(ride_iso::WeightingCurve::Wk),
            responses: vec!["suspension_travel".into(), "tire_force".into()],
            ..Default::default()
        },
    )
    .unwrap();
    let r = spectral.responses.unwrap();
    assert!((r.0[0].1.rms / t.nominal.working_space_rms_m - 1.0).abs() < 1e-12);
    assert!((r.0[1].1.rms / t.nominal.tire_load_rms_n - 1.0).abs() < 1e-12);
    assert!(
        (spectral.rms_acceleration_m_s2.get("st").unwrap() / t.nominal.seat_wk_rms_m_s2 - 1.0)
            .abs()
            < 1e-12
    );
    // The triangle: a softer suspension damper lets the body travel more.
    let c_s = &t.tables[1];
    assert_eq!(c_s.parameter, "c_s");
    assert!(c_s.points[0].working_space_rms_m > c_s.points[VALUES - 1].working_space_rms_m);
    assert!(
        t.driver.apparent_mass_peak.frequency_hz > 3.0
            && t.driver.apparent_mass_peak.frequency_hz < 6.0
    );
    assert!(c_s.svg(&t.nominal).contains("<svg"));
}
