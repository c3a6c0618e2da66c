//! ISO 2631-1 / ISO 8041-1 frequency weightings and the comfort scale.
//!
//! Each weighting is the product of a band limit (2nd-order Butterworth high-pass at `f1` and
//! low-pass at `f2`, `Q = 1/√2`), an acceleration–velocity transition `K·(1 + s/ω3)/(1 + s/(Q4 ω4)
//! + s²/ω4²)` and an upward step `(ω5/ω6)²·(1 + s/(Q5 ω5) + s²/ω5²)/(1 + s/(Q6 ω6) + s²/ω6²)`, with
//! `ω = 2πf` (ISO 2631-1:1997 Annex A, Table A.2; ISO 8041-1:2017 Formulae (1)–(5) and Table 3). A
//! missing `f3`, `f4` or step means that factor is 1.
//!
//! ## The gain `K`
//! ISO 8041-1:2017 Table 3 gives every curve a gain `K`, which its Formula (3) writes into the
//! acceleration–velocity transition. It is 1 for every curve except **Wb, whose `K = 1.024`**
//! (without it Wb would be 2.34 % low at every frequency; Wb comes from ISO 2631-4). ride carries `K` in
//! [`WeightingParameters::gain_k`] and multiplies it into the transition section's numerator (into
//! the low-pass numerator for a curve without a transition), so the sections, [`Weighting::response`],
//! [`Weighting::polynomials`] and [`Weighting::state_space`] all include it, and so do the time
//! domain's filters and the closed form, which are built from them.
//!
//! ## Tested against the standard's tables
//! The oracle for every curve is ISO 8041-1:2017 Annex B (Tables B.1–B.9: the design-goal factor
//! to four significant figures and the phase at each one-third-octave centre `10^(n/10)` Hz),
//! checked in as `crates/ride-iso/tests/data/iso8041_annex_b.csv` with its source: every band,
//! every route (sections, polynomials, state space), magnitude within the printed rounding and
//! phase within 0.1°. The standard's phases run on a continuous branch (180° added); ride's
//! [`Weighting::phase_deg`] is the same angle in (−180°, 180°].
//!
//! `W(s)` is realised exactly as a cascade of second-order sections ([`Weighting::sections`],
//! [`Weighting::state_space`]): that is the form the time domain discretises and the closed form
//! augments.
use num_complex::Complex64 as C64;
use std::f64::consts::{FRAC_1_SQRT_2, PI};
use std::fmt;
use std::str::FromStr;

/// The ISO 2631-1 / ISO 8041-1 weighting curves (ISO 8041-1's Wh and Wm are not implemented).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WeightingCurve {
    /// Vertical, seated, rail vehicles (ISO 2631-4, after BS 6841), with ISO 8041-1's gain `K = 1.024`.
    Wb,
    /// Seat back, x axis.
    Wc,
    /// Horizontal x, y (seated, standing, recumbent).
    Wd,
    /// Rotational.
    We,
    /// Motion sickness (vertical).
    Wf,
    /// Vertical, recumbent head.
    Wj,
    /// Vertical z (seat surface, standing, feet).
    Wk,
}

impl WeightingCurve {
    /// All curves.
    pub const ALL: [WeightingCurve; 7] = [
        WeightingCurve::Wb,
        WeightingCurve::Wc,
        WeightingCurve::Wd,
        WeightingCurve::We,
        WeightingCurve::Wf,
        WeightingCurve::Wj,
        WeightingCurve::Wk,
    ];

    /// Lower-case name (`wk`).
    pub fn name(self) -> &'static str {
        match self {
            WeightingCurve::Wb => "wb",
            WeightingCurve::Wc => "wc",
            WeightingCurve::Wd => "wd",
            WeightingCurve::We => "we",
            WeightingCurve::Wf => "wf",
            WeightingCurve::Wj => "wj",
            WeightingCurve::Wk => "wk",
        }
    }

    /// The curve's parameters (Hz, quality factors and the gain `K`), ISO 8041-1:2017 Table 3.
    pub fn parameters(self) -> WeightingParameters {
        let base = WeightingParameters {
            f1_hz: 0.4,
            f2_hz: 100.0,
            transition: None,
            step: None,
            gain_k: 1.0,
        };
        match self {
            WeightingCurve::Wb => WeightingParameters {
                transition: Some((Some(16.0), 16.0, 0.55)),
                step: Some((2.5, 0.9, 4.0, 0.95)),
                gain_k: 1.024,
                ..base
            },
            WeightingCurve::Wc => WeightingParameters {
                transition: Some((Some(8.0), 8.0, 0.63)),
                ..base
            },
            WeightingCurve::Wd => WeightingParameters {
                transition: Some((Some(2.0), 2.0, 0.63)),
                ..base
            },
            WeightingCurve::We => WeightingParameters {
                transition: Some((Some(1.0), 1.0, 0.63)),
                ..base
            },
            WeightingCurve::Wf => WeightingParameters {
                f1_hz: 0.08,
                f2_hz: 0.63,
                transition: Some((None, 0.25, 0.86)),
                step: Some((0.0625, 0.80, 0.1, 0.80)),
                gain_k: 1.0,
            },
            WeightingCurve::Wj => WeightingParameters {
                step: Some((3.75, 0.91, 5.32, 0.91)),
                ..base
            },
            WeightingCurve::Wk => WeightingParameters {
                transition: Some((Some(12.5), 12.5, 0.63)),
                step: Some((2.37, 0.91, 3.35, 0.91)),
                ..base
            },
        }
    }
}

