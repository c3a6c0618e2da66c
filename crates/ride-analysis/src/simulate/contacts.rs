//! The road under every contact of a vehicle (a model with several road contacts, issue 18).
//!
//! Every contact samples the same road at its own position: `y_i(t) = y(v·t + x_i)`, `x_i` forward
//! of the vehicle reference. A synthesised road and a sine are functions of `v·t + x_i` (the road
//! of contact `i` is advanced by `x_i/v`; a synthesised one exactly, by the phases of its
//! harmonics, [`ride_time::RandomRoad::synthesise_contacts`]); an obstacle and a measured profile
//! are met by the front-most contact at the delay and by a contact at `x_i` a lag
//! `(x_front − x_i)/v` later. With two tracks (contacts at two lateral offsets) the synthesised
//! road of the second track has the track coherence to the first; an obstacle and a sine are the
//! same on both tracks; a measured profile takes one height column per track.
use ride_freq::Coherence;
use ride_model::Model;
use ride_time::{ContactPlacement, Excitation, Passage, Profile, RandomRoad};
use serde::Serialize;

use crate::error::{AnalysisError, Result};
use crate::message::Phrase;

/// Each contact's track: the index of its `Y` among the distinct `Y`s in order of first
/// appearance (as [`ride_freq::InputsPlan`] numbers them).
pub fn tracks(model: &Model) -> Vec<usize> {
    let mut ys: Vec<f64> = Vec::new();
    model
        .contacts()
        .iter()
        .map(|c| match ys.iter().position(|y| *y == c.y_m) {
            Some(t) => t,
            None => {
                ys.push(c.y_m);
                ys.len() - 1
            }
        })
        .collect()
}

/// The track on the left (the larger `Y`): the one a profile's first height column is.
pub fn left_track(model: &Model) -> usize {
    let t = tracks(model);
    let c = model.contacts();
    let left = (0..c.len()).max_by(|&a, &b| c[a].y_m.total_cmp(&c[b].y_m));
    left.map_or(0, |i| t[i])
}

/// `x_front − x_rear` of `model`'s contacts, m.
pub fn spread_m(model: &Model) -> f64 {
    let xs = model.contacts().iter().map(|c| c.x_m);
    let front = xs.clone().fold(f64::NEG_INFINITY, f64::max);
    let rear = xs.fold(f64::INFINITY, f64::min);
    front - rear
}

/// One contact as the reports describe it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactReport {
    /// `X`, m forward of the vehicle reference.
    pub x_m: f64,
    /// `Y`, m to the left.
    pub y_m: f64,
    /// Its track (0 or 1).
    pub track: usize,
    /// How much later than the front-most contact it meets a feature of the road, s.
    pub lag_s: f64,
}

/// The contacts of `model` at speed `v`.
pub fn contact_reports(model: &Model, speed_m_s: f64) -> Vec<ContactReport> {
    let front = model
        .contacts()
        .iter()
        .map(|c| c.x_m)
        .fold(f64::NEG_INFINITY, f64::max);
    let t = tracks(model);
    model
        .contacts()
        .iter()
        .zip(t)
        .map(|(c, track)| ContactReport {
            x_m: c.x_m,
            y_m: c.y_m,
            track,
            lag_s: (front - c.x_m) / speed_m_s,
        })
        .collect()
}

/// The road of every contact, sampled together.
#[derive(Debug, Clone)]
pub struct ContactRoads {
    excitations: Vec<Excitation>,
}

impl ContactRoads {
    /// The roads of `model`'s contacts for `excitation` at `speed_m_s`; `second` is the profile
    /// of the right track (a measured profile on two tracks), `coherence` relates the synthesised
    /// tracks.
    pub fn new(
        model: &Model,
        excitation: &Excitation,
        speed_m_s: f64,
        coherence: &Coherence,
        second: Option<&Profile>,
    ) -> Result<Self> {
        let reports = contact_reports(model, speed_m_s);
        let left = left_track(model);
        let shifted = |p: &Passage, lag: f64| {
            Passage::new(p.speed_m_s(), p.delay_s() + lag)
                .map_err(|e| AnalysisError::failed(format!("the passage of a contact: {e}")))
        };
        let excitations = match excitation {
            Excitation::Random(r) => {
                let placements: Vec<ContactPlacement> = model
                    .contacts()
                    .iter()
                    .zip(&reports)
                    .map(|(c, rep)| ContactPlacement {
                        advance_s: c.x_m / speed_m_s,
                        track: rep.track,
                    })
                    .collect();
                RandomRoad::synthesise_contacts(
                    r.spec(),
                    r.fs_hz(),
                    r.samples().len(),
                    &placements,
                    &|n| coherence.at(n),
                )
                .map_err(|e| AnalysisError::failed(format!("the roads of the contacts: {e}")))?
                .into_iter()
                .map(Excitation::Random)
                .collect()
            }
            _ => {
                let mut v = Vec::with_capacity(reports.len());
                for (c, rep) in model.contacts().iter().zip(&reports) {
                    v.push(match excitation {
                        Excitation::Trapezoid(s, p) => {
                            Excitation::Trapezoid(*s, shifted(p, rep.lag_s)?)
                        }
                        Excitation::HalfSine(s, p) => {
                            Excitation::HalfSine(*s, shifted(p, rep.lag_s)?)
                        }
                        Excitation::Sine(s) => Excitation::Sine(s.advanced(c.x_m / speed_m_s)),
                        Excitation::Profile(prof, p) => {
                            let prof = match second {
                                Some(right) if rep.track != left => right.clone(),
                                _ => prof.clone(),
                            };
                            Excitation::Profile(prof, shifted(p, rep.lag_s)?)
                        }
                        Excitation::Random(_) => unreachable!("handled above"),
                    });
                }
                v
            }
        };
        Ok(ContactRoads { excitations })
    }

    /// Writes every contact's road at sample `k` (rate `fs_hz`) into `y`.
    pub fn fill(&self, k: usize, fs_hz: f64, y: &mut [f64]) {
        for (y, e) in y.iter_mut().zip(&self.excitations) {
            *y = e.sample(k, fs_hz);
        }
    }

    /// The excitation of each contact.
    pub fn excitations(&self) -> &[Excitation] {
        &self.excitations
    }
}

/// Refuses an obstacle or profile that the rear-most contact meets only after the record ends.
pub fn check_rear(delay_s: f64, lag_s: f64, duration_s: f64, speed_kmh: f64) -> Result<()> {
    let rear = delay_s + lag_s;
    if rear >= duration_s {
        return Err(AnalysisError::rule(
            "speed_kmh",
            crate::show(speed_kmh),
            Phrase::text(format!(
                "the rear-most contact meets the input at {rear:.4} s (the ",
            ))
            .and("delay_s")
            .then(format!(
                " {delay_s} s plus {lag_s:.4} s behind the front contact), after the record ends ("
            ))
            .and("duration_s")
            .then(format!(
                " {duration_s} s); lengthen the record or drive faster"
            )),
        ));
    }
    Ok(())
}
