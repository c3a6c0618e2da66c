//! ISO 8608 road classes and PSDs (see the crate documentation for the conventions).
use std::fmt;
use std::str::FromStr;

/// Reference spatial frequency `n0` of ISO 8608, cycles/m.
pub const N0_CYCLES_PER_M: f64 = 0.1;

/// An ISO 8608 road class, A (very good) to H (worst).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum RoadClass {
    /// Very good.
    A,
    /// Good.
    B,
    /// Average.
    C,
    /// Poor.
    D,
    /// Very poor.
    E,
    /// F.
    F,
    /// G.
    G,
    /// H.
    H,
}

impl RoadClass {
    /// All classes in order.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    fn index(self) -> i32 {
        self as i32
    }

    /// The geometric mean `Gd(n0)` of the class, m³ (A: 16×10⁻⁶, ×4 per class).
    pub fn gd0_m3(self) -> f64 {
        16e-6 * 4f64.powi(self.index())
    }

    /// The class limits `(lower, upper)` of `Gd(n0)` in m³: geometric midpoints between neighbouring
    /// means; A has no lower and H no upper limit.
    pub fn limits_m3(self) -> (Option<f64>, Option<f64>) {
        let g = self.gd0_m3();
        let lower = (self != RoadClass::A).then_some(g / 2.0);
        let upper = (self != RoadClass::H).then_some(g * 2.0);
        (lower, upper)
    }

    /// The class whose limits contain `gd0_m3` (lower limit inclusive).
    pub fn classify(gd0_m3: f64) -> Option<RoadClass> {
        if !(gd0_m3.is_finite() && gd0_m3 > 0.0) {
            return None;
        }
        RoadClass::ALL
            .into_iter()
            .find(|c| c.limits_m3().1.is_none_or(|upper| gd0_m3 < upper))
    }
}

impl fmt::Display for RoadClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", (b'A' + *self as u8) as char)
    }
}

impl FromStr for RoadClass {
    type Err = RoadPsdError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let up = s.trim().to_ascii_uppercase();
        RoadClass::ALL
            .into_iter()
            .find(|c| c.to_string() == up)
            .ok_or_else(|| RoadPsdError::UnknownClass(s.to_string()))
    }
}

/// Why a road PSD could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum RoadPsdError {
    /// A class name other than A–H.
    UnknownClass(String),
    /// `Gd(n0)` or `Φ(Ω0)` not finite and > 0.
    NonPositiveLevel {
        /// `gd0` or `phi0`.
        field: &'static str,
        /// The refused value, m³.
        value: f64,
    },
    /// Waviness not finite or outside (0, 5].
    Waviness(f64),
    /// Speed not finite and > 0.
    Speed(f64),
}

impl fmt::Display for RoadPsdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RoadPsdError::UnknownClass(s) => {
                write!(
                    f,
                    "road class {s:?} is unknown; allowed: A, B, C, D, E, F, G, H"
                )
            }
            RoadPsdError::NonPositiveLevel { field, value } => {
                write!(f, "{field} = {value}: must be finite and > 0 m^3")
            }
            RoadPsdError::Waviness(w) => {
                write!(
                    f,
                    "waviness = {w}: must be finite and in (0, 5] (ISO 8608 uses 2)"
                )
            }
            RoadPsdError::Speed(v) => write!(f, "speed = {v} m/s: must be finite and > 0"),
        }
    }
}

impl std::error::Error for RoadPsdError {}

/// A spatial road-displacement PSD `Gd(n) = Gd(n0)·(n/n0)^(−w)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadPsd {
    gd0_m3: f64,
    waviness: f64,
}

impl RoadPsd {
    /// The PSD of a class (its geometric mean) with waviness `w`.
    pub fn from_class(class: RoadClass, waviness: f64) -> Result<Self, RoadPsdError> {
        RoadPsd::from_gd0(class.gd0_m3(), waviness)
    }

    /// The PSD with `Gd(n0) = gd0_m3` at `n0 = 0.1` cycles/m.
    pub fn from_gd0(gd0_m3: f64, waviness: f64) -> Result<Self, RoadPsdError> {
        if !(gd0_m3.is_finite() && gd0_m3 > 0.0) {
            return Err(RoadPsdError::NonPositiveLevel {
                field: "gd0",
                value: gd0_m3,
            });
        }
        if !(waviness.is_finite() && waviness > 0.0 && waviness <= 5.0) {
            return Err(RoadPsdError::Waviness(waviness));
        }
        Ok(RoadPsd { gd0_m3, waviness })
    }

