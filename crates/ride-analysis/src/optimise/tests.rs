//! The optimiser against closed forms: the quarter car's body acceleration for white road
//! velocity, `σ² = S0 (k_t c_s² + k_s² (m_s + m_u)) / (4 c_s m_s²)`, is least at
//! `c_s* = k_s √((m_s + m_u)/k_t)`; its suspension travel, `σ² = S0 (m_s + m_u)/(4 c_s)`, bounds
//! `c_s` from below under a travel limit (derived from the Lyapunov equation with sympy:
//! `docs/validation.md`).
use super::*;
use crate::road::{RoadConfig, RoadLevel};

fn quarter() -> Model {
    ride_model::presets::by_name("quarter-car").unwrap()
}

fn full_band() -> GradientConfig {
    GradientConfig {
        road: RoadConfig {
            level: Some(RoadLevel::Class(ride_iso::RoadClass::C)),
            waviness: 2.0,
        },
        speed_kmh: 72.0,
        band: ride_freq::Band::Full,
        ..GradientConfig::default()
    }
}

struct Qc {
    ms: f64,
    mu: f64,
    ks: f64,
    kt: f64,
    s0: f64,
}

impl Qc {
    fn new(config: &GradientConfig) -> Self {
        let m = quarter();
        let road = config.road.at_speed_or_class_e(config.speed_kmh).unwrap();
        Qc {
            ms: m.get("m_s").unwrap(),
            mu: m.get("m_u").unwrap(),
            ks: m.get("k_s").unwrap(),
            kt: m.get("k_u").unwrap(),
            s0: road.white_velocity_level().unwrap(),
        }
    }
    fn acc_var(&self, cs: f64) -> f64 {
        self.s0 * (self.kt * cs * cs + self.ks * self.ks * (self.ms + self.mu))
            / (4.0 * cs * self.ms * self.ms)
    }
    fn travel_var(&self, cs: f64) -> f64 {
        self.s0 * (self.ms + self.mu) / (4.0 * cs)
    }
}

#[test]
fn quarter_car_damping_optimum_is_the_closed_form() {
    let analysis = full_band();
    let qc = Qc::new(&analysis);
    let config = OptimiseConfig {
        params: vec!["c_s".into()],
        bounds: vec![],
        objective: "rms_s".into(),
        constraints: vec![],
        analysis,
        starts: 3,
        seed: 0,
    };
    let r = run(&quarter(), &config).unwrap();
    let cs_star = qc.ks * ((qc.ms + qc.mu) / qc.kt).sqrt();
    let cs = r.parameters.get("c_s").unwrap().value;
    assert!(
        r.converged && r.kkt_residual <= KKT_TOLERANCE,
        "{}",
        r.table()
    );
    assert!((cs / cs_star - 1.0).abs() < 1e-6, "{cs} vs {cs_star}");
    let f = qc.acc_var(cs_star).sqrt();
    assert!(
        (r.objective.value / f - 1.0).abs() < 1e-10,
        "{} vs {f}",
        r.objective.value
    );
    assert!((r.objective.initial / qc.acc_var(2000.0).sqrt() - 1.0).abs() < 1e-10);
}

