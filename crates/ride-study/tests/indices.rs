//! Global indices against functions with known analytic indices; shards, merge and determinism.
use ride_study::morris::morris;
use ride_study::sobol::{indices, merge, shard_rows, SobolDesign};
use ride_study::Distribution;
use std::f64::consts::PI;

fn ishigami(x: &[f64]) -> Result<Vec<f64>, ()> {
    let (a, b) = (7.0, 0.1);
    Ok(vec![
        x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin(),
    ])
}

fn uniform_pi(k: usize) -> Vec<Distribution> {
    vec![Distribution::Uniform { low: -PI, high: PI }; k]
}

#[test]
fn ishigami_indices_match_the_analytic_values() {
    // a = 7, b = 0.1: S = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437).
    let d = SobolDesign::new(
        vec!["x1".into(), "x2".into(), "x3".into()],
        uniform_pi(3),
        1 << 14,
        7,
    )
    .unwrap();
    let p = d
        .run(
            0..d.samples,
            vec!["y".into()],
            "ishigami".into(),
            ishigami,
            || {},
        )
        .unwrap();
    let s = indices(&p, 100, 0.95).unwrap();
    let want_s = [0.3139, 0.4424, 0.0];
    let want_t = [0.5576, 0.4424, 0.2437];
    for i in 0..3 {
        assert!(
            (s[0][i].first_order - want_s[i]).abs() < 0.02,
            "S{i} = {}",
            s[0][i].first_order
        );
        assert!(
            (s[0][i].total - want_t[i]).abs() < 0.02,
            "ST{i} = {}",
            s[0][i].total
        );
        // The 95 % interval covers the truth (a loose statistical check at this N).
        let [lo, hi] = s[0][i].total_ci;
        assert!(lo <= s[0][i].total && s[0][i].total <= hi);
        assert!(lo - 0.02 <= want_t[i] && want_t[i] <= hi + 0.02);
    }
}

#[test]
fn sobol_g_function_indices() {
    // G = Π (|4x_i − 2| + a_i)/(1 + a_i), x uniform on [0,1]; V_i = 1/(3(1 + a_i)²),
    // S_i = V_i/V, V = Π(1 + V_i) − 1, S_Ti = V_i Π_{j≠i}(1 + V_j)/V.
    let a = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0];
    let vi: Vec<f64> = a
        .iter()
        .map(|a| 1.0 / (3.0 * (1.0 + a) * (1.0 + a)))
        .collect();
    let v = vi.iter().map(|v| 1.0 + v).product::<f64>() - 1.0;
    let g = |x: &[f64]| -> Result<Vec<f64>, ()> {
        Ok(vec![x
            .iter()
            .zip(&a)
            .map(|(x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a))
            .product()])
    };
    let names: Vec<String> = (0..6).map(|i| format!("x{i}")).collect();
    let d = SobolDesign::new(
        names,
        vec![
            Distribution::Uniform {
                low: 0.0,
                high: 1.0
            };
            6
        ],
        1 << 14,
        3,
    )
    .unwrap();
    let p = d
        .run(0..d.samples, vec!["g".into()], "g".into(), g, || {})
        .unwrap();
    let s = indices(&p, 0, 0.95).unwrap();
    for i in 0..6 {
        let st: f64 = vi[i]
            * vi.iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, v)| 1.0 + v)
                .product::<f64>()
            / v;
        assert!((s[0][i].first_order - vi[i] / v).abs() < 0.02, "S{i}");
        assert!((s[0][i].total - st).abs() < 0.02, "ST{i}");
    }
}

#[test]
fn shards_merged_equal_one_run_and_threads_do_not_matter() {
    let d = SobolDesign::new(
        vec!["x1".into(), "x2".into(), "x3".into()],
        uniform_pi(3),
        1000,
        11,
    )
    .unwrap();
    let whole = d
        .run(0..1000, vec!["y".into()], "s".into(), ishigami, || {})
        .unwrap();
    let parts: Vec<_> = [2, 0, 1]
        .iter()
        .map(|&i| {
            d.run(
                shard_rows(1000, i, 3),
                vec!["y".into()],
                "s".into(),
                ishigami,
                || {},
            )
            .unwrap()
        })
        .collect();
    let merged = merge(parts.clone()).unwrap();
    assert_eq!(merged, whole);
    assert_eq!(
        indices(&merged, 50, 0.95).unwrap(),
        indices(&whole, 50, 0.95).unwrap()
    );
    // A missing shard, a foreign shard and an incomplete design are refused.
    assert!(merge(parts[..2].to_vec()).is_err());
    let other = SobolDesign::new(
        vec!["x1".into(), "x2".into(), "x3".into()],
        uniform_pi(3),
        1000,
        12,
    )
    .unwrap();
    let foreign = other
        .run(
            shard_rows(1000, 1, 3),
            vec!["y".into()],
            "s".into(),
            ishigami,
            || {},
        )
        .unwrap();
    assert!(merge(vec![parts[0].clone(), foreign, parts[2].clone()]).is_err());
    assert!(indices(&parts[0], 10, 0.95).is_err());
    for threads in [1, 2, 4] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let p = pool.install(|| {
            d.run(0..1000, vec!["y".into()], "s".into(), ishigami, || {})
                .unwrap()
        });
        assert_eq!(p, whole, "{threads} threads");
    }
}

