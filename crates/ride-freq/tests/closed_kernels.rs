//! The chain closed form's kernels (banded Hurwitz elimination, numerators' autocorrelations side by
//! side, issue 15) against the plain route they replaced, kept in the tree as their oracle
//! (`ChainEvaluator::mean_squares_reference`): the same numbers bit for bit, values and dual-number
//! derivatives, and the same refusals, over random parameter sets of every chain preset and of
//! long random chains, weighted and not, with responses; and both against the independent
//! Lyapunov route (`ride_freq::lyapunov`).
mod common;

use common::assert_rel;
use ride_freq::closed::{ChainEvaluator, Dual, Scalar};
use ride_freq::lyapunov;
use ride_iso::{RoadPsd, TemporalRoadPsd, WeightingCurve};
use ride_model::{presets, Model};

fn class_e() -> TemporalRoadPsd {
    RoadPsd::from_class(ride_iso::RoadClass::E, 2.0)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap()
}

/// A fixed pseudo-random stream in `[0, 1)`.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A chain of `n` point masses on the road, its values drawn from `rng`: dampers independent of
/// the springs (a few zero), or, `well_damped`, each `c = τ k` with `τ` from 2 to 10 ms.
fn random_chain(n: usize, well_damped: bool, rng: &mut Lcg) -> Model {
    let mut b = Model::builder(&format!("chain{n}"));
    let names: Vec<String> = (0..n).map(|i| format!("x{i}")).collect();
    for (i, name) in names.iter().enumerate() {
        b = b.dof(name, name, &format!("m{i}"), 1.0 + 200.0 * rng.next());
    }
    for i in 0..n {
        let below = if i + 1 < n {
            names[i + 1].as_str()
        } else {
            "road"
        };
        let k = 1e4 * (1.0 + 30.0 * rng.next());
        let c = if well_damped {
            k * (2e-3 + 8e-3 * rng.next())
        } else if rng.next() < 0.15 {
            0.0
        } else {
            50.0 + 3000.0 * rng.next()
        };
        b = b.spring(&format!("k{i}"), &names[i], below, k);
        if below != "road" {
            b = b.damper(&format!("c{i}"), &names[i], below, c);
        }
    }
    b.build().unwrap()
}

/// Evaluators to compare: (label, model, weighting, responses).
fn cases(rng: &mut Lcg) -> Vec<(String, Model, Option<WeightingCurve>, Vec<&'static str>)> {
    let mut out = Vec::new();
    let mut damped = presets::paper_8dof();
    damped.set("c_u", 50.0).unwrap();
    let models = [
        ("paper-8dof", presets::paper_8dof()),
        ("paper-8dof c_u=50", damped),
        ("quarter-car", presets::quarter_car()),
        ("seat-quarter-car", presets::seat_quarter_car()),
        ("chain 3", random_chain(3, false, rng)),
        ("chain 13", random_chain(13, false, rng)),
        ("chain 40", random_chain(40, false, rng)),
    ];
    for (name, m) in models {
        let specs: Vec<&'static str> = match name {
            "paper-8dof" | "paper-8dof c_u=50" => vec![
                "suspension_travel",
                "tire_force",
                "seat_travel",
                "acc:h",
                "vel:lt",
                "rel:u:road",
            ],
            "quarter-car" => vec!["rel:s:u", "tire_force", "acc:u", "vel:s", "rel:u:road"],
            _ => Vec::new(),
        };
        for w in [None, Some(WeightingCurve::Wk), Some(WeightingCurve::Wd)] {
            out.push((format!("{name} {w:?}"), m.clone(), w, specs.clone()));
        }
    }
    out
}

/// A parameter set `±spread` around the nominal values.
fn perturbed(nominal: &[f64], spread: f64, rng: &mut Lcg) -> Vec<f64> {
    nominal
        .iter()
        .map(|v| v * (1.0 - spread + 2.0 * spread * rng.next()))
        .collect()
}

