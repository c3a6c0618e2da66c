//! `ride crosscheck`: the time domain (ride-time) against the frequency domain (ride-freq) on the
//! same ISO 8608 road, DOF by DOF.
//!
//! Band matching: the road is synthesised over the spatial band `[f1/v, f2/v]`, which at speed `v`
//! is exactly the temporal band `[f1, f2]` over which ride-freq integrates the PSD. The record is
//! periodic with its length `T = N/fs` (harmonics at `k/T`), so the simulation first runs a warm-up
//! on the same periodic road (the start-up transient from rest decays below 1e-9 of its initial
//! size) and then measures exactly one period: the time RMS is that of the periodic steady state.
//! What remains between the two sides is (1) the hold: FOH joins the samples by straight lines,
//! which attenuates a harmonic at `f` by `sinc²(f/fs)` (ZOH: `sinc(f/fs)`) and adds images near
//! `m·fs ± f`; (2) the discrete harmonics `k/T` against the continuous integral. The command also
//! prints the prediction of the time RMS from the analytic `H` at the record's own harmonics with
//! the hold's attenuation, which accounts for both.
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;
use ride_freq::{Band, SpectralOptions, SpectralPlan};
use ride_iso::Weighting;
use ride_model::Matrix;
use ride_time::{
    weight_fft, Extension, Hold, Metrics, RandomRoad, RoadSpec, Sample, SimulationOptions,
    WeightedMetrics, WeightedSimulation, Welch,
};
use serde_json::{json, Map, Value};

use super::simulate::{
    check_stored, comfort_json, samples, weighting_choice, AmplitudesArg, HoldArg, WeightingMethod,
    MAX_STEPS,
};
use super::spectral::{parse_band, road_json, speed_m_s, RoadArgs};
use crate::common::{
    ensure_finite, json_opt, positive, print_json, require_damped, sampling_rate, CliError,
    CliResult, ForceArg, Format, ModelArgs, Num,
};
use crate::output::OutputPath;

#[derive(Args, Debug)]
pub struct CrosscheckArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    /// Vehicle speed, km/h
    #[arg(long, value_name = "V")]
    pub speed_kmh: f64,
    /// Record length (one period of the synthesised road), s
    #[arg(long, value_name = "S", default_value_t = 600.0)]
    pub duration: f64,
    /// Seed of the road's random phases
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Band F1,F2 in Hz: spectral RMS from F1 to F2, road generated from F1/v to F2/v cycles/m
    #[arg(long, default_value = "0.5,80", allow_hyphen_values = true)]
    pub band: String,
    /// Sampling rate, Hz
    #[arg(long, value_name = "HZ", default_value_t = 200.0)]
    pub fs: f64,
    /// Road between samples
    #[arg(long, value_enum, default_value_t = HoldArg::Foh)]
    pub hold: HoldArg,
    /// Harmonic amplitudes of the road
    #[arg(long, value_enum, default_value_t = AmplitudesArg::Deterministic)]
    pub amplitudes: AmplitudesArg,
    /// ISO 2631-1 weighting of both sides: none, wb, wc, wd, we, wf, wj, wk
    #[arg(long, default_value = "none", value_name = "none|wb|wc|wd|we|wf|wj|wk")]
    pub weighting: String,
    /// How the time side is weighted [default: filter]; fft weights the measured period (circular)
    #[arg(long, value_enum)]
    pub weighting_method: Option<WeightingMethod>,
    /// Simulate at K fs and measure every K-th sample; auto: K = ceil(800 Hz / fs) when a filter
    /// weighting's f2 is at or above fs/2, else 1
    #[arg(long, value_name = "auto|K", default_value = "auto")]
    pub oversample: String,
    /// Warm-up before the measured period, s [default: until the transient from rest is < 1e-9]
    #[arg(long, value_name = "S")]
    pub settle: Option<f64>,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the Welch and the analytic PSD of the road and of every DOF side by side to this CSV
    #[arg(long, value_name = "FILE.csv")]
    pub psd_out: Option<PathBuf>,
    /// Welch segment length in samples (even), for --psd-out
    #[arg(long, value_name = "N", default_value_t = 4096)]
    pub welch_segment: usize,
    #[command(flatten)]
    pub force: ForceArg,
}

/// Longest Welch segment of `--psd-out`: every DOF keeps a few segments in memory, and the CSV has
/// one row per bin (half a segment).
pub const MAX_WELCH_SEGMENT: usize = 1 << 20;

