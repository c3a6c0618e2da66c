//! Responses beyond acceleration in the time domain (issue 13): suspension working space, tire
//! deflection and load, seat travel, absolute velocities and displacements.
//!
//! A [`ride_model::Response`] is an output row `r = c·x + d·y + e·ẏ` over the state
//! `x = [q; q̇ − M⁻¹ b_c y]` ([`ride_model::Response::output`]). [`ResponseOutputs`] evaluates the
//! rows on every [`Sample`] the simulation hands out, with the same road velocity `ẏ_k` the
//! accelerations use (the FOH slope, 0 for ZOH): so a response is held exactly as the
//! accelerations are, and an acceleration response is the acceleration output itself.
//! [`ResponseMetrics`] accumulates max, min and RMS over the metrics window.
use ride_model::{InputsOutput, Model, Output, Response};

use crate::{ContactSample, Sample};

/// The output rows of some responses of one model.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseOutputs {
    rows: Vec<Output>,
}

impl ResponseOutputs {
    /// The rows of `responses` (resolved on `model`) at `model`'s parameter values.
    pub fn new(model: &Model, responses: &[Response]) -> Self {
        let ss = model.state_space();
        ResponseOutputs {
            rows: responses.iter().map(|r| r.output(model, &ss)).collect(),
        }
    }

    /// Number of responses.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True without responses.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Every response at the sample, into `out` (one value per response).
    ///
    /// # Panics
    /// If the sample carries no state (a replayed record) while there are responses.
    #[inline]
    pub fn evaluate(&self, s: &Sample<'_>, out: &mut [f64]) {
        for (o, row) in out.iter_mut().zip(&self.rows) {
            assert_eq!(s.state.len(), row.c.len(), "a sample with its state");
            *o = row.evaluate(s.state, s.road_m, s.road_velocity_m_s);
        }
    }
}

/// The output rows of some responses of a model with several road contacts, over the state of
/// [`crate::InputsDiscretised`] ([`Response::inputs_output`]): each contact's road enters its own
/// feed-through, held as the accelerations are.
#[derive(Debug, Clone, PartialEq)]
pub struct InputsResponseOutputs {
    rows: Vec<InputsOutput>,
}

impl InputsResponseOutputs {
    /// The rows of `responses` (resolved on `model`) at `model`'s parameter values.
    pub fn new(model: &Model, responses: &[Response]) -> Self {
        let ss = model.inputs_state_space();
        InputsResponseOutputs {
            rows: responses
                .iter()
                .map(|r| r.inputs_output(model, &ss))
                .collect(),
        }
    }

    /// Every response at the sample `s` with the contacts' roads `c`, into `out`.
    #[inline]
    pub fn evaluate(&self, s: &Sample<'_>, c: &ContactSample<'_>, out: &mut [f64]) {
        for (o, row) in out.iter_mut().zip(&self.rows) {
            *o = row.evaluate(s.state, c.road_m, c.road_velocity_m_s);
        }
    }
}

/// Streaming max, min and mean square of every response over the samples with index ≥ `start`.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseMetrics {
    start: usize,
    count: usize,
    max: Vec<f64>,
    min: Vec<f64>,
    sum_sq: Vec<f64>,
}

/// The metrics of a window, one value per response in its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseSummary {
    /// Largest value.
    pub max: Vec<f64>,
    /// Smallest value.
    pub min: Vec<f64>,
    /// RMS.
    pub rms: Vec<f64>,
}

impl ResponseMetrics {
    /// Accumulators for `responses` responses that ignore samples with index < `start`.
    pub fn new(responses: usize, start: usize) -> Self {
        ResponseMetrics {
            start,
            count: 0,
            max: vec![f64::NEG_INFINITY; responses],
            min: vec![f64::INFINITY; responses],
            sum_sq: vec![0.0; responses],
        }
    }

    /// Adds the responses of sample `index`.
    #[inline]
    pub fn observe(&mut self, index: usize, values: &[f64]) {
        if index < self.start {
            return;
        }
        self.count += 1;
        for (((&v, max), min), s2) in values
            .iter()
            .zip(&mut self.max)
            .zip(&mut self.min)
            .zip(&mut self.sum_sq)
        {
            *max = max.max(v);
            *min = min.min(v);
            *s2 += v * v;
        }
    }

    /// The summary; `None` when the window is empty.
    pub fn summary(&self) -> Option<ResponseSummary> {
        if self.count == 0 {
            return None;
        }
        let n = self.count as f64;
        Some(ResponseSummary {
            max: self.max.clone(),
            min: self.min.clone(),
            rms: self.sum_sq.iter().map(|s| (s / n).sqrt()).collect(),
        })
    }
}
