//! Regression tests named after the issues they guard.
use ride_study::morris::{morris, trajectories};
use ride_study::sobol::{
    indices, merge, shard_rows, Partial, SobolDesign, StudyError, MAX_SAMPLES,
};
use ride_study::{Distribution, DistributionError};
use std::f64::consts::PI;

fn ishigami(x: &[f64]) -> Result<Vec<f64>, ()> {
    let (a, b) = (7.0, 0.1);
    let y = x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin();
    Ok(vec![y, 6.0 + 0.01 * y])
}

fn design(samples: usize, seed: u32) -> SobolDesign {
    SobolDesign::new(
        vec!["x1".into(), "x2".into(), "x3".into()],
        vec![Distribution::Uniform { low: -PI, high: PI }; 3],
        samples,
        seed,
    )
    .unwrap()
}

fn shards(d: &SobolDesign, count: usize) -> Vec<Partial> {
    (0..count)
        .map(|i| {
            d.run(
                shard_rows(d.samples, i, count),
                vec!["y".into(), "z".into()],
                "ishigami".into(),
                ishigami,
                || {},
            )
            .unwrap()
        })
        .collect()
}

#[test]
fn issue_11_merge_refuses_a_short_row_naming_the_row_and_the_sizes() {
    let d = design(300, 1);
    let mut parts = shards(&d, 3);
    parts[1].outputs[12].truncate(7);
    let err = merge(parts.clone()).unwrap_err();
    assert_eq!(
        err,
        StudyError::RowLength {
            row: 112,
            len: 7,
            expected: 10,
            points: 5,
            metrics: 2
        }
    );
    assert_eq!(
        err.to_string(),
        "row 112: 7 output values, expected 10 (5 points A, B, AB_i times 2 metrics)"
    );
    // A long row, and the same through a JSON file (the way `ride merge` reads shards).
    parts[1].outputs[12].extend([1.0; 4]);
    assert!(matches!(
        merge(parts.clone()),
        Err(StudyError::RowLength {
            row: 112,
            len: 11,
            ..
        })
    ));
    let json = serde_json::to_string(&parts[1]).unwrap();
    let back: Partial = serde_json::from_str(&json).unwrap();
    assert!(matches!(
        merge(vec![parts[0].clone(), back, parts[2].clone()]),
        Err(StudyError::RowLength { row: 112, .. })
    ));
}

#[test]
fn issue_11_indices_refuse_a_malformed_whole_design_instead_of_panicking() {
    let d = design(64, 2);
    let whole = d
        .run(
            0..64,
            vec!["y".into(), "z".into()],
            "s".into(),
            ishigami,
            || {},
        )
        .unwrap();
    let mut short = whole.clone();
    short.outputs[63].pop();
    assert!(matches!(
        indices(&short, 10, 0.95),
        Err(StudyError::RowLength {
            row: 63,
            len: 9,
            expected: 10,
            ..
        })
    ));
    let mut nan = whole.clone();
    nan.outputs[5][2 * 2 + 1] = f64::NAN;
    let err = indices(&nan, 10, 0.95).unwrap_err();
    assert!(
        matches!(&err, StudyError::NonFinite { row: 5, point: 2, metric, value }
        if metric == "z" && value.is_nan())
    );
    assert_eq!(
        err.to_string(),
        "row 5, point AB_1, metric z: NaN is not finite"
    );
    assert!(matches!(
        indices(&whole, 10, 1.5),
        Err(StudyError::Confidence { confidence: 1.5 })
    ));
}

#[test]
fn issue_11_merge_checks_rows_metrics_and_design_of_every_shard() {
    let d = design(90, 3);
    let parts = shards(&d, 3);
    let with = |i: usize, change: &dyn Fn(&mut Partial)| {
        let mut p = parts.clone();
        change(&mut p[i]);
        merge(p).unwrap_err()
    };
    assert_eq!(
        with(2, &|p| p.end = 91),
        StudyError::RowsOutOfRange {
            rows: 60..91,
            samples: 90
        }
    );
    assert_eq!(
        with(1, &|p| (p.start, p.end) = (50, 40)),
        StudyError::RowsOutOfRange {
            rows: std::ops::Range { start: 50, end: 40 },
            samples: 90
        }
    );
    assert_eq!(
        with(1, &|p| {
            p.outputs.pop();
        }),
        StudyError::RowCount {
            rows: 30..60,
            len: 29
        }
    );
    assert_eq!(
        with(0, &|p| p.end = 29),
        StudyError::RowCount {
            rows: 0..29,
            len: 30
        }
    );
    assert_eq!(
        with(0, &|p| p.start = 1),
        StudyError::RowCount {
            rows: 1..30,
            len: 30
        }
    );
    let names = |m: &[&str]| -> Vec<String> { m.iter().map(|s| s.to_string()).collect() };
    for p in [0, 1, 2] {
        assert_eq!(
            with(p, &|p| p.metrics = names(&["y", ""])),
            StudyError::EmptyMetricName { index: 1 }
        );
        assert_eq!(
            with(p, &|p| p.metrics = names(&["y", "y"])),
            StudyError::DuplicateMetric { name: "y".into() }
        );
    }
    // No metric at all: rows of 0 values are refused as such, not indexed.
    let mut empty = parts.clone();
    for p in &mut empty {
        p.metrics.clear();
        p.outputs.iter_mut().for_each(Vec::clear);
    }
    assert_eq!(merge(empty).unwrap_err(), StudyError::NoMetrics);
    // A design read from a file is validated like a new one.
    assert_eq!(
        with(0, &|p| p.design.samples = 0),
        StudyError::SamplesOutOfRange {
            samples: 0,
            max: MAX_SAMPLES
        }
    );
    assert!(matches!(
        with(0, &|p| p.design.distributions[1] = Distribution::Uniform { low: 1.0, high: 0.0 }),
        StudyError::InvalidDistribution { parameter, source: DistributionError::Invalid { .. } }
            if parameter == "x2"
    ));
    assert!(matches!(
        with(1, &|p| p.design.distributions.pop().map(drop).unwrap_or(())),
        StudyError::ParameterCount {
            parameters: 3,
            distributions: 2
        }
    ));
    // The cross-shard checks keep their wording.
    assert_eq!(
        merge(vec![parts[0].clone(), parts[2].clone()])
            .unwrap_err()
            .to_string(),
        "rows 60..90 follow rows ending at 30: shards overlap or one is missing"
    );
    assert_eq!(
        merge(parts[..2].to_vec()).unwrap_err().to_string(),
        "the shards cover rows 0..60 of 90: some are missing"
    );
    let mut other = parts.clone();
    other[2].signature = "other".into();
    assert_eq!(
        merge(other).unwrap_err(),
        StudyError::ShardMismatch {
            rows: 60..90,
            other_rows: 0..30
        }
    );
    assert_eq!(merge(Vec::new()).unwrap_err(), StudyError::NoShards);
    assert_eq!(
        indices(&parts[1], 5, 0.95).unwrap_err().to_string(),
        "rows 30..60 of 90: merge every shard first"
    );
}