fn matmul(a: &Matrix, b: &Matrix) -> Matrix {
    let n = a.rows();
    Matrix::from_fn(n, n, |i, j| (0..n).map(|k| a[(i, k)] * b[(k, j)]).sum())
}

fn norm_inf(a: &Matrix) -> f64 {
    (0..a.rows())
        .map(|i| a.row(i).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The smallest power of two `m` (in samples) with `‖Φ^m‖∞ ≤ 1e-9`, capped at `cap`.
fn warmup_samples(phi: &Matrix, cap: usize) -> usize {
    let mut p = phi.clone();
    let mut m = 1usize;
    while norm_inf(&p) > 1e-9 && m < cap {
        p = matmul(&p, &p);
        m *= 2;
    }
    m.min(cap)
}

fn sinc(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        (std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x)
    }
}

/// `100·rms[seat surface]/rms[seat base]` when both roles exist.
fn seat_percent(model: &ride_model::Model, rms: &[f64]) -> Option<f64> {
    let r = model.roles();
    match (r.seat_surface, r.seat_base) {
        (Some(st), Some(cf)) if rms[cf] > 0.0 => Some(100.0 * rms[st] / rms[cf]),
        _ => None,
    }
}

/// `rms[a]/rms[b]` for two roles.
fn ratio(rms: &[f64], a: Option<usize>, b: Option<usize>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) if rms[b] > 0.0 => Some(rms[a] / rms[b]),
        _ => None,
    }
}

