//! Issue 18 point 4: the time domain with several road inputs, against independent oracles (the
//! single-input discretisation, time shifts, the FFT of the synthesised tracks, the multi-input
//! spectral RMS).
use ride_analysis::crosscheck::{self, CrosscheckConfig};
use ride_analysis::road::{RoadConfig, RoadLevel};
use ride_analysis::simulate::contacts::ContactRoads;
use ride_analysis::tracks::TrackCoherence;
use ride_freq::Coherence;
use ride_iso::RoadClass;
use ride_model::{file, presets, Model};
use ride_time::{
    Amplitudes, ContactPlacement, Discretised, Excitation, Hold, InputsDiscretised, Passage,
    RandomRoad, RoadSpec, Trapezoid,
};

/// Two quarter cars that share nothing, the front one on `road@1.5`, the rear one on `road@-1.0`.
fn two_quarter_cars() -> Model {
    let mut t = String::from("name = \"two-quarter-cars\"\n");
    for (w, x) in [("f", "1.5"), ("r", "-1.0")] {
        t.push_str(&format!(
            "[[dof]]\nname = \"s_{w}\"\nmass_kg = 270.0\n[[dof]]\nname = \"u_{w}\"\nmass_kg = 27.0\n\
             [[spring]]\nname = \"k_s_{w}\"\nbetween = [\"s_{w}\", \"u_{w}\"]\nstiffness_n_m = 20000.0\n\
             [[damper]]\nname = \"c_s_{w}\"\nbetween = [\"s_{w}\", \"u_{w}\"]\ndamping_n_s_m = 2000.0\n\
             [[spring]]\nname = \"k_u_{w}\"\nbetween = [\"u_{w}\", \"road@{x}\"]\nstiffness_n_m = 160000.0\n\
             [[damper]]\nname = \"c_u_{w}\"\nbetween = [\"u_{w}\", \"road@{x}\"]\ndamping_n_s_m = 150.0\n"
        ));
    }
    file::from_toml_str(&t).expect("a valid model")
}

/// With one contact the several-input discretisation is the single-input one, bit for bit.
#[test]
fn one_input_discretises_as_the_single_input_path() {
    let model = presets::paper_8dof();
    for hold in [Hold::Foh, Hold::Zoh] {
        let one = Discretised::new(&model, 200.0, hold).unwrap();
        let many = InputsDiscretised::new(&model, 200.0, hold).unwrap();
        assert_eq!(one.phi(), many.phi());
        for i in 0..one.states() {
            assert_eq!(one.gamma0()[i], many.gamma0()[(i, 0)]);
            assert_eq!(one.gamma1()[i], many.gamma1()[(i, 0)]);
        }
        let ss = model.state_space();
        let ms = model.inputs_state_space();
        for i in 0..ss.dofs() {
            assert_eq!(ss.acc_d[i], ms.acc_d[(i, 0)]);
            assert_eq!(ss.acc_e[i], ms.acc_e[(i, 0)]);
        }
    }
}

/// A bump met by the front contact at the delay: the rear contact's road is the front's shifted
/// by exactly `(x_f − x_r)/v`, and two decoupled quarter cars respond with time-shifted copies.
#[test]
fn the_rear_contact_meets_the_bump_later_by_the_wheelbase_over_the_speed() {
    let model = two_quarter_cars();
    // 2.5 m at 25 m/s: 0.1 s, 20 samples at 200 Hz.
    let (v, fs, lag) = (25.0, 200.0, 20usize);
    let bump = Excitation::Trapezoid(
        Trapezoid::bump(0.5, 0.01, 0.1).unwrap(),
        Passage::new(v, 0.3).unwrap(),
    );
    let roads = ContactRoads::new(&model, &bump, v, &Coherence::Identical, None).unwrap();
    let [Excitation::Trapezoid(_, pf), Excitation::Trapezoid(_, pr)] = roads.excitations() else {
        panic!("two trapezoids")
    };
    assert_eq!(pf.delay_s(), 0.3);
    assert!((pr.delay_s() - pf.delay_s() - 2.5 / v).abs() <= 1e-12);
    for t in [0.3, 0.31234, 0.35, 0.3765, 0.4] {
        let front = bump_at(&roads.excitations()[0], t);
        let rear = bump_at(&roads.excitations()[1], t + 2.5 / v);
        assert!((front - rear).abs() <= 1e-12, "t {t}: {front} {rear}");
    }
    let plan = InputsDiscretised::new(&model, fs, Hold::Foh).unwrap();
    let n = 400;
    let mut acc: Vec<Vec<f64>> = Vec::new();
    plan.simulate(
        n,
        |k, y| roads.fill(k, fs, y),
        |s| acc.push(s.acceleration_m_s2.to_vec()),
    );
    let peak = acc.iter().map(|a| a[0].abs()).fold(0.0, f64::max);
    assert!(peak > 0.1, "the bump moves the front body: {peak}");
    for k in 0..n - lag {
        for d in 0..2 {
            let (front, rear) = (acc[k][d], acc[k + lag][d + 2]);
            assert!(
                (front - rear).abs() <= 1e-12 * peak,
                "k {k} dof {d}: {front} {rear}"
            );
        }
    }
    // Before the rear contact meets the bump, the rear car is at rest.
    for a in &acc[..(0.3 * fs) as usize + lag] {
        assert_eq!(a[2], 0.0);
    }
}