#[test]
fn morris_recovers_linear_effects() {
    // f = 3 x0 − 2 x1 + 0 x2 on the unit cube: every elementary effect is the coefficient, σ = 0.
    let f = |x: &[f64]| -> Result<Vec<f64>, ()> { Ok(vec![3.0 * x[0] - 2.0 * x[1]]) };
    let d = vec![
        Distribution::Uniform {
            low: 0.0,
            high: 1.0
        };
        3
    ];
    let m = morris(&d, 20, 4, 5, f).unwrap().unwrap();
    for (i, want) in [3.0, -2.0, 0.0].iter().enumerate() {
        assert!((m[0][i].mu - want).abs() < 1e-12);
        assert!((m[0][i].mu_star - want.abs()).abs() < 1e-12);
        assert!(m[0][i].sigma.abs() < 1e-12);
    }
    // Nonlinear (Ishigami): x3 only interacts, so μ is small but σ is not.
    let m = morris(&uniform_pi(3), 50, 4, 9, ishigami).unwrap().unwrap();
    assert!(m[0][2].sigma > 1.0 && m[0][1].mu_star > 1.0);
    assert!(morris(&d, 1, 4, 5, f).is_err());
    assert!(morris(&d, 10, 3, 5, f).is_err());
}

#[test]
fn indices_do_not_depend_on_the_thread_count() {
    // 150 resamples (more than one block of draws), 1000 rows (not a whole number of tiles) and
    // 40 metrics (more than one group of tables).
    let d = SobolDesign::new(
        (0..5).map(|i| format!("x{i}")).collect(),
        uniform_pi(5),
        1000,
        21,
    )
    .unwrap();
    let f = |x: &[f64]| -> Result<Vec<f64>, ()> {
        Ok((0..40)
            .map(|j| {
                6.0 + ishigami(&x[j % 3..j % 3 + 3]).unwrap()[0] * (1.0 + x[4] / (1 + j) as f64)
            })
            .collect())
    };
    let names: Vec<String> = (0..40).map(|j| format!("m{j}")).collect();
    let p = d.run(0..1000, names, "t".into(), f, || {}).unwrap();
    let at = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| indices(&p, 150, 0.95).unwrap())
    };
    let one = at(1);
    for threads in [2, 3, 4] {
        let other = at(threads);
        // Bit for bit (assert_eq! on f64 would let -0.0 == 0.0 pass; compare the bits).
        let bits = |s: &Vec<Vec<ride_study::sobol::SobolIndex>>| -> Vec<u64> {
            s.iter()
                .flatten()
                .flat_map(|x| {
                    [
                        x.first_order,
                        x.first_order_ci[0],
                        x.first_order_ci[1],
                        x.total,
                        x.total_ci[0],
                        x.total_ci[1],
                    ]
                })
                .map(f64::to_bits)
                .collect()
        };
        assert_eq!(bits(&other), bits(&one), "{threads} threads");
    }
}

#[test]
fn row_points_are_a_b_and_a_with_one_column_of_b_and_run_into_equals_run() {
    let d = SobolDesign::new(
        vec!["x1".into(), "x2".into(), "x3".into()],
        uniform_pi(3),
        64,
        3,
    )
    .unwrap();
    let mut flat = Vec::new();
    for row in [0, 1, 37, 63] {
        let pts = d.row_points(row);
        d.row_points_into(row, &mut flat);
        assert_eq!(pts.concat(), flat);
        let (a, b) = (&pts[0], &pts[1]);
        assert!(
            a.iter().zip(b).all(|(x, y)| x != y),
            "row {row}: A and B differ"
        );
        for (i, ab) in pts[2..].iter().enumerate() {
            for j in 0..3 {
                assert_eq!(ab[j], if j == i { b[j] } else { a[j] }, "row {row} AB_{i}");
            }
        }
    }
    let whole = d
        .run(0..64, vec!["y".into()], "s".into(), ishigami, || {})
        .unwrap();
    let append = |_: &mut (), x: &[f64], out: &mut Vec<f64>| {
        out.extend(ishigami(x)?);
        Ok::<(), ()>(())
    };
    let into = d
        .run_into(0..64, vec!["y".into()], "s".into(), || (), append, || {})
        .unwrap();
    assert_eq!(into, whole);
}
