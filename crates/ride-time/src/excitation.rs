//! Road excitations: the road displacement `y` under the tire as a function of time.
//!
//! Obstacles are shapes over distance `s` (m) from their start; at speed `v` the tire meets the start
//! at `t = delay`, so `y(t) = shape(v·(t − delay))`, and the road is flat (0) before and after. A sine
//! runs from `t = 0`; a random road ([`crate::RandomRoad`]) and a measured profile
//! ([`crate::Profile`]) are described in their modules.
use crate::{Profile, RandomRoad};
use std::fmt;

/// Why an excitation could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum ExcitationError {
    /// A length, height, speed, frequency, … that must be finite and > 0.
    NonPositive {
        /// Which quantity (`length`, `height`, `speed`, …).
        field: &'static str,
        /// The refused value.
        value: f64,
    },
    /// A quantity that must be finite and ≥ 0.
    Negative {
        /// Which quantity (`ramp`, `delay`).
        field: &'static str,
        /// The refused value.
        value: f64,
    },
    /// A trapezoid ramp longer than half the base: the two ramps would overlap.
    RampTooLong {
        /// The ramp, m.
        ramp_m: f64,
        /// The base length, m.
        length_m: f64,
    },
}

impl fmt::Display for ExcitationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExcitationError::NonPositive { field, value } => {
                write!(f, "{field} = {value}: must be finite and > 0")
            }
            ExcitationError::Negative { field, value } => {
                write!(f, "{field} = {value}: must be finite and >= 0")
            }
            ExcitationError::RampTooLong { ramp_m, length_m } => write!(
                f,
                "ramp = {ramp_m} m: must be at most half the length ({} m of {length_m} m), \
                 since the flat top is length - 2 ramp",
                length_m / 2.0
            ),
        }
    }
}

impl std::error::Error for ExcitationError {}

pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, ExcitationError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ExcitationError::NonPositive { field, value })
    }
}

pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, ExcitationError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ExcitationError::Negative { field, value })
    }
}

/// A trapezoid over distance: ramps up over `ramp` metres, flat top of `length − 2·ramp`, ramps
/// down. A bump has a positive height, a pothole a negative one (its depth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    length_m: f64,
    height_m: f64,
    ramp_m: f64,
}

impl Trapezoid {
    /// A bump `height_m` high (> 0) with base `length_m` and ramps of `ramp_m` (0 ≤ ramp ≤ length/2;
    /// 0 gives vertical edges).
    pub fn bump(length_m: f64, height_m: f64, ramp_m: f64) -> Result<Self, ExcitationError> {
        Trapezoid::new(length_m, positive("height", height_m)?, ramp_m)
    }

    /// A pothole `depth_m` deep (> 0; the road goes down to `−depth_m`).
    pub fn pothole(length_m: f64, depth_m: f64, ramp_m: f64) -> Result<Self, ExcitationError> {
        Trapezoid::new(length_m, -positive("depth", depth_m)?, ramp_m)
    }

    fn new(length_m: f64, height_m: f64, ramp_m: f64) -> Result<Self, ExcitationError> {
        positive("length", length_m)?;
        non_negative("ramp", ramp_m)?;
        if ramp_m > 0.5 * length_m {
            return Err(ExcitationError::RampTooLong { ramp_m, length_m });
        }
        Ok(Trapezoid {
            length_m,
            height_m,
            ramp_m,
        })
    }

    /// Base length, m.
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// Signed height, m (negative for a pothole).
    pub fn height_m(&self) -> f64 {
        self.height_m
    }

    /// Ramp length, m.
    pub fn ramp_m(&self) -> f64 {
        self.ramp_m
    }

    /// The height at distance `s` from the start, m.
    pub fn at(&self, s: f64) -> f64 {
        let (l, r, h) = (self.length_m, self.ramp_m, self.height_m);
        if !(0.0..=l).contains(&s) {
            0.0
        } else if s < r {
            h * s / r
        } else if s > l - r {
            h * (l - s) / r
        } else {
            h
        }
    }
}

/// A half-sine bump `h·sin(π s/L)` over `0 ≤ s ≤ L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfSine {
    length_m: f64,
    height_m: f64,
}

impl HalfSine {
    /// A half-sine bump (`height_m` may be negative for a dip, but not 0).
    pub fn new(length_m: f64, height_m: f64) -> Result<Self, ExcitationError> {
        positive("length", length_m)?;
        if !(height_m.is_finite() && height_m != 0.0) {
            return Err(ExcitationError::NonPositive {
                field: "height",
                value: height_m,
            });
        }
        Ok(HalfSine { length_m, height_m })
    }

    /// The height at distance `s` from the start, m.
    pub fn at(&self, s: f64) -> f64 {
        if (0.0..=self.length_m).contains(&s) {
            self.height_m * (std::f64::consts::PI * s / self.length_m).sin()
        } else {
            0.0
        }
    }
}

/// A sinusoidal road `y(t) = A·sin(2π f t)` from `t = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sine {
    amplitude_m: f64,
    frequency_hz: f64,
    advance_s: f64,
}

impl Sine {
    /// By temporal frequency.
    pub fn new(amplitude_m: f64, frequency_hz: f64) -> Result<Self, ExcitationError> {
        Ok(Sine {
            amplitude_m: positive("amplitude", amplitude_m)?,
            frequency_hz: positive("frequency", frequency_hz)?,
            advance_s: 0.0,
        })
    }