#[test]
fn issue_11_no_mutation_of_a_shard_makes_merge_or_indices_panic() {
    let d = design(40, 4);
    let parts = shards(&d, 4);
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = |m: u64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % m) as usize
    };
    for _ in 0..2000 {
        let mut p = parts.clone();
        for _ in 0..1 + next(3) {
            let s = next(4);
            let q = &mut p[s];
            match next(9) {
                0 => q.start = next(60),
                1 => q.end = next(60),
                2 => {
                    let r = next(q.outputs.len() as u64 + 1);
                    if r < q.outputs.len() {
                        q.outputs[r].truncate(next(12));
                    }
                }
                3 => q.outputs.truncate(next(12)),
                4 => q.metrics.truncate(next(3)),
                5 => q.design.samples = next(80),
                6 => {
                    q.design.parameters.truncate(next(4));
                }
                7 => {
                    let r = next(q.outputs.len() as u64 + 1);
                    if r < q.outputs.len() && !q.outputs[r].is_empty() {
                        q.outputs[r][0] = f64::INFINITY;
                    }
                }
                _ => q.outputs.push(vec![0.0; next(12)]),
            }
        }
        if let Ok(whole) = merge(p.clone()) {
            indices(&whole, 3, 0.9).unwrap();
        }
        for q in &p {
            let _ = indices(q, 3, 0.9);
        }
    }
}

#[test]
fn issue_12_errors_are_typed_and_keep_their_messages() {
    let dists = vec![
        Distribution::Uniform {
            low: 0.0,
            high: 1.0
        };
        2
    ];
    let names = vec!["a".to_string(), "b".to_string()];
    let e = SobolDesign::new(names.clone(), dists.clone(), 1, 0).unwrap_err();
    assert_eq!(
        e,
        StudyError::SamplesOutOfRange {
            samples: 1,
            max: 65536
        }
    );
    assert_eq!(e.to_string(), "--samples 1: must be between 2 and 65536");
    let e = SobolDesign::new(Vec::new(), Vec::new(), 8, 0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "--params: 0 parameters for 0 distributions; give at least one parameter"
    );
    let many: Vec<String> = (0..129).map(|i| format!("p{i}")).collect();
    let e = SobolDesign::new(many, vec![dists[0]; 129], 8, 0).unwrap_err();
    assert_eq!(
        e,
        StudyError::TooManyParameters {
            given: 129,
            max: 128
        }
    );
    assert_eq!(
        e.to_string(),
        "--params: 129 parameters; at most 128 are supported"
    );
    let e = trajectories(2, 10, 3, 0).unwrap_err();
    assert_eq!(e, StudyError::LevelsNotEven { levels: 3 });
    assert_eq!(e.to_string(), "--levels 3: must be an even number >= 2");
    let e = morris(&dists, 1, 4, 0, |_| Ok::<_, ()>(vec![0.0])).unwrap_err();
    assert_eq!(e, StudyError::TooFewTrajectories { trajectories: 1 });
    assert_eq!(e.to_string(), "--trajectories 1: must be >= 2");
    // Errors are std errors, the wrapped distribution error is their source.
    let bad = Distribution::Normal {
        mean: 0.0,
        sd: -1.0,
    };
    let e = SobolDesign::new(names, vec![dists[0], bad], 8, 0).unwrap_err();
    let source = std::error::Error::source(&e).expect("a source");
    assert_eq!(
        source.to_string(),
        DistributionError::Invalid { distribution: bad }.to_string()
    );
    assert_eq!(e.to_string(), format!("parameter b: {source}"));
}

#[test]
fn issue_15_negative_first_order_estimates_are_not_clipped() {
    // S_3 of Ishigami is 0: at N = 256 about half of the estimates are negative.
    let negative = (1..=10)
        .filter_map(|seed| {
            let d = design(256, seed);
            let p = d
                .run(
                    0..256,
                    vec!["y".into(), "z".into()],
                    "s".into(),
                    ishigami,
                    || {},
                )
                .unwrap();
            let s = indices(&p, 50, 0.95).unwrap();
            (s[0][2].first_order < 0.0).then_some(s[0][2])
        })
        .collect::<Vec<_>>();
    assert!(!negative.is_empty());
    for s in negative {
        assert!(s.first_order_ci[0] < s.first_order && s.first_order_ci[0] < 0.0);
    }
}
