//! Which sine frequencies give the paper's periodic head RMS: the steady-state RMS of a sine of
//! amplitude `A`, `|H_h(jω)|·ω²·A/√2`, against frequency, its crossings of the target located by
//! bisection, with SEAT = `|H_st/H_cf|` and STHT = `|H_h/H_st|` there. One response plan serves
//! every evaluation.
use num_complex::Complex64 as C64;
use ride_freq::{FrequencyGrid, Method, ResponsePlan};
use ride_model::Model;

use crate::error::{AnalysisError, Result};

/// A frequency whose steady-state head RMS equals the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineRoot {
    /// The frequency, Hz.
    pub frequency_hz: f64,
    /// The head RMS there, m/s².
    pub head_rms_m_s2: f64,
    /// SEAT there.
    pub seat: f64,
    /// STHT there.
    pub stht: f64,
}

/// The roots and where STHT exceeds 1.
#[derive(Debug, Clone, PartialEq)]
pub struct SineSearch {
    /// Every crossing of the target, ascending.
    pub roots: Vec<SineRoot>,
    /// The grid frequencies where STHT > 1 (first, last), if any.
    pub stht_above_one_hz: Option<(f64, f64)>,
}

/// Steady-state head RMS, SEAT and STHT of a sine at `f`.
struct Steady {
    plan: ResponsePlan,
    out: Vec<C64>,
    dofs: (usize, usize, usize),
    amplitude_m: f64,
}

impl Steady {
    fn at(&mut self, f: f64) -> Result<(f64, f64, f64)> {
        let w = 2.0 * std::f64::consts::PI * f;
        self.plan
            .evaluate(&[f], &mut self.out)
            .map_err(AnalysisError::Freq)?;
        let (h, st, cf) = self.dofs;
        let (hh, hs, hc) = (self.out[h].norm(), self.out[st].norm(), self.out[cf].norm());
        Ok((
            hh * w * w * self.amplitude_m / 2f64.sqrt(),
            hs / hc,
            hh / hs,
        ))
    }
}

/// Searches `[fmin, fmax]` on `points` log-spaced frequencies for a head RMS of `target` under a
/// sine of `amplitude_m` (model DOFs `h`, `st`, `cf`; 60 bisections per crossing).
pub fn sine_roots(
    model: &Model,
    amplitude_m: f64,
    target_m_s2: f64,
    (fmin, fmax, points): (f64, f64, usize),
) -> Result<SineSearch> {
    let need = |d: &str| {
        model
            .dof_index(d)
            .ok_or_else(|| AnalysisError::failed(format!("the sine search needs DOF {d}")))
    };
    let mut steady = Steady {
        plan: ResponsePlan::new(model, Method::Direct).map_err(AnalysisError::Freq)?,
        out: vec![C64::new(0.0, 0.0); model.len()],
        dofs: (need("h")?, need("st")?, need("cf")?),
        amplitude_m,
    };
    let grid = FrequencyGrid::log(fmin, fmax, points);
    let mut roots = Vec::new();
    for w in grid.0.windows(2) {
        let (a, b) = (
            steady.at(w[0])?.0 - target_m_s2,
            steady.at(w[1])?.0 - target_m_s2,
        );
        if a == 0.0 || a.signum() != b.signum() {
            let (mut lo, mut hi) = (w[0], w[1]);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if (steady.at(mid)?.0 - target_m_s2).signum()
                    == (steady.at(lo)?.0 - target_m_s2).signum()
                {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let f = 0.5 * (lo + hi);
            let (r, seat, stht) = steady.at(f)?;
            roots.push(SineRoot {
                frequency_hz: f,
                head_rms_m_s2: r,
                seat,
                stht,
            });
        }
    }
    let mut above = Vec::new();
    for &f in &grid.0 {
        if steady.at(f)?.2 > 1.0 {
            above.push(f);
        }
    }
    Ok(SineSearch {
        roots,
        stht_above_one_hz: above.first().copied().zip(above.last().copied()),
    })
}
