//! `ride simulate` as a study analysis: the validated flags, evaluated for any model.
use ride_model::Model;
use ride_time::{
    Excitation, Metrics, Sample, SimulationOptions, Summary, WeightedMetrics, WeightedSimulation,
    WeightedSummary,
};

use crate::cmd::simulate::{
    build_excitation, check_passage, non_negative, samples, weighting_choice, SimulateArgs,
    WeightingMethod, MAX_STEPS,
};
use crate::common::{positive, sampling_rate, CliError, CliResult};

/// The excitation and sampling of a `ride simulate` request, built once for a whole study.
#[derive(Debug)]
pub struct SimulateRequest {
    options: SimulationOptions,
    excitation: Excitation,
    samples: usize,
    start: usize,
}

impl SimulateRequest {
    /// Validates the flags exactly as `ride simulate` does.
    pub fn new(args: &SimulateArgs) -> CliResult<Self> {
        if let Some(out) = &args.out {
            return Err(CliError::input(format!(
                "--out {}: a study's simulate analysis writes no time series; give --out to the study",
                out.display()
            )));
        }
        let fs = sampling_rate(args.fs)?;
        let choice =
            weighting_choice(&args.weighting, args.weighting_method, &args.oversample, fs)?;
        if choice.curve.is_some() && choice.method == WeightingMethod::Fft {
            return Err(CliError::input(
                "--weighting-method fft: studies weight with the discretised filters; use --weighting-method filter",
            ));
        }
        let k = choice.oversample;
        let (excitation, description, default_duration) = build_excitation(args, fs, k)?;
        let duration = positive("--duration", args.duration.unwrap_or(default_duration), "s")?;
        let n = samples(duration, fs)?;
        if (n as f64) * (k as f64) > MAX_STEPS as f64 {
            return Err(CliError::input(format!(
                "--oversample {k}: --duration {duration} s at {} Hz needs {} samples; at most {MAX_STEPS:.1e}",
                k as f64 * fs,
                n * k
            )));
        }
        check_passage(&description, duration)?;
        let settle = non_negative("--settle", args.settle, "s")?;
        let start = (settle * fs).ceil() as usize;
        if start >= n {
            return Err(CliError::input(format!(
                "--settle {settle}: must be less than --duration {duration} s, or no sample is left for the metrics"
            )));
        }
        Ok(SimulateRequest {
            options: SimulationOptions {
                fs_hz: fs,
                hold: args.hold.hold(),
                oversample: k,
                weighting: choice.curve,
            },
            excitation,
            samples: n,
            start,
        })
    }

    /// `max_<dof>`, `rms_<dof>` for every DOF, then `seat`, `stht`; with a weighting also
    /// `weighted_rms_<dof>` and `seat_percent`.
    pub fn metric_names(&self, model: &Model) -> Vec<String> {
        let dofs = model.dof_names();
        let mut v: Vec<String> = dofs.iter().map(|d| format!("max_{d}")).collect();
        v.extend(dofs.iter().map(|d| format!("rms_{d}")));
        let r = model.roles();
        if r.seat_surface.is_some() && r.seat_base.is_some() {
            v.push("seat".into());
        }
        if r.head.is_some() && r.seat_surface.is_some() {
            v.push("stht".into());
        }
        if self.options.weighting.is_some() {
            v.extend(dofs.iter().map(|d| format!("weighted_rms_{d}")));
            if r.seat_surface.is_some() && r.seat_base.is_some() {
                v.push("seat_percent".into());
            }
        }
        v
    }

    /// The output sampling rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.options.fs_hz
    }

    /// The recorded series of `model`: road displacement (m) and every DOF's acceleration (m/s²,
    /// DOF-major), at the output rate.
    pub fn series(&self, model: &Model) -> Result<(Vec<f64>, Vec<Vec<f64>>), String> {
        let mut road = Vec::with_capacity(self.samples);
        let mut acc = vec![Vec::with_capacity(self.samples); model.len()];
        self.simulate(model, |s, _| {
            road.push(s.road_m);
            for (d, a) in s.acceleration_m_s2.iter().enumerate() {
                acc[d].push(*a);
            }
        })?;
        Ok((road, acc))
    }

    /// Discretises `model` and hands every output sample (and its weighted accelerations) to `sink`.
    fn simulate(
        &self,
        model: &Model,
        sink: impl FnMut(Sample<'_>, Option<&[f64]>),
    ) -> Result<(), String> {
        let sim = WeightedSimulation::new(model, &self.options).map_err(|e| e.to_string())?;
        let road = self
            .excitation
            .samples(sim.simulation_fs_hz(), sim.simulation_samples(self.samples));
        sim.simulate(road, sink);
        Ok(())
    }

    /// The unweighted and (with a weighting) weighted summaries of `model`'s response.
    pub fn summaries(&self, model: &Model) -> Result<(Summary, Option<WeightedSummary>), String> {
        let dofs = model.len();
        let fs = self.options.fs_hz;
        let mut metrics = Metrics::new(dofs, self.start);
        let mut weighted = self
            .options
            .weighting
            .map(|_| WeightedMetrics::new(dofs, self.start, fs).map_err(|e| e.to_string()))
            .transpose()?;
        self.simulate(model, |s, w| {
            metrics.observe(&s);
            if let (Some(m), Some(w)) = (weighted.as_mut(), w) {
                m.observe(s.index, w);
            }
        })?;
        let roles = model.roles();
        let s = metrics.summary(fs, roles).ok_or("empty metrics window")?;
        let w = match &weighted {
            Some(m) => Some(m.summary(roles).ok_or("empty metrics window")?),
            None => None,
        };
        Ok((s, w))
    }

    /// Simulates `model` and returns the metrics named by [`SimulateRequest::metric_names`].
    pub fn metrics(&self, model: &Model) -> Result<Vec<f64>, String> {
        let (s, w) = self.summaries(model)?;
        let roles = model.roles();
        let mut v = s.max_m_s2.clone();
        v.extend(&s.rms_m_s2);
        let has_seat = roles.seat_surface.is_some() && roles.seat_base.is_some();
        let has_stht = roles.head.is_some() && roles.seat_surface.is_some();
        if has_seat {
            v.push(
                s.seat
                    .ok_or("SEAT undefined: the seat base does not move")?,
            );
        }
        if has_stht {
            v.push(
                s.stht
                    .ok_or("STHT undefined: the seat surface does not move")?,
            );
        }
        if let Some(w) = &w {
            v.extend(&w.rms_m_s2);
            if has_seat {
                v.push(
                    w.seat_percent
                        .ok_or("SEAT% undefined: the seat base does not move")?,
                );
            }
        }
        if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
            return Err(format!(
                "a metric is not finite ({bad}) for model {}",
                model.name()
            ));
        }
        Ok(v)
    }
}