#[test]
fn quarter_car_under_a_travel_limit_binds_at_the_closed_form() {
    let analysis = full_band();
    let qc = Qc::new(&analysis);
    let cs_star = qc.ks * ((qc.ms + qc.mu) / qc.kt).sqrt();
    // A limit the unconstrained optimum violates: travel at 1.5 c_s*.
    let cs_c = 1.5 * cs_star;
    let limit = qc.travel_var(cs_c).sqrt();
    let config = OptimiseConfig {
        params: vec!["c_s".into(), "k_s".into()],
        bounds: vec![Bound {
            name: "k_s".into(),
            lo: 19_999.0,
            hi: 20_001.0,
        }],
        objective: "rms_s".into(),
        constraints: vec![Constraint {
            metric: "rms_suspension_travel".into(),
            limit,
        }],
        analysis,
        starts: 2,
        seed: 1,
    };
    let r = run(&quarter(), &config).unwrap();
    assert!(r.converged, "{}", r.table());
    let c = &r.constraints[0];
    assert!(
        c.active && (c.value / limit - 1.0).abs() < 1e-8,
        "{}",
        r.table()
    );
    // k_s falls to its lower bound (softer is better for both); then c_s from the travel limit.
    let ks = r.parameters.get("k_s").unwrap();
    assert!(ks.at_bound && ks.value == 19_999.0, "{}", r.table());
    let qc2 = Qc { ks: 19_999.0, ..qc };
    let cs_expected = qc2.s0 * (qc2.ms + qc2.mu) / (4.0 * limit * limit);
    let cs = r.parameters.get("c_s").unwrap().value;
    assert!(
        (cs / cs_expected - 1.0).abs() < 1e-7,
        "{cs} vs {cs_expected}"
    );
    // The multiplier is −∂f*/∂limit: f*(L) = √σ²(c_s(L)), c_s(L) = S0 (m_s + m_u)/(4 L²).
    let f = qc2.acc_var(cs).sqrt();
    let dvar = qc2.s0 / (4.0 * qc2.ms * qc2.ms)
        * (qc2.kt - qc2.ks * qc2.ks * (qc2.ms + qc2.mu) / (cs * cs));
    let mu = dvar / (2.0 * f) * 2.0 * cs / limit;
    assert!(
        (c.multiplier / mu - 1.0).abs() < 1e-5,
        "{} vs {mu}",
        c.multiplier
    );
}

/// KKT at the reported optimum, checked by central differences of `ride spectral`'s metrics (the
/// spectral route, not the gradients the optimiser used): with a weighted seat objective on the
/// 8-DOF model and a travel constraint, `∇f + μ ∇g` vanishes on the free parameters.
#[test]
fn kkt_conditions_hold_at_the_optimum_by_finite_differences() {
    let model = ride_model::presets::by_name("paper-8dof").unwrap();
    let analysis = GradientConfig {
        weighting: Some(ride_iso::WeightingCurve::Wk),
        band: ride_freq::Band::Full,
        ..GradientConfig::default()
    };
    let base = OptimiseConfig {
        params: vec!["k_cf".into(), "c_cf".into()],
        bounds: vec![],
        objective: "rms_st".into(),
        constraints: vec![],
        analysis: analysis.clone(),
        starts: 0,
        seed: 0,
    };
    // Travel of the seat suspension at the model's values, then a limit below it.
    let mut probe = Problem::new(
        &model,
        &OptimiseConfig {
            objective: "rms_rel_cf_s".into(),
            ..base.clone()
        },
    )
    .unwrap();
    let travel0 = probe.f0;
    let _ = probe.evaluate(&[0.0, 0.0]).unwrap();
    let limit = 0.8 * travel0;
    let config = OptimiseConfig {
        constraints: vec![Constraint {
            metric: "rms_rel_cf_s".into(),
            limit,
        }],
        starts: 4,
        ..base
    };
    let r = run(&model, &config).unwrap();
    assert!(r.converged, "{}", r.table());
    let mu = r.constraints[0].multiplier;
    let metric = |p: &[f64], name: &str| -> f64 {
        let mut m = model.clone();
        m.set("k_cf", p[0]).unwrap();
        m.set("c_cf", p[1]).unwrap();
        let cfg = crate::spectral::SpectralConfig {
            road: analysis.road,
            speed_kmh: analysis.speed_kmh,
            band: ride_freq::Band::Full,
            weighting: if name == "st" {
                analysis.weighting
            } else {
                None
            },
            responses: vec!["rel:cf:s".into()],
            ..Default::default()
        };
        let rep = crate::spectral::run(&m, &cfg).unwrap();
        let v = serde_json::to_value(&rep).unwrap();
        if name == "st" {
            v["rms_acceleration_m_s2"]["st"].as_f64().unwrap()
        } else {
            v["responses"]["rel_cf_s"]["rms"].as_f64().unwrap()
        }
    };
    let p: Vec<f64> = r.parameters.0.iter().map(|(_, v)| v.value).collect();
    assert!((metric(&p, "travel") / limit - 1.0).abs() < 1e-7);
    for k in 0..2 {
        if r.parameters.0[k].1.at_bound {
            continue;
        }
        let h = 1e-5 * p[k];
        let (mut up, mut down) = (p.clone(), p.clone());
        up[k] += h;
        down[k] -= h;
        let df = (metric(&up, "st") - metric(&down, "st")) / (2.0 * h);
        let dg = (metric(&up, "travel") - metric(&down, "travel")) / (2.0 * h);
        // Stationarity relative to the gradient's size, in ln p: p (df + μ dg) vs p |df|.
        let res = p[k] * (df + mu * dg);
        assert!(
            res.abs() <= 1e-5 * p[k] * df.abs(),
            "{}: {res} (df {df}, dg {dg}, μ {mu})",
            r.parameters.0[k].0
        );
    }
}