pub fn run(args: &CrosscheckArgs) -> CliResult {
    let psd_out = OutputPath::optional("--psd-out", args.psd_out.as_ref(), args.force.force)?;
    let model = args.model.load()?;
    let psd = args.road.require()?;
    let v = speed_m_s(args.speed_kmh)?;
    let temporal = psd
        .at_speed(v)
        .map_err(|e| CliError::input(format!("--speed-kmh {}: {e}", args.speed_kmh)))?;
    let fs = sampling_rate(args.fs)?;
    let duration = positive("--duration", args.duration, "s")?;
    let choice = weighting_choice(&args.weighting, args.weighting_method, &args.oversample, fs)?;
    let k = choice.oversample;
    let (f1, f2) = match parse_band(&args.band)? {
        Band::Hz { f1_hz, f2_hz } => (f1_hz, f2_hz),
        Band::Full => {
            return Err(CliError::input(format!(
                "--band {}: the cross-check needs a finite band F1,F2 with F2 < fs/2",
                args.band
            )))
        }
    };
    if f2 >= 0.5 * fs {
        return Err(CliError::input(format!(
            "--band {}: F2 = {f2} Hz must be below fs/2 = {} Hz (--fs {fs})",
            args.band,
            0.5 * fs
        )));
    }
    let n = samples(duration, fs)?;
    if args.psd_out.is_some()
        && !(args.welch_segment >= 4
            && args.welch_segment % 2 == 0
            && args.welch_segment <= n.min(MAX_WELCH_SEGMENT))
    {
        return Err(CliError::input(format!(
            "--welch-segment {}: must be even, >= 4 and at most the record's {n} samples and {MAX_WELCH_SEGMENT}",
            args.welch_segment
        )));
    }
    check_stored(
        "--duration",
        duration,
        fs,
        n * k,
        1,
        "the synthesised road (one period)",
    )?;
    if choice.curve.is_some() && choice.method == WeightingMethod::Fft {
        check_stored(
            "--duration",
            duration,
            fs,
            n,
            model.len(),
            "the FFT weighting's record",
        )?;
    }
    require_damped(&model)?;
    let spec = RoadSpec {
        psd,
        speed_m_s: v,
        band_hz: (f1, f2),
        seed: args.seed,
        amplitudes: args.amplitudes.amplitudes(),
    };
    let fine_fs = fs * k as f64;
    let road = RandomRoad::synthesise(&spec, fine_fs, n * k).map_err(|e| {
        CliError::input(format!(
            "--band {} / --duration {duration} / --fs {fs}: {e}",
            args.band
        ))
    })?;
    let hold = args.hold.hold();
    let filter_curve = choice
        .curve
        .filter(|_| choice.method == WeightingMethod::Filter);
    let sim = WeightedSimulation::new(
        &model,
        &SimulationOptions {
            fs_hz: fs,
            hold,
            oversample: k,
            weighting: filter_curve,
        },
    )
    .map_err(|e| CliError::failure(format!("discretisation of model {}: {e}", model.name())))?;
    let warnings: Vec<String> = sim
        .warnings()
        .iter()
        .map(|w| {
            format!("{w} (ride: --oversample K with K fs > 400 Hz, or --weighting-method fft)")
        })
        .collect();
    for w in &warnings {
        crate::common::say(&format!("warning: {w}"));
    }
    // Warm-up in output samples: the model's transient from rest, then the filter's own.
    let warmup = match args.settle {
        Some(s) => {
            if !(s.is_finite() && s >= 0.0) {
                return Err(CliError::input(format!(
                    "--settle {s}: must be a finite number >= 0 s"
                )));
            }
            let w = (s * fs).round();
            if (w + n as f64) * k as f64 > MAX_STEPS as f64 {
                return Err(CliError::input(format!(
                    "--settle {}: with --duration {duration} s at {} Hz the run needs {:.3e} steps; at most {MAX_STEPS:.1e}",
                    crate::common::show(s),
                    fs * k as f64,
                    (w + n as f64) * k as f64
                )));
            }
            w as usize
        }
        None => {
            let cap = 16 * n * k;
            let fine = warmup_samples(sim.plan().phi(), cap)
                + sim.filter().map_or(0, |f| warmup_samples(f.phi(), cap));
            fine.div_ceil(k)
        }
    };

    // Time domain: warm-up, then exactly one period of the periodic road.
    let names = model.dof_names();
    let dofs = model.len();
    let roles = model.roles();
    let mut metrics = Metrics::new(dofs, warmup);
    let mut weighted_metrics = choice
        .curve
        .map(|_| WeightedMetrics::new(dofs, warmup, fs).expect("fs checked > 0"));
    let mut welch: Option<Vec<Welch>> = args.psd_out.as_ref().map(|_| {
        (0..=dofs)
            .map(|_| Welch::new(fs, args.welch_segment).expect("segment length checked"))
            .collect()
    });
    let mut measure = |index: usize, road_m: f64, values: &[f64]| {
        if let Some(m) = weighted_metrics.as_mut() {
            m.observe(index, values);
        }
        if index >= warmup {
            if let Some(w) = welch.as_mut() {
                w[0].push(road_m);
                for (d, &a) in values.iter().enumerate() {
                    w[d + 1].push(a);
                }
            }
        }
    };
    let fine_road = (0..sim.simulation_samples(warmup + n)).map(|j| road.sample(j));
    match (choice.curve, choice.method) {
        (Some(curve), WeightingMethod::Fft) => {
            // Weight exactly one period of the steady state, circularly.
            let mut road_m = Vec::with_capacity(n);
            let mut acc: Vec<Vec<f64>> = vec![Vec::with_capacity(n); dofs];
            sim.simulate(fine_road, |s, _| {
                metrics.observe(&s);
                if s.index >= warmup {
                    road_m.push(s.road_m);
                    for (d, &a) in s.acceleration_m_s2.iter().enumerate() {
                        acc[d].push(a);
                    }
                }
            });
            let w = Weighting::new(curve);
            let weighted: Vec<Vec<f64>> = acc
                .iter()
                .map(|series| weight_fft(series, fs, &w, Extension::Periodic))
                .collect::<Result<_, _>>()
                .map_err(|e| CliError::failure(format!("--weighting-method fft: {e}")))?;
            let mut aw = vec![0.0; dofs];
            for (i, &y) in road_m.iter().enumerate() {
                for d in 0..dofs {
                    aw[d] = weighted[d][i];
                }
                measure(warmup + i, y, &aw);
            }
        }
        _ => {
            sim.simulate(fine_road, |s: Sample<'_>, w| {
                metrics.observe(&s);
                measure(s.index, s.road_m, w.unwrap_or(s.acceleration_m_s2));
            });
        }
    }
    let time = metrics
        .summary(fs, roles)
        .ok_or_else(|| CliError::failure("ride crosscheck: empty measurement window"))?;
    let time_weighted = weighted_metrics.as_ref().and_then(|m| m.summary(roles));
    let time_rms: &[f64] = time_weighted
        .as_ref()
        .map_or(&time.rms_m_s2, |w| &w.rms_m_s2);

    // Frequency domain over the same band, with the same weighting.
    let mut spectral_plan = SpectralPlan::new(&model)
        .map_err(|e| CliError::input(format!("model {}: {e}", model.name())))?;
    let options = SpectralOptions {
        band: Band::Hz {
            f1_hz: f1,
            f2_hz: f2,
        },
        rel_tol: 1e-10,
        weighting: choice.curve,
        ..SpectralOptions::default()
    };
    let spectral = spectral_plan
        .evaluate(&temporal, &options)
        .map_err(|e| CliError::failure(e.to_string()))?;

    // Prediction of the time RMS: the analytic H at the record's harmonics, with the model's hold
    // at the simulation rate and the weighting as the time side applies it (the discrete filter's
    // own response, or W itself for the FFT).
    let continuous = choice.curve.map(Weighting::new);
    let weight_sq = |f: f64| -> f64 {
        match (sim.filter(), &continuous) {
            (Some(filter), _) => filter.discrete_response(f).norm_sqr(),
            (None, Some(w)) => w.magnitude_squared(f),
            (None, None) => 1.0,
        }
    };
    let mut predicted_ms = vec![0.0; dofs];
    let mut psd_buf = vec![0.0; dofs];
    for h in road.harmonics() {
        let f = h.frequency_hz;
        spectral_plan.acceleration_psd(&temporal, f, &mut psd_buf);
        let gy = temporal.displacement_m2_hz(f);
        let x = f / fine_fs;
        let kernel = match hold {
            Hold::Foh => sinc(x) * sinc(x),
            Hold::Zoh => sinc(x),
        };
        let w2 = weight_sq(f);
        for d in 0..dofs {
            predicted_ms[d] +=
                psd_buf[d] / gy * kernel * kernel * w2 * h.amplitude_m * h.amplitude_m / 2.0;
        }
    }
    let predicted: Vec<f64> = predicted_ms.iter().map(|m| m.sqrt()).collect();
    let rel: Vec<f64> = (0..dofs)
        .map(|d| (time_rms[d] - spectral.rms_m_s2[d]) / spectral.rms_m_s2[d])
        .collect();
    let time_seat = ratio(time_rms, roles.seat_surface, roles.seat_base);
    let time_stht = ratio(time_rms, roles.head, roles.seat_surface);
    let seat_pct = choice.curve.map(|_| {
        (
            seat_percent(&model, &spectral.rms_m_s2),
            seat_percent(&model, time_rms),
        )
    });
    ensure_finite(
        "ride crosscheck",
        time_rms
            .iter()
            .chain(&spectral.rms_m_s2)
            .chain(&predicted)
            .chain(&rel)
            .copied()
            .chain(time_seat)
            .chain(time_stht)
            .chain(
                seat_pct
                    .into_iter()
                    .flat_map(|(a, b)| a.into_iter().chain(b)),
            ),
    )?;

    if let (Some(path), Some(welch)) = (&psd_out, &welch) {
        let estimates: Vec<_> = welch.iter().map(Welch::finish).collect();
        let mut file = path.create()?;
        let mut csv = String::from("frequency_hz,in_band,welch_road_m2_hz,analytic_road_m2_hz");
        for d in &names {
            let _ = write!(csv, ",welch_{d}_m2_s4_hz,analytic_{d}_m2_s4_hz");
        }
        csv.push('\n');
        for (i, &f) in estimates[0].frequency_hz.iter().enumerate().skip(1) {
            let in_band = f >= f1 && f <= f2;
            let (gy, analytic) = if in_band {
                spectral_plan.acceleration_psd(&temporal, f, &mut psd_buf);
                let w2 = continuous.as_ref().map_or(1.0, |w| w.magnitude_squared(f));
                (
                    temporal.displacement_m2_hz(f),
                    psd_buf.iter().map(|p| p * w2).collect(),
                )
            } else {
                (0.0, vec![0.0; dofs])
            };
            let row: Vec<f64> = std::iter::once(estimates[0].density[i])
                .chain([gy])
                .chain((0..dofs).flat_map(|d| [estimates[d + 1].density[i], analytic[d]]))
                .collect();
            ensure_finite("--psd-out", row.iter().copied())?;
            let _ = write!(csv, "{},{}", Num(f), u8::from(in_band));
            for v in row {
                let _ = write!(csv, ",{}", Num(v));
            }
            csv.push('\n');
            file.write_all(csv.as_bytes()).map_err(|e| file.error(e))?;
            csv.clear();
        }
        file.commit()?;
    }

    let weighting_text = match (choice.curve, choice.method) {
        (None, _) => "unweighted".to_string(),
        (Some(c), WeightingMethod::Filter) => format!(
            "both sides {c}-weighted: the spectral PSD times |W|^2, the time series through the exact \
             FOH discretisation of W at {fine_fs} Hz"
        ),
        (Some(c), WeightingMethod::Fft) => format!(
            "both sides {c}-weighted: the spectral PSD times |W|^2, the measured period weighted by \
             FFT (circular, exact for the periodic record)"
        ),
    };
    let matching = format!(
        "road synthesised over the spatial band [{:.6}, {:.6}] cycles/m = [f1/v, f2/v], i.e. the temporal band \
         [{f1}, {f2}] Hz of the spectral RMS; the road is periodic with the record (harmonics every {:.6} Hz), \
         the first {:.3} s (warm-up on the same road) are discarded and exactly one period of the steady \
         state is measured; simulated at {fine_fs} Hz ({k} x fs), the {} hold attenuates a harmonic at f by {} \
         (at f2: {:.4}); {weighting_text}",
        f1 / v,
        f2 / v,
        1.0 / (n as f64 / fs),
        warmup as f64 / fs,
        hold.name(),
        if hold == Hold::Foh { "sinc^2(f/(K fs))" } else { "sinc(f/(K fs))" },
        match hold {
            Hold::Foh => sinc(f2 / fine_fs).powi(2),
            Hold::Zoh => sinc(f2 / fine_fs),
        }
    );
    let worst = rel.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    let curve_name = choice.curve.map_or("none", |c| c.name());
    match args.format {
        Format::Json => {
            let mut d = Map::new();
            for (i, name) in names.iter().enumerate() {
                d.insert(
                    name.to_string(),
                    json!({
                        "spectral_rms": spectral.rms_m_s2[i],
                        "time_rms": time_rms[i],
                        "relative_difference": rel[i],
                        "predicted_time_rms": predicted[i],
                        "relative_difference_to_prediction": (time_rms[i] - predicted[i]) / predicted[i],
                    }),
                );
            }
            let mut out = json!({
                "model": model.name(),
                "road": road_json(&temporal),
                "band_hz": [f1, f2],
                "spatial_band_cycles_per_m": [f1 / v, f2 / v],
                "band_matching": matching,
                "hold": hold.name(),
                "fs_hz": fs,
                "oversample": k,
                "simulation_fs_hz": fine_fs,
                "weighting": curve_name,
                "weighting_method": choice.curve.map(|_| choice.method.name()),
                "warnings": warnings,
                "duration_s": n as f64 / fs,
                "samples": n,
                "warmup_s": warmup as f64 / fs,
                "seed": args.seed,
                "amplitudes": format!("{:?}", args.amplitudes).to_lowercase(),
                "harmonics": road.harmonics().len(),
                "road_rms_m": {"spectral": road.band_mean_square_m2().sqrt(), "time": time.road_rms_m},
                "dofs": d,
                "seat": {"spectral": json_opt(spectral.seat), "time": json_opt(time_seat)},
                "stht": {"spectral": json_opt(spectral.stht), "time": json_opt(time_stht)},
                "max_abs_relative_difference": worst,
            });
            if let (Some(curve), Some((sp, tp))) = (choice.curve, seat_pct) {
                let o = out.as_object_mut().expect("object");
                o.insert(
                    "seat_percent".into(),
                    json!({"spectral": json_opt(sp), "time": json_opt(tp)}),
                );
                o.insert(
                    "comfort".into(),
                    json!({
                        "spectral": comfort_json(&model, &spectral.rms_m_s2, curve).unwrap_or(Value::Null),
                        "time": comfort_json(&model, time_rms, curve).unwrap_or(Value::Null),
                    }),
                );
            }
            print_json(&out)?;
        }
        Format::Table => {
            crate::outln!("model {}; {matching}", model.name());
            crate::outln!(
                "{:>4} {:>14} {:>14} {:>10} {:>14} {:>10}   weighting {curve_name}",
                "dof",
                "spectral RMS",
                "time RMS",
                "rel diff",
                "predicted",
                "vs pred"
            );
            for (i, name) in names.iter().enumerate() {
                crate::outln!(
                    "{name:>4} {:>14.6} {:>14.6} {:>+10.2e} {:>14.6} {:>+10.2e}",
                    spectral.rms_m_s2[i],
                    time_rms[i],
                    rel[i],
                    predicted[i],
                    (time_rms[i] - predicted[i]) / predicted[i]
                );
            }
            if let (Some(a), Some(b)) = (spectral.seat, time_seat) {
                crate::outln!("SEAT spectral {a:.6}  time {b:.6}");
            }
            if let (Some(a), Some(b)) = (spectral.stht, time_stht) {
                crate::outln!("STHT spectral {a:.6}  time {b:.6}");
            }
            if let Some((Some(a), Some(b))) = seat_pct {
                crate::outln!("SEAT% ({curve_name}-weighted) spectral {a:.3} %  time {b:.3} %");
            }
            crate::outln!("max |relative difference| = {worst:.3e}");
        }
    }
    Ok(())
}