    /// The PSD with `Φ(Ω0) = phi0_m3` at `Ω0 = 1` rad/m (the angular-frequency form of ISO 8608).
    pub fn from_phi0(phi0_m3: f64, waviness: f64) -> Result<Self, RoadPsdError> {
        if !(phi0_m3.is_finite() && phi0_m3 > 0.0) {
            return Err(RoadPsdError::NonPositiveLevel {
                field: "phi0",
                value: phi0_m3,
            });
        }
        let two_pi = 2.0 * std::f64::consts::PI;
        RoadPsd::from_gd0(
            phi0_m3 * two_pi / (two_pi * N0_CYCLES_PER_M).powf(waviness),
            waviness,
        )
    }

    /// `Gd(n0)`, m³.
    pub fn gd0_m3(&self) -> f64 {
        self.gd0_m3
    }

    /// `Φ(Ω0)` at `Ω0 = 1` rad/m, m³.
    pub fn phi0_m3(&self) -> f64 {
        self.phi_m3(1.0)
    }

    /// The waviness `w`.
    pub fn waviness(&self) -> f64 {
        self.waviness
    }

    /// The class whose limits contain `Gd(n0)`.
    pub fn class(&self) -> Option<RoadClass> {
        RoadClass::classify(self.gd0_m3)
    }

    /// `Gd(n)` at spatial frequency `n` (cycles/m), m³.
    pub fn gd_m3(&self, n_cycles_per_m: f64) -> f64 {
        self.gd0_m3 * (n_cycles_per_m / N0_CYCLES_PER_M).powf(-self.waviness)
    }

    /// `Φ(Ω)` at angular spatial frequency `Ω` (rad/m), m³.
    pub fn phi_m3(&self, omega_rad_per_m: f64) -> f64 {
        let two_pi = 2.0 * std::f64::consts::PI;
        self.gd_m3(omega_rad_per_m / two_pi) / two_pi
    }

    /// The temporal PSD seen by a vehicle at `speed_m_s`.
    pub fn at_speed(&self, speed_m_s: f64) -> Result<TemporalRoadPsd, RoadPsdError> {
        if !(speed_m_s.is_finite() && speed_m_s > 0.0) {
            return Err(RoadPsdError::Speed(speed_m_s));
        }
        Ok(TemporalRoadPsd {
            road: *self,
            speed_m_s,
        })
    }
}

/// The one-sided temporal road-displacement PSD `G_y(f) = Gd(f/v)/v` at a speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TemporalRoadPsd {
    road: RoadPsd,
    speed_m_s: f64,
}

impl TemporalRoadPsd {
    /// The spatial PSD.
    pub fn road(&self) -> RoadPsd {
        self.road
    }