fn bump_at(e: &Excitation, t: f64) -> f64 {
    match e {
        Excitation::Trapezoid(s, p) => s.at(p.distance_m(t)),
        _ => unreachable!(),
    }
}

fn class_e() -> RoadConfig {
    RoadConfig {
        level: Some(RoadLevel::Class(RoadClass::E)),
        waviness: 2.0,
    }
}

fn road_spec() -> RoadSpec {
    RoadSpec {
        psd: class_e().require().unwrap(),
        speed_m_s: 20.0,
        band_hz: (0.5, 40.0),
        seed: 7,
        amplitudes: Amplitudes::Deterministic,
    }
}

/// The FFT bins of a record, `X_k = Σ_j y_j e^{−2πijk/N}` (plain DFT of the in-band bins).
fn bins(y: &[f64], ks: &[usize]) -> Vec<(f64, f64)> {
    let n = y.len() as f64;
    ks.iter()
        .map(|&k| {
            y.iter().enumerate().fold((0.0, 0.0), |(re, im), (j, v)| {
                // The angle reduced exactly (j·k mod N) before it is rounded.
                let a = -2.0 * std::f64::consts::PI * ((j * k) % y.len()) as f64 / n;
                (re + v * a.cos(), im + v * a.sin())
            })
        })
        .collect()
}

/// The two tracks synthesised together: per harmonic the right track has the left's amplitude
/// and their co-spectrum is `c·|X|²` (the cross-PSD `c·G` of the bin); `identical` gives the same
/// bits, `independent` zero co-power.
#[test]
fn two_tracks_reproduce_the_cross_spectrum_harmonic_by_harmonic() {
    let spec = road_spec();
    let (fs, n) = (100.0, 4000);
    let placements = [
        ContactPlacement {
            advance_s: 0.0,
            track: 0,
        },
        ContactPlacement {
            advance_s: 0.0,
            track: 1,
        },
    ];
    let table = |nc: f64| 0.5 + 0.4 * (3.0 * nc).sin();
    let check = |coherence: &dyn Fn(f64) -> f64| {
        let r = RandomRoad::synthesise_contacts(&spec, fs, n, &placements, coherence).unwrap();
        let duration = n as f64 / fs;
        let harmonics = r[0].harmonics();
        let ks: Vec<usize> = harmonics
            .iter()
            .step_by(7)
            .map(|h| (h.frequency_hz * duration).round() as usize)
            .collect();
        let (l, rr) = (bins(r[0].samples(), &ks), bins(r[1].samples(), &ks));
        for ((k, a), b) in ks.iter().zip(&l).zip(&rr) {
            let power = a.0 * a.0 + a.1 * a.1;
            let c = coherence(*k as f64 / duration / spec.speed_m_s);
            let co = a.0 * b.0 + a.1 * b.1;
            let right = b.0 * b.0 + b.1 * b.1;
            assert!(
                (right - power).abs() <= 1e-12 * power,
                "k {k}: {right} {power}"
            );
            assert!(
                (co - c * power).abs() <= 1e-12 * power,
                "k {k}: {co} {}",
                c * power
            );
        }
        r
    };
    check(&table);
    let independent = check(&|_| 0.0);
    assert_ne!(independent[0].samples(), independent[1].samples());
    let identical = check(&|_| 1.0);
    assert_eq!(identical[0].samples(), identical[1].samples());
    // Track 0 is the single-input road of the same seed.
    let base = RandomRoad::synthesise(&spec, fs, n).unwrap();
    assert_eq!(base.samples(), identical[0].samples());
}