    /// The same sine `advance_s` earlier, `A·sin(2π f (t + advance_s))`: what a contact
    /// `x_i = v·advance_s` ahead of the vehicle reference sees.
    pub fn advanced(self, advance_s: f64) -> Sine {
        Sine { advance_s, ..self }
    }

    /// By wavelength `λ` (m) at speed `v` (m/s): `f = v/λ`.
    pub fn from_wavelength(
        amplitude_m: f64,
        wavelength_m: f64,
        speed_m_s: f64,
    ) -> Result<Self, ExcitationError> {
        let f = positive("speed", speed_m_s)? / positive("wavelength", wavelength_m)?;
        Sine::new(amplitude_m, f)
    }

    /// Amplitude, m.
    pub fn amplitude_m(&self) -> f64 {
        self.amplitude_m
    }

    /// Frequency, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.frequency_hz
    }

    /// `y(t)`, m.
    pub fn at(&self, t_s: f64) -> f64 {
        // `t + 0.0` is `t`: the sine of one contact is the same bits as before contacts existed.
        self.amplitude_m
            * (2.0 * std::f64::consts::PI * self.frequency_hz * (t_s + self.advance_s)).sin()
    }
}

/// What a spatial shape needs to become a time signal: the speed and when the tire meets it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passage {
    speed_m_s: f64,
    delay_s: f64,
}

impl Passage {
    /// At `speed_m_s` (> 0), meeting the start at `delay_s` (≥ 0).
    pub fn new(speed_m_s: f64, delay_s: f64) -> Result<Self, ExcitationError> {
        Ok(Passage {
            speed_m_s: positive("speed", speed_m_s)?,
            delay_s: non_negative("delay", delay_s)?,
        })
    }

    /// Speed, m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.speed_m_s
    }

    /// Delay, s.
    pub fn delay_s(&self) -> f64 {
        self.delay_s
    }

    /// The distance travelled past the start at time `t_s` (negative before the start).
    pub fn distance_m(&self, t_s: f64) -> f64 {
        self.speed_m_s * (t_s - self.delay_s)
    }
}

/// Any road input the simulator can take, sampled at `t_k = k/fs`.
#[derive(Debug, Clone)]
pub enum Excitation {
    /// A trapezoid bump or pothole.
    Trapezoid(Trapezoid, Passage),
    /// A half-sine bump.
    HalfSine(HalfSine, Passage),
    /// A sine from `t = 0`.
    Sine(Sine),
    /// A synthesised ISO 8608 road (periodic with its record length).
    Random(RandomRoad),
    /// A measured profile, taken relative to its first point's height: the vehicle starts at
    /// rest in static equilibrium on the first point (a survey datum such as 120.35 m would
    /// otherwise be a 120 m step at `t = 0`). Accelerations do not depend on the offset.
    Profile(Profile, Passage),
}

impl Excitation {
    /// The road displacement at sample `k` of a record sampled at `fs_hz`, m.
    ///
    /// A random road is defined only at its own samples: `k` indexes them (periodically), whatever
    /// `fs_hz` is; synthesise it at the simulation's rate.
    pub fn sample(&self, k: usize, fs_hz: f64) -> f64 {
        let t = k as f64 / fs_hz;
        match self {
            Excitation::Trapezoid(s, p) => s.at(p.distance_m(t)),
            Excitation::HalfSine(s, p) => s.at(p.distance_m(t)),
            Excitation::Sine(s) => s.at(t),
            Excitation::Random(r) => r.sample(k),
            Excitation::Profile(s, p) => s.at(p.distance_m(t)) - s.height_m()[0],
        }
    }

    /// The first `n` samples at `fs_hz`, lazily (a random road's straight from its samples,
    /// repeated periodically: no division per sample).
    pub fn samples(&self, fs_hz: f64, n: usize) -> Samples<'_> {
        match self {
            Excitation::Random(r) if !r.samples().is_empty() => {
                Samples::Periodic(r.samples().iter().copied().cycle().take(n))
            }
            _ => Samples::Evaluated {
                excitation: self,
                fs_hz,
                next: 0,
                end: n,
            },
        }
    }
}

/// The iterator of [`Excitation::samples`]: the values of [`Excitation::sample`] for
/// `k = 0, 1, …, n − 1`.
#[derive(Debug, Clone)]
pub enum Samples<'a> {
    /// A random road's samples, periodically extended.
    Periodic(std::iter::Take<std::iter::Cycle<std::iter::Copied<std::slice::Iter<'a, f64>>>>),
    /// Any other excitation, evaluated at `k/fs`.
    Evaluated {
        /// The excitation.
        excitation: &'a Excitation,
        /// Sampling rate, Hz.
        fs_hz: f64,
        /// The next `k`.
        next: usize,
        /// One past the last `k`.
        end: usize,
    },
}

impl Iterator for Samples<'_> {
    type Item = f64;

    #[inline]
    fn next(&mut self) -> Option<f64> {
        match self {
            Samples::Periodic(it) => it.next(),
            Samples::Evaluated {
                excitation,
                fs_hz,
                next,
                end,
            } => (*next < *end).then(|| {
                *next += 1;
                excitation.sample(*next - 1, *fs_hz)
            }),
        }
    }
}