    /// The speed, m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.speed_m_s
    }

    /// `G_y(f)`, m²/Hz.
    pub fn displacement_m2_hz(&self, frequency_hz: f64) -> f64 {
        self.road.gd_m3(frequency_hz / self.speed_m_s) / self.speed_m_s
    }

    /// Coefficient `G` of `G_y(f) = G·f^(−w)`, so that callers can evaluate powers cheaply.
    pub fn displacement_coefficient(&self) -> f64 {
        let w = self.road.waviness;
        self.road.gd0_m3 * (N0_CYCLES_PER_M * self.speed_m_s).powf(w) / self.speed_m_s
    }

    /// The one-sided PSD of the road velocity `(2πf)²·G_y(f)`, (m/s)²/Hz. Constant for `w = 2`.
    pub fn velocity_m2_s2_hz(&self, frequency_hz: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * frequency_hz;
        w * w * self.displacement_m2_hz(frequency_hz)
    }

    /// For `w = 2`, the white road-velocity level `(2π)²·Gd(n0)·n0²·v`, (m/s)²/Hz; `None` otherwise.
    pub fn white_velocity_level(&self) -> Option<f64> {
        (self.road.waviness == 2.0).then(|| {
            let two_pi = 2.0 * std::f64::consts::PI;
            two_pi * two_pi * self.road.gd0_m3 * N0_CYCLES_PER_M * N0_CYCLES_PER_M * self.speed_m_s
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_means_and_limits() {
        assert_eq!(RoadClass::A.gd0_m3(), 16e-6);
        assert_eq!(RoadClass::E.gd0_m3(), 4096e-6);
        assert_eq!(RoadClass::H.gd0_m3(), 262144e-6);
        assert_eq!(RoadClass::A.limits_m3(), (None, Some(32e-6)));
        assert_eq!(RoadClass::E.limits_m3(), (Some(2048e-6), Some(8192e-6)));
        assert_eq!(RoadClass::H.limits_m3().1, None);
        for c in RoadClass::ALL {
            assert_eq!(RoadClass::classify(c.gd0_m3()), Some(c));
            assert_eq!(c.to_string().parse::<RoadClass>().unwrap(), c);
        }
        assert_eq!(RoadClass::classify(2048e-6), Some(RoadClass::E));
        assert!("I".parse::<RoadClass>().is_err());
        assert_eq!("e".parse::<RoadClass>().unwrap(), RoadClass::E);
    }

    #[test]
    fn phi0_of_table2_is_one_sixteenth_of_gd0() {
        // Seed paper erratum: Table 2 prints Gd(n0) under the heading Φ(Ω0).
        let r = RoadPsd::from_class(RoadClass::E, 2.0).unwrap();
        let two_pi = 2.0 * std::f64::consts::PI;
        let expect = 4096e-6 * (two_pi * 0.1).powi(2) / two_pi;
        assert!((r.phi0_m3() - expect).abs() < 1e-18);
        assert!((r.gd0_m3() / r.phi0_m3() - 15.915494309189533).abs() < 1e-12);
        let back = RoadPsd::from_phi0(r.phi0_m3(), 2.0).unwrap();
        assert!((back.gd0_m3() - 4096e-6).abs() < 1e-18);
        // Φ(Ω) dΩ = Gd(n) dn for any w.
        let r = RoadPsd::from_gd0(1e-4, 2.7).unwrap();
        let n = 0.37;
        assert!((r.phi_m3(two_pi * n) * two_pi - r.gd_m3(n)).abs() < 1e-15 * r.gd_m3(n));
    }

    #[test]
    fn temporal_psd_preserves_variance_and_is_white_in_velocity_for_w2() {
        let r = RoadPsd::from_class(RoadClass::C, 2.0).unwrap();
        let t = r.at_speed(20.0).unwrap();
        // Variance over a spatial band [n1, n2] equals variance over [v n1, v n2].
        let (n1, n2) = (0.05, 2.0);
        let spatial = r.gd0_m3() * 0.1 * 0.1 * (1.0 / n1 - 1.0 / n2);
        let temporal = t.displacement_coefficient() * (1.0 / (20.0 * n1) - 1.0 / (20.0 * n2));
        assert!((spatial - temporal).abs() < 1e-15 * spatial);
        let level = t.white_velocity_level().unwrap();
        for f in [0.3, 3.0, 30.0] {
            assert!((t.velocity_m2_s2_hz(f) - level).abs() < 1e-12 * level);
            assert!(
                (t.displacement_m2_hz(f) - t.displacement_coefficient() / (f * f)).abs()
                    < 1e-12 * t.displacement_m2_hz(f)
            );
        }
        assert_eq!(
            RoadPsd::from_gd0(1e-4, 2.5)
                .unwrap()
                .at_speed(10.0)
                .unwrap()
                .white_velocity_level(),
            None
        );
    }

    #[test]
    fn bad_inputs_are_refused() {
        assert!(RoadPsd::from_gd0(0.0, 2.0).is_err());
        assert!(RoadPsd::from_gd0(f64::NAN, 2.0).is_err());
        assert!(RoadPsd::from_gd0(1e-4, 0.0).is_err());
        assert!(RoadPsd::from_phi0(-1.0, 2.0).is_err());
        let r = RoadPsd::from_gd0(1e-4, 2.0).unwrap();
        assert_eq!(r.at_speed(0.0), Err(RoadPsdError::Speed(0.0)));
        assert!(r.at_speed(f64::INFINITY).is_err());
    }
}