impl fmt::Display for WeightingCurve {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name())
    }
}

/// An unknown weighting name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownWeighting(pub String);

impl fmt::Display for UnknownWeighting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "weighting {:?} is unknown; allowed: none, wb, wc, wd, we, wf, wj, wk",
            self.0
        )
    }
}

impl std::error::Error for UnknownWeighting {}

impl FromStr for WeightingCurve {
    type Err = UnknownWeighting;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let low = s.trim().to_ascii_lowercase();
        WeightingCurve::ALL
            .into_iter()
            .find(|c| c.name() == low)
            .ok_or_else(|| UnknownWeighting(s.to_string()))
    }
}

/// Parameters of a weighting (ISO 2631-1 Table A.2; ISO 8041-1:2017 Table 3, which adds `K`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightingParameters {
    /// High-pass corner, Hz.
    pub f1_hz: f64,
    /// Low-pass corner, Hz.
    pub f2_hz: f64,
    /// Acceleration–velocity transition `(f3 or None for ∞, f4, Q4)`.
    pub transition: Option<(Option<f64>, f64, f64)>,
    /// Upward step `(f5, Q5, f6, Q6)`.
    pub step: Option<(f64, f64, f64, f64)>,
    /// The gain `K` of ISO 8041-1:2017 Table 3 ("Gain K"), a factor on the whole weighting: its
    /// Formula (3) writes it into the acceleration–velocity transition. 1.024 for Wb, 1 for every
    /// other curve.
    pub gain_k: f64,
}

/// One second-order section `(b2 s² + b1 s + b0)/(s² + a1 s + a0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Numerator `[b0, b1, b2]`.
    pub num: [f64; 3],
    /// Denominator `[a0, a1]` (monic).
    pub den: [f64; 2],
}

impl Section {
    /// The section's response at `s`.
    pub fn at(&self, s: C64) -> C64 {
        (self.num[0] + s * (self.num[1] + s * self.num[2])) / (self.den[0] + s * (self.den[1] + s))
    }
}

/// A frequency weighting `W(s)` as a cascade of second-order sections.
#[derive(Debug, Clone, PartialEq)]
pub struct Weighting {
    curve: WeightingCurve,
    sections: Vec<Section>,
}

/// A state-space realisation `ẋ = A x + B u`, `y = C x + D u` (row-major `A`).
#[derive(Debug, Clone, PartialEq)]
pub struct WeightingStateSpace {
    /// Number of states.
    pub states: usize,
    /// `A`, row-major `states × states`.
    pub a: Vec<f64>,
    /// `B`.
    pub b: Vec<f64>,
    /// `C`.
    pub c: Vec<f64>,
    /// `D`.
    pub d: f64,
}