#[test]
fn bad_inputs_are_refused_naming_the_field() {
    let m = quarter();
    let base = OptimiseConfig {
        params: vec!["c_s".into()],
        bounds: vec![],
        objective: "rms_s".into(),
        constraints: vec![],
        analysis: full_band(),
        starts: 0,
        seed: 0,
    };
    let field = |c: OptimiseConfig| run(&m, &c).unwrap_err().field();
    assert_eq!(
        field(OptimiseConfig {
            objective: "rms_x".into(),
            ..base.clone()
        }),
        Some("objective")
    );
    assert_eq!(
        field(OptimiseConfig {
            params: vec!["c_x".into()],
            ..base.clone()
        }),
        Some("params")
    );
    assert_eq!(
        field(OptimiseConfig {
            bounds: vec![Bound {
                name: "c_s".into(),
                lo: 1.0,
                hi: 10.0
            }],
            ..base.clone()
        }),
        Some("bounds")
    );
    assert_eq!(
        field(OptimiseConfig {
            constraints: vec![Constraint {
                metric: "rms_u".into(),
                limit: -1.0
            }],
            ..base.clone()
        }),
        Some("constraints")
    );
    assert_eq!(
        field(OptimiseConfig {
            params: vec!["c_u".into()],
            ..base
        }),
        Some("params")
    );
}

/// The full band's plan (`gradient::full_band_plan`, the values at the model's values only)
/// refuses what `gradient::gradients` (the gradient there) refuses, with the same error, and
/// accepts what it accepts.
#[test]
fn the_full_band_plan_refuses_what_the_gradient_refuses() {
    let mut undamped = quarter();
    undamped.set("c_s", 0.0).unwrap();
    let vehicle = ride_model::presets::full_car_driver();
    let rough = GradientConfig {
        road: RoadConfig {
            level: Some(RoadLevel::Class(ride_iso::RoadClass::C)),
            waviness: 2.5,
        },
        ..full_band()
    };
    let static_gain = GradientConfig {
        responses: vec!["disp:s".into()],
        ..full_band()
    };
    let unknown = GradientConfig {
        responses: vec!["bogus".into()],
        ..full_band()
    };
    let travel = GradientConfig {
        responses: vec!["suspension_travel".into()],
        weighting: Some(ride_iso::WeightingCurve::Wk),
        ..full_band()
    };
    let slow = GradientConfig {
        speed_kmh: -1.0,
        ..full_band()
    };
    let mut refused = 0;
    for (m, c) in [
        (&undamped, full_band()),
        (&vehicle, full_band()),
        (&quarter(), rough),
        (&quarter(), static_gain),
        (&quarter(), unknown),
        (&quarter(), slow),
        (&quarter(), travel),
        (&quarter(), full_band()),
    ] {
        let plan = crate::gradient::full_band_plan(m, &c).map(|_| ());
        let full = crate::gradient::gradients(m, &c).map(|_| ());
        refused += usize::from(full.is_err());
        assert_eq!(plan, full, "{} {c:?}", m.name());
    }
    assert_eq!(refused, 6);
}