/// A contact `x` ahead sees the road `x/v` earlier: its record is the reference's advanced by
/// `x/v`, here a whole number of samples.
#[test]
fn an_advanced_contact_sees_the_same_road_earlier() {
    let spec = road_spec();
    let (fs, n, shift) = (100.0, 4000, 13usize);
    let placements = [
        ContactPlacement {
            advance_s: 0.0,
            track: 0,
        },
        ContactPlacement {
            advance_s: shift as f64 / fs,
            track: 0,
        },
    ];
    let r = RandomRoad::synthesise_contacts(&spec, fs, n, &placements, &|_| 1.0).unwrap();
    let rms = (r[0].band_mean_square_m2()).sqrt();
    for j in 0..n {
        let (a, b) = (r[1].sample(j), r[0].sample(j + shift));
        assert!((a - b).abs() <= 1e-12 * rms, "{j}: {a} {b}");
    }
}

fn cross(preset: &str, coherence: TrackCoherence) -> f64 {
    let model = presets::by_name(preset).unwrap();
    let config = CrosscheckConfig {
        track_coherence: coherence,
        ..CrosscheckConfig::new(class_e(), 80.0)
    };
    let r = crosscheck::run(&model, &config).unwrap().report;
    for (name, d) in &r.dofs.0 {
        assert!(
            d.relative_difference.abs() <= 0.02,
            "{preset} {name}: {}",
            d.relative_difference
        );
    }
    r.max_abs_relative_difference
}

/// The acceptance of issue 18 point 4: 600 s of the class E road at 80 km/h, every DOF's time
/// RMS within 2 % of the multi-input spectral RMS (observed worst 1.25 %, 1.25 %, 1.27 %: the
/// unsprung masses, whose 200 Hz FOH samples the sinc² attenuation lowers).
#[test]
fn vehicles_cross_check_within_two_percent_on_the_class_e_road() {
    let worst = [
        cross("half-car-driver", TrackCoherence::Identical),
        cross("full-car-driver", TrackCoherence::Identical),
        cross("full-car-driver", TrackCoherence::Independent),
    ];
    assert!(worst.iter().all(|w| *w > 1e-4), "{worst:?}");
}

/// A laterally symmetric full car (the seat on the centre line) on identical tracks does not
/// roll in the time domain either: roll ≤ 1e-12 of heave.
#[test]
fn the_symmetric_full_car_on_identical_tracks_does_not_roll() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/full-car-driver.toml"
    ))
    .unwrap()
    .replace("car@-0.3,0.37", "car@-0.3,0");
    let model = file::from_toml_str(&text).unwrap();
    let spec = RoadSpec {
        speed_m_s: 80.0 / 3.6,
        ..road_spec()
    };
    let (fs, n) = (200.0, 6000);
    let road = Excitation::Random(RandomRoad::synthesise(&spec, fs, n).unwrap());
    let roads =
        ContactRoads::new(&model, &road, spec.speed_m_s, &Coherence::Identical, None).unwrap();
    let names = model.dof_names();
    let (z, roll) = (
        names.iter().position(|d| *d == "car.z").unwrap(),
        names.iter().position(|d| *d == "car.roll").unwrap(),
    );
    let plan = InputsDiscretised::new(&model, fs, Hold::Foh).unwrap();
    let (mut heave, mut rolled) = (0.0f64, 0.0f64);
    plan.simulate(
        n,
        |k, y| roads.fill(k, fs, y),
        |s| {
            heave = heave.max(s.acceleration_m_s2[z].abs());
            rolled = rolled.max(s.acceleration_m_s2[roll].abs());
        },
    );
    assert!(heave > 0.1);
    assert!(rolled <= 1e-12 * heave, "roll {rolled:e}, heave {heave:e}");
}