fn same_bits(what: &str, a: f64, b: f64) {
    assert_eq!(a.to_bits(), b.to_bits(), "{what}: {a:e} vs {b:e}");
}

/// Derivatives: equal, zeros of either sign equal (no kernel changes a nonzero bit).
fn same_dual(what: &str, a: Dual, b: Dual) {
    same_bits(what, a.v, b.v);
    assert!(
        a.d == b.d || (a.d.is_nan() && b.d.is_nan()),
        "{what} derivative: {:e} vs {:e}",
        a.d,
        b.d
    );
}

#[test]
fn kernels_equal_the_plain_route_bit_for_bit() {
    let road = class_e();
    let mut rng = Lcg(20261215);
    let (mut compared, mut refused) = (0, 0);
    for (label, m, w, specs) in cases(&mut rng) {
        let rs = m.responses(&specs).unwrap();
        let ev = ChainEvaluator::with_responses(&m, w, &rs).unwrap();
        let sets = if m.len() > 20 { 20 } else { 150 };
        for set in 0..sets {
            // Wide spreads reach lightly damped and refused corners too.
            let spread = [0.2, 0.6, 0.95][set % 3];
            let p = perturbed(ev.nominal(), spread, &mut rng);
            let fast = ev.mean_squares(&p, &road);
            let plain = ev.mean_squares_reference(&p, &road);
            let ((fd, fr), (pd, pr)) = match (fast, plain) {
                (Ok(f), Ok(r)) => (f, r),
                (Err(a), Err(b)) => {
                    assert_eq!(a, b, "{label} set {set}");
                    refused += 1;
                    continue;
                }
                (a, b) => panic!("{label} set {set}: {a:?} vs {b:?}"),
            };
            for (i, (a, b)) in fd.iter().zip(&pd).chain(fr.iter().zip(&pr)).enumerate() {
                same_bits(&format!("{label} set {set} numerator {i}"), *a, *b);
            }
            compared += 1;
            // Dual numbers: the derivative with respect to one parameter.
            let j = set % p.len();
            let x: Vec<Dual> = (0..p.len())
                .map(|i| Dual {
                    v: p[i],
                    d: f64::from(u8::from(i == j)),
                })
                .collect();
            let (fd, fr) = ev.mean_squares(&x, &road).unwrap();
            let (pd, pr) = ev.mean_squares_reference(&x, &road).unwrap();
            for (i, (a, b)) in fd.iter().zip(&pd).chain(fr.iter().zip(&pr)).enumerate() {
                same_dual(&format!("{label} set {set} d/dp{j} numerator {i}"), *a, *b);
            }
        }
    }
    // The comparison covered both outcomes.
    assert!(compared > 2000, "{compared} sets compared");
    assert!(refused > 0, "no refused set");
}

#[test]
fn kernels_and_plain_route_match_the_lyapunov_route() {
    // The independent oracle: the state-space Lyapunov solve, within 1e-10 relative (mean squares).
    let road = class_e();
    let mut rng = Lcg(7);
    for m in [
        presets::paper_8dof(),
        presets::quarter_car(),
        random_chain(5, true, &mut rng),
    ] {
        for w in [None, Some(WeightingCurve::Wk)] {
            let ev = ChainEvaluator::new(&m, w).unwrap();
            for set in 0..10 {
                let p = perturbed(ev.nominal(), 0.2, &mut rng);
                let mut q = m.clone();
                for (i, &v) in p.iter().enumerate() {
                    q.set_index(i, v).unwrap();
                }
                let lyap = lyapunov::mean_squares(&q, &road, w).unwrap();
                let (fast, _) = ev.mean_squares(&p, &road).unwrap();
                let (plain, _) = ev.mean_squares_reference(&p, &road).unwrap();
                for d in 0..m.len() {
                    let what = format!("{} {w:?} set {set} dof {d}", m.name());
                    assert_rel(&what, fast[d], lyap[d], 1e-10);
                    assert_rel(&what, plain[d].value(), lyap[d], 1e-10);
                }
            }
        }
    }
}
