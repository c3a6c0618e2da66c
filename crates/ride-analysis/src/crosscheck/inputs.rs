//! The cross-check of a vehicle (several road contacts): the time side steps one input per
//! contact over the contacts' roads ([`ride_time::RandomRoad::synthesise_contacts`]: each advanced
//! by `x_i/v`, the second track with the track coherence), the spectral side is the multi-input
//! quadrature ([`InputsPlan`]) with the same coherence.
//!
//! The prediction of the time RMS is that of the record itself: per harmonic `k` the acceleration
//! `−ω_k² Σ_i H_di(jω_k)·a_ik` of every DOF from the contacts' complex amplitudes `a_ik`, with the
//! hold's attenuation at the simulation rate (its images left out) and the weighting as the time
//! side applies it. It contains the quadrature part of the two tracks' cross-spectrum that the
//! expected cross-PSD `c·G` does not (it averages out over the harmonics), so that time against
//! prediction isolates the time domain's own arithmetic.
use num_complex::Complex64 as C64;
use ride_freq::{Coherence, InputsPlan};
use ride_iso::Weighting;
use ride_model::{Model, Response};
use ride_time::{
    ContactPlacement, Hold, InputsResponseOutputs, InputsSimulation, RandomRoad, WeightingFilter,
};

use super::predict::{hold_kernel, SampledRms};
use crate::error::{AnalysisError, Result};
use crate::simulate::contacts;

/// The several-input side of a cross-check.
#[derive(Debug)]
pub(super) struct CrossInputs {
    pub sim: InputsSimulation,
    pub roads: Vec<RandomRoad>,
    pub plan: InputsPlan,
    pub coherence: Coherence,
    pub reports: Vec<contacts::ContactReport>,
    /// The responses' output rows over the several-input state.
    pub outputs: InputsResponseOutputs,
    /// Per harmonic and DOF, the continuous mean square `|−ω² Σ_i H_di a_i|²/2` (harmonic-major).
    contributions: Vec<f64>,
}

impl CrossInputs {
    pub fn new(
        model: &Model,
        road: &RandomRoad,
        sim: InputsSimulation,
        coherence: Coherence,
        responses: &[Response],
    ) -> Result<Self> {
        let v = road.spec().speed_m_s;
        let tracks = contacts::tracks(model);
        let placements: Vec<ContactPlacement> = model
            .contacts()
            .iter()
            .zip(&tracks)
            .map(|(c, t)| ContactPlacement {
                advance_s: c.x_m / v,
                track: *t,
            })
            .collect();
        let roads = RandomRoad::synthesise_contacts(
            road.spec(),
            road.fs_hz(),
            road.samples().len(),
            &placements,
            &|n| coherence.at(n),
        )
        .map_err(|e| AnalysisError::failed(format!("the roads of the contacts: {e}")))?;
        let plan =
            InputsPlan::new(model, responses).map_err(|e| AnalysisError::freq(model.name(), e))?;
        let contributions = contributions(&plan, &roads);
        Ok(CrossInputs {
            sim,
            roads,
            plan,
            coherence,
            reports: contacts::contact_reports(model, v),
            outputs: InputsResponseOutputs::new(model, responses),
            contributions,
        })
    }

    /// Writes every contact's road sample `k` into `y`.
    pub fn fill(&self, k: usize, y: &mut [f64]) {
        for (y, r) in y.iter_mut().zip(&self.roads) {
            *y = r.sample(k);
        }
    }

    /// The predicted time RMS at the simulation rate `fine_fs` with `hold`, weighted by
    /// `weight_sq(f)`.
    pub fn predicted(&self, fine_fs: f64, hold: Hold, weight_sq: &dyn Fn(f64) -> f64) -> Vec<f64> {
        let dofs = self.plan.dofs();
        let mut ms = vec![0.0; dofs];
        for (h, row) in self.roads[0]
            .harmonics()
            .iter()
            .zip(self.contributions.chunks(dofs))
        {
            let f = h.frequency_hz;
            let g = match fine_fs.is_finite() {
                true => hold_kernel(hold, f / fine_fs),
                false => 1.0,
            };
            let w = g * g * weight_sq(f);
            for (m, c) in ms.iter_mut().zip(row) {
                *m += w * c;
            }
        }
        ms.iter().map(|m| m.sqrt()).collect()
    }

    /// The sampled prediction (hold, no images) against the continuous one, and the lowest rate
    /// `K·fs` (`K` up to [`ride_time::MAX_OVERSAMPLE`]) that keeps every DOF within `tolerance`.
    pub fn sampled(
        &self,
        fs: f64,
        fine_fs: f64,
        hold: Hold,
        filter: Option<&WeightingFilter>,
        continuous: Option<&Weighting>,
        tolerance: f64,
    ) -> (SampledRms, Option<f64>) {
        let cont = |f: f64| continuous.map_or(1.0, |w| w.magnitude_squared(f));
        let time_w = |f: f64| filter.map_or(cont(f), |w| w.discrete_response(f).norm_sqr());
        let sampled = SampledRms {
            time: self.predicted(fine_fs, hold, &time_w),
            continuous: self.predicted(f64::INFINITY, hold, &cont),
        };
        let within = (1..=ride_time::MAX_OVERSAMPLE)
            .map(|k| fs * k as f64)
            .filter(|r| *r >= fine_fs)
            .find(|&r| {
                let t = self.predicted(r, hold, &cont);
                t.iter()
                    .zip(&sampled.continuous)
                    .all(|(t, c)| (t / c - 1.0).abs() <= tolerance)
            });
        (sampled, within)
    }
}

/// `|−ω² Σ_i H_di(jω) a_i|²/2` per harmonic (of the first road's list, which every contact's road
/// shares) and DOF.
fn contributions(plan: &InputsPlan, roads: &[RandomRoad]) -> Vec<f64> {
    let (n, m) = (plan.dofs(), plan.contacts());
    let weights = plan.contact_weights();
    let mut h = vec![C64::new(0.0, 0.0); n * m];
    let mut scratch = plan.scratch();
    let mut out = Vec::with_capacity(roads[0].harmonics().len() * n);
    for (k, hk) in roads[0].harmonics().iter().enumerate() {
        let omega = 2.0 * std::f64::consts::PI * hk.frequency_hz;
        if !plan.solve(omega, &weights, &mut h, &mut scratch) {
            out.extend(std::iter::repeat_n(f64::NAN, n));
            continue;
        }
        for d in 0..n {
            let mut acc = C64::new(0.0, 0.0);
            for (c, r) in roads.iter().enumerate() {
                let a = r.harmonics()[k];
                acc += h[c * n + d] * C64::from_polar(a.amplitude_m, a.phase_rad);
            }
            out.push(omega.powi(4) * acc.norm_sqr() / 2.0);
        }
    }
    out
}
