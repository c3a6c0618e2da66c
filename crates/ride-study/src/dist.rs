//! Parameter distributions, sampled through their quantile functions so that low-discrepancy points
//! in `[0, 1)` map to the distribution.
use serde::{Deserialize, Serialize};

/// A one-dimensional parameter distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on `[low, high]`.
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Normal with `mean` and standard deviation `sd`.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
    },
    /// Lognormal: `ln X` is normal with `mu` and `sigma`.
    Lognormal {
        /// Mean of `ln X`.
        mu: f64,
        /// Standard deviation of `ln X`.
        sigma: f64,
    },
}

/// An invalid distribution.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DistributionError {
    /// [`Distribution::spread`] with a relative spread outside `(0, 1)`.
    #[error("spread {spread}: must be in (0, 1)")]
    Spread {
        /// The spread given.
        spread: f64,
    },
    /// Bounds or scales that define no distribution: non-finite, `low >= high`, `sd <= 0` or
    /// `sigma <= 0`.
    #[error("{distribution:?}: needs finite values, low < high, sd > 0, sigma > 0")]
    Invalid {
        /// The distribution as given.
        distribution: Distribution,
    },
}

impl Distribution {
    /// Uniform on `[(1 − spread)·value, (1 + spread)·value]`.
    pub fn spread(value: f64, spread: f64) -> Result<Self, DistributionError> {
        if !(spread.is_finite() && spread > 0.0 && spread < 1.0) {
            return Err(DistributionError::Spread { spread });
        }
        Distribution::Uniform {
            low: value * (1.0 - spread),
            high: value * (1.0 + spread),
        }
        .validated()
    }

    /// Checks the parameters.
    pub fn validated(self) -> Result<Self, DistributionError> {
        let ok = match self {
            Distribution::Uniform { low, high } => {
                low.is_finite() && high.is_finite() && low < high
            }
            Distribution::Normal { mean, sd } => mean.is_finite() && sd.is_finite() && sd > 0.0,
            Distribution::Lognormal { mu, sigma } => {
                mu.is_finite() && sigma.is_finite() && sigma > 0.0
            }
        };
        if ok {
            Ok(self)
        } else {
            Err(DistributionError::Invalid { distribution: self })
        }
    }

    /// The quantile at `u ∈ (0, 1)` (clamped away from 0 and 1 by 2⁻⁵³ for the unbounded ones).
    pub fn quantile(&self, u: f64) -> f64 {
        let u = u.clamp(f64::EPSILON / 2.0, 1.0 - f64::EPSILON / 2.0);
        match *self {
            Distribution::Uniform { low, high } => low + (high - low) * u,
            Distribution::Normal { mean, sd } => mean + sd * normal_quantile(u),
            Distribution::Lognormal { mu, sigma } => (mu + sigma * normal_quantile(u)).exp(),
        }
    }
}

/// The standard normal quantile: Acklam's rational approximation (relative error < 1.2e-9).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let low = 0.02425;
    if p < low {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -normal_quantile(1.0 - p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantile_matches_known_values() {
        // Φ⁻¹(0.975) = 1.959963984540054, Φ⁻¹(0.84134474606854293) = 1, Φ⁻¹(0.5) = 0.
        assert!((normal_quantile(0.975) - 1.959963984540054).abs() < 3e-9);
        assert!((normal_quantile(0.841_344_746_068_542_9) - 1.0).abs() < 3e-9);
        assert_eq!(normal_quantile(0.5), 0.0);
        assert!((normal_quantile(1e-6) + 4.753424308822899).abs() < 1e-8);
    }

    #[test]
    fn quantiles_map_the_unit_interval() {
        let u = Distribution::spread(10.0, 0.2).unwrap();
        assert_eq!(u.quantile(0.0), 8.0);
        assert!((u.quantile(0.5) - 10.0).abs() < 1e-12);
        let ln = Distribution::Lognormal {
            mu: 1.0,
            sigma: 0.5,
        };
        assert!((ln.quantile(0.5) - 1f64.exp()).abs() < 1e-12);
        assert_eq!(
            Distribution::spread(1.0, 1.5),
            Err(DistributionError::Spread { spread: 1.5 })
        );
        assert_eq!(
            Distribution::spread(1.0, 1.5).unwrap_err().to_string(),
            "spread 1.5: must be in (0, 1)"
        );
        let bad = Distribution::Normal { mean: 0.0, sd: 0.0 };
        assert_eq!(
            bad.validated(),
            Err(DistributionError::Invalid { distribution: bad })
        );
        assert_eq!(
            bad.validated().unwrap_err().to_string(),
            "Normal { mean: 0.0, sd: 0.0 }: needs finite values, low < high, sd > 0, sigma > 0"
        );
    }
}