impl Weighting {
    /// The weighting of `curve`.
    pub fn new(curve: WeightingCurve) -> Self {
        let p = curve.parameters();
        let w = |f: f64| 2.0 * PI * f;
        let q = FRAC_1_SQRT_2;
        let (w1, w2) = (w(p.f1_hz), w(p.f2_hz));
        let mut sections = vec![
            // High-pass s²/(s² + ω1 s/Q + ω1²)
            Section {
                num: [0.0, 0.0, 1.0],
                den: [w1 * w1, w1 / q],
            },
            // Low-pass ω2²/(s² + ω2 s/Q + ω2²)
            Section {
                num: [w2 * w2, 0.0, 0.0],
                den: [w2 * w2, w2 / q],
            },
        ];
        if let Some((f3, f4, q4)) = p.transition {
            let w4 = w(f4);
            // (1 + s/ω3)·ω4²/(s² + ω4 s/Q4 + ω4²)
            let num = match f3 {
                Some(f3) => [w4 * w4, w4 * w4 / w(f3), 0.0],
                None => [w4 * w4, 0.0, 0.0],
            };
            sections.push(Section {
                num,
                den: [w4 * w4, w4 / q4],
            });
        }
        if let Some((f5, q5, f6, q6)) = p.step {
            let (w5, w6) = (w(f5), w(f6));
            // (1 + s/(Q5 ω5) + s²/ω5²)/(1 + s/(Q6 ω6) + s²/ω6²)·(ω5/ω6)² =
            // (s² + ω5 s/Q5 + ω5²)/(s² + ω6 s/Q6 + ω6²): (ω5/ω6)² at DC, 1 at high frequency.
            sections.push(Section {
                num: [w5 * w5, w5 / q5, 1.0],
                den: [w6 * w6, w6 / q6],
            });
        }
        // The gain K on the transition, as ISO 8041-1 Formula (3) writes it; a curve without a
        // transition (Wj, K = 1) would carry it on the low-pass. Multiplying by K = 1 is exact.
        let carrier = if p.transition.is_some() { 2 } else { 1 };
        for b in &mut sections[carrier].num {
            *b *= p.gain_k;
        }
        Weighting { curve, sections }
    }

    /// The curve.
    pub fn curve(&self) -> WeightingCurve {
        self.curve
    }

    /// The second-order sections, input side first: high-pass, low-pass, then the transition
    /// (carrying the gain `K`) and the step where the curve has them. Their product is `W(s)`,
    /// gain included.
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    /// `W(j2πf)`.
    pub fn response(&self, frequency_hz: f64) -> C64 {
        let s = C64::new(0.0, 2.0 * PI * frequency_hz);
        self.sections.iter().map(|x| x.at(s)).product()
    }

    /// `|W(j2πf)|`.
    pub fn magnitude(&self, frequency_hz: f64) -> f64 {
        self.response(frequency_hz).norm()
    }

    /// `|W(j2πf)|²`, cheaper than squaring [`Weighting::magnitude`].
    pub fn magnitude_squared(&self, frequency_hz: f64) -> f64 {
        self.response(frequency_hz).norm_sqr()
    }

    /// Phase of `W(j2πf)` in degrees, in (−180, 180].
    pub fn phase_deg(&self, frequency_hz: f64) -> f64 {
        let z = self.response(frequency_hz);
        let d = z.im.atan2(z.re).to_degrees();
        if d <= -180.0 {
            d + 360.0
        } else {
            d
        }
    }

    /// The corner frequencies (Hz) of every section, for quadrature breakpoints.
    pub fn corner_frequencies_hz(&self) -> Vec<f64> {
        self.sections
            .iter()
            .map(|s| s.den[0].sqrt() / (2.0 * PI))
            .collect()
    }

    /// Numerator and denominator polynomials of `W(s)`, coefficients in ascending powers of `s`.
    pub fn polynomials(&self) -> (Vec<f64>, Vec<f64>) {
        let mut num = vec![1.0];
        let mut den = vec![1.0];
        for s in &self.sections {
            num = poly_mul(&num, &s.num);
            den = poly_mul(&den, &[s.den[0], s.den[1], 1.0]);
        }
        while num.len() > 1 && *num.last().unwrap() == 0.0 {
            num.pop();
        }
        (num, den)
    }

    /// The cascade realisation: each section in controllable canonical form
    /// (`ẋ1 = x2`, `ẋ2 = −a0 x1 − a1 x2 + u`, `y = (b0 − b2 a0) x1 + (b1 − b2 a1) x2 + b2 u`), the output
    /// of one the input of the next. `A` is block lower-triangular.
    pub fn state_space(&self) -> WeightingStateSpace {
        let m = self.sections.len();
        let n = 2 * m;
        let mut a = vec![0.0; n * n];
        let mut b = vec![0.0; n];
        // The input into section i is  c_in · x + d_in · u.
        let mut c_in = vec![0.0; n];
        let mut d_in = 1.0;
        for (i, s) in self.sections.iter().enumerate() {
            let (r1, r2) = (2 * i, 2 * i + 1);
            a[r1 * n + r2] = 1.0;
            a[r2 * n + r1] = -s.den[0];
            a[r2 * n + r2] = -s.den[1];
            for j in 0..n {
                a[r2 * n + j] += c_in[j];
            }
            b[r2] = d_in;
            let (b0, b1, b2) = (s.num[0], s.num[1], s.num[2]);
            let mut c_out: Vec<f64> = c_in.iter().map(|v| b2 * v).collect();
            c_out[r1] += b0 - b2 * s.den[0];
            c_out[r2] += b1 - b2 * s.den[1];
            d_in *= b2;
            c_in = c_out;
        }
        WeightingStateSpace {
            states: n,
            a,
            b,
            c: c_in,
            d: d_in,
        }
    }
}

fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// The ISO 2631-1 Annex C comfort reactions for a weighted RMS acceleration (m/s²). The bands overlap
/// in the standard; every label whose band contains the value is returned, mildest first.
pub fn comfort_labels(weighted_rms_m_s2: f64) -> Vec<&'static str> {
    const BANDS: [(f64, f64, &str); 6] = [
        (0.0, 0.315, "not uncomfortable"),
        (0.315, 0.63, "a little uncomfortable"),
        (0.5, 1.0, "fairly uncomfortable"),
        (0.8, 1.6, "uncomfortable"),
        (1.25, 2.5, "very uncomfortable"),
        (2.0, f64::INFINITY, "extremely uncomfortable"),
    ];
    let a = weighted_rms_m_s2;
    BANDS
        .iter()
        .filter(|(lo, hi, _)| a >= *lo && (a < *hi || (hi.is_infinite() && a.is_infinite())))
        .map(|b| b.2)
        .collect()
}

/// [`comfort_labels`] joined into one phrase, e.g. `"a little uncomfortable / fairly uncomfortable"`.
pub fn comfort_label(weighted_rms_m_s2: f64) -> String {
    comfort_labels(weighted_rms_m_s2).join(" / ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wk_matches_tabulated_factors() {
        // ISO 2631-1:1997 Table 3 (factors ×1000 there), rounded to 4 digits.
        let wk = Weighting::new(WeightingCurve::Wk);
        for (f, v) in [
            (1.0, 0.4825),
            (6.31, 1.054),
            (15.85, 0.7743),
            (100.0, 0.08873),
        ] {
            let m = wk.magnitude(f);
            assert!(
                (m - v).abs() <= 0.5e-3 * v.max(0.1) + 5e-5,
                "Wk({f}) = {m} vs {v}"
            );
        }
    }

    #[test]
    fn wd_matches_tabulated_factors() {
        // ISO 2631-1:1997 Table 3, Wd ×1000: 1 Hz 1011, 2 Hz 890, 4 Hz 512.
        let wd = Weighting::new(WeightingCurve::Wd);
        for (f, v) in [(1.0, 1.011), (2.0, 0.890), (4.0, 0.512)] {
            assert!(
                (wd.magnitude(f) - v).abs() < 1.5e-3,
                "Wd({f}) = {}",
                wd.magnitude(f)
            );
        }
    }

    #[test]
    fn factors_have_their_textbook_limits() {
        let wk = Weighting::new(WeightingCurve::Wk);
        // Band-pass: vanishes at both ends; Wj (no transition) is flat at 1 between f1 and f2 below the step.
        assert!(wk.magnitude(1e-3) < 1e-4 && wk.magnitude(1e4) < 1e-4);
        let wd = Weighting::new(WeightingCurve::Wd);
        assert!(
            (wd.magnitude(16.0) - 0.125).abs() < 0.01,
            "Wd falls as 1/f above 2 Hz"
        );
        assert_eq!(wk.sections().len(), 4);
        assert_eq!(Weighting::new(WeightingCurve::Wj).sections().len(), 3);
        assert_eq!("WK".parse::<WeightingCurve>().unwrap(), WeightingCurve::Wk);
        assert!("wz".parse::<WeightingCurve>().is_err());
    }

    #[test]
    fn comfort_labels_at_their_thresholds() {
        assert_eq!(comfort_labels(0.0), ["not uncomfortable"]);
        assert_eq!(comfort_labels(0.3149), ["not uncomfortable"]);
        assert_eq!(comfort_labels(0.315), ["a little uncomfortable"]);
        assert_eq!(
            comfort_labels(0.5),
            ["a little uncomfortable", "fairly uncomfortable"]
        );
        assert_eq!(comfort_labels(0.63), ["fairly uncomfortable"]);
        assert_eq!(
            comfort_labels(0.8),
            ["fairly uncomfortable", "uncomfortable"]
        );
        assert_eq!(comfort_labels(1.0), ["uncomfortable"]);
        assert_eq!(
            comfort_labels(1.25),
            ["uncomfortable", "very uncomfortable"]
        );
        assert_eq!(comfort_labels(1.6), ["very uncomfortable"]);
        assert_eq!(
            comfort_labels(2.0),
            ["very uncomfortable", "extremely uncomfortable"]
        );
        assert_eq!(comfort_labels(2.5), ["extremely uncomfortable"]);
        assert_eq!(comfort_label(0.7), "fairly uncomfortable");
    }
}
