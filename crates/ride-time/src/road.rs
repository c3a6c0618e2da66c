//! ISO 8608 random roads by harmonic superposition, evaluated with one inverse FFT.
//!
//! A record of `N` samples at `fs` lasts `T = N/fs` and covers `L = v·T` metres. Its harmonics sit at
//! the spatial frequencies `n_k = k/L` (temporal `f_k = k/T`), `k = 1 … N/2 − 1`. Harmonic `k` stands
//! for the spatial bin `[n_k − Δn/2, n_k + Δn/2]`, `Δn = 1/L`, clipped to the generated band
//! `[n1, n2]`; its amplitude is fixed by the PSD,
//!
//! ```text
//! A_k = sqrt(2 ∫_{bin ∩ [n1, n2]} Gd(n) dn)      (≈ sqrt(2 Gd(n_k) Δn) for an interior bin),
//! ```
//!
//! so that the mean square of the record, `Σ A_k²/2`, equals `∫_{n1}^{n2} Gd(n) dn` exactly: the
//! record's RMS is the spectral RMS of its band. The road is `y(t) = Σ_k A_k cos(2π f_k t + φ_k)`,
//! periodic with period `T`, evaluated at `t_j = j/fs` by one real-output inverse FFT (realfft over
//! rustfft) of the half spectrum `X_k = (A_k/2)·e^{iφ_k}`. With [`Amplitudes::Rayleigh`] the
//! amplitudes are `A_k·sqrt(−ln(1 − u_k))` (Rayleigh, same mean square in expectation): a Gaussian
//! road whose RMS matches only on average.
//!
//! ## Cost
//! Per harmonic one table-based unit phasor `e^{iφ_k}` (no `sincos`: a 1024-entry table of
//! `e^{2πij/1024}` and a Taylor series of degree 7 for the remaining angle below `2π/1024`, within
//! 1e-15 of `sin_cos(2πu)`, tested) and, for waviness 2, one division instead of two `powf`;
//! then one real inverse FFT. Memory: the half spectrum (`8N` bytes), the samples (`8N`), the
//! FFT's scratch (at most `8N`; none at the paper's lengths) and, with Rayleigh amplitudes, the
//! in-band harmonics (24 bytes each, at most `12N`): at most about 36 bytes a sample (5·10⁷
//! samples: 1.8 GB; the complex FFT of the previous version took 48 bytes a sample and a copy).
//! Deterministic amplitudes keep no list of harmonics: [`RandomRoad::harmonics`] draws it again
//! from the seed when it is first asked for (the same numbers bit for bit).
//!
//! ## Randomness and reproducibility
//! Phases `φ_k = 2π u_k` and the Rayleigh draws `u_k` come from Xoshiro256++ (`rand::rngs::
//! Xoshiro256PlusPlus`, a generator that rand documents as portable) seeded by
//! `seed_from_u64(seed)`; `u = (next_u64 >> 11)·2⁻⁵³` ∈ [0, 1). All `N/2 − 1` phases are drawn first
//! (in ascending `k`, also for bins outside the band), then the Rayleigh draws: the same seed gives
//! the same phases for any band, amplitude option and platform. The draws are sequential; only the
//! FFT's planning runs on a second thread beside them, and no sum is split between threads, so a
//! build gives bit-identical roads for any thread count; across platforms the random
//! numbers are identical and the samples agree to the rounding of `sin`/`cos` in the phasor table
//! and the FFT twiddles.
use std::fmt;

use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};
use realfft::RealFftPlanner;
use ride_iso::RoadPsd;
use rustfft::num_complex::Complex64;

use crate::excitation::{positive, ExcitationError};

/// How the harmonic amplitudes are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Amplitudes {
    /// `A_k` fixed by the PSD (random phases only): the record's RMS equals the band's spectral RMS.
    #[default]
    Deterministic,
    /// Rayleigh-distributed amplitudes with mean square `A_k²` (a Gaussian process).
    Rayleigh,
}

/// What to synthesise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadSpec {
    /// The spatial PSD.
    pub psd: RoadPsd,
    /// Vehicle speed, m/s.
    pub speed_m_s: f64,
    /// The generated band in temporal frequency `[f1, f2]`, Hz; spatially `[f1/v, f2/v]`.
    pub band_hz: (f64, f64),
    /// Seed of the random phases.
    pub seed: u64,
    /// Amplitude option.
    pub amplitudes: Amplitudes,
}

/// Why a road could not be synthesised.
#[derive(Debug, Clone, PartialEq)]
pub enum RoadError {
    /// A bad scalar (speed, sampling rate).
    Excitation(ExcitationError),
    /// The band is not `0 < f1 < f2 < fs/2`.
    Band {
        /// Lower edge, Hz.
        f1_hz: f64,
        /// Upper edge, Hz.
        f2_hz: f64,
        /// `fs/2`, Hz.
        nyquist_hz: f64,
    },
    /// The memory for the record could not be had.
    OutOfMemory {
        /// The samples asked for.
        samples: usize,
        /// The bytes of the buffer that could not be allocated.
        bytes: usize,
    },
    /// The record is too short to resolve the lower band edge (`T·f1 < 1`).
    RecordTooShort {
        /// Record length, s.
        duration_s: f64,
        /// Lower band edge, Hz.
        f1_hz: f64,
    },
}

impl fmt::Display for RoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RoadError::Excitation(e) => e.fmt(f),
            RoadError::Band {
                f1_hz,
                f2_hz,
                nyquist_hz,
            } => write!(
                f,
                "band {f1_hz},{f2_hz} Hz: must satisfy 0 < f1 < f2 < fs/2 = {nyquist_hz} Hz"
            ),
            RoadError::OutOfMemory { samples, bytes } => write!(
                f,
                "a road record of {samples} samples needs a buffer of {bytes} bytes that the \
                 system refused; shorten the record or lower the sampling rate"
            ),
            RoadError::RecordTooShort { duration_s, f1_hz } => write!(
                f,
                "a record of {duration_s} s has harmonics every {} Hz and cannot resolve the band edge \
                 {f1_hz} Hz: the duration must be at least 1/f1 = {} s",
                1.0 / duration_s,
                1.0 / f1_hz
            ),
        }
    }
}

impl std::error::Error for RoadError {}

impl From<ExcitationError> for RoadError {
    fn from(e: ExcitationError) -> Self {
        RoadError::Excitation(e)
    }
}

/// One harmonic of a synthesised road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Temporal frequency `f_k = k/T`, Hz.
    pub frequency_hz: f64,
    /// Amplitude `A_k`, m.
    pub amplitude_m: f64,
    /// Phase `φ_k`, rad.
    pub phase_rad: f64,
}

/// Where a contact of a vehicle samples the road ([`RandomRoad::synthesise_contacts`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPlacement {
    /// `x_i/v`, s: the contact sees the road `x_i/v` earlier than the vehicle reference.
    pub advance_s: f64,
    /// The track: 0 (the first contact's) or 1.
    pub track: usize,
}

/// The real inverse FFT of a half spectrum into `samples` (bins 0 and `N/2` zero), with `scratch`
/// of the plan's length.
fn inverse(
    c2r: Option<&dyn realfft::ComplexToReal<f64>>,
    spectrum: &mut [Complex64],
    samples: &mut [f64],
    scratch: &mut [Complex64],
) {
    if let Some(c2r) = c2r {
        // Bins 0 and N/2 are zero (real), as the real transform requires.
        c2r.process_with_scratch(spectrum, samples, scratch)
            .expect("a real half spectrum of the planned length");
    }
}

/// The inverse FFT of `n` points planned (on the second thread of [`RandomRoad::synthesise`]).
type Plan = Option<std::sync::Arc<dyn realfft::ComplexToReal<f64>>>;

fn plan_inverse(n: usize) -> Plan {
    (n > 0).then(|| RealFftPlanner::<f64>::new().plan_fft_inverse(n))
}

/// The output and scratch buffers of an inverse FFT of `n` points with `scratch_len` of
/// scratch, zeroed (their pages touched).
fn buffers(n: usize, scratch_len: usize) -> Result<(Vec<f64>, Vec<Complex64>), RoadError> {
    Ok((
        try_filled(n, 0.0, n)?,
        try_filled(scratch_len, Complex64::new(0.0, 0.0), n)?,
    ))
}

/// The harmonics of a record of `n` samples at `fs`: which bins lie in the band and their
/// amplitudes (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bins {
    /// Harmonics `k = 1 … count` (one phase drawn for each).
    count: usize,
    /// Record length, s.
    duration_s: f64,
    /// Bin width `1/L`, cycles/m.
    dn: f64,
    /// The spatial band, cycles/m.
    band: (f64, f64),
    /// `Gd(n) = g·n^(−w)`.
    g: f64,
    w: f64,
}

impl Bins {
    fn new(spec: &RoadSpec, fs_hz: f64, n: usize) -> Result<Self, RoadError> {
        let v = positive("speed", spec.speed_m_s)?;
        positive("sampling rate", fs_hz)?;
        let (f1, f2) = spec.band_hz;
        let nyquist = 0.5 * fs_hz;
        if !(f1.is_finite() && f2.is_finite() && 0.0 < f1 && f1 < f2 && f2 < nyquist) {
            return Err(RoadError::Band {
                f1_hz: f1,
                f2_hz: f2,
                nyquist_hz: nyquist,
            });
        }
        let duration = n as f64 / fs_hz;
        if duration * f1 < 1.0 {
            return Err(RoadError::RecordTooShort {
                duration_s: duration,
                f1_hz: f1,
            });
        }
        let w = spec.psd.waviness();
        Ok(Bins {
            count: (n / 2).saturating_sub(1),
            duration_s: duration,
            dn: 1.0 / (v * duration),
            band: (f1 / v, f2 / v),
            g: spec.psd.gd0_m3() * ride_iso::N0_CYCLES_PER_M.powf(w),
            w,
        })
    }

    /// At most the harmonics inside the band: those whose bins reach `[n1, n2]`.
    fn in_band_bound(&self) -> usize {
        let (n1, n2) = self.band;
        let in_band =
            ((n2 / self.dn + 1.5).min(self.count as f64) - (n1 / self.dn - 1.5).max(0.0)).max(0.0);
        in_band as usize + 1
    }

    /// Draws the phases of every harmonic in ascending `k` (also outside the band) from `rng`
    /// and hands each in-band one to `f`: `k`, its 53 random bits and its amplitude `A_k`.
    #[inline(always)]
    fn draw(&self, rng: &mut Xoshiro256PlusPlus, mut f: impl FnMut(usize, u64, f64)) {
        let (dn, (n1, n2)) = (self.dn, self.band);
        for i in 0..self.count {
            let bits = rng.next_u64() >> 11;
            let k = i + 1;
            let centre = k as f64 * dn;
            let (a, b) = ((centre - 0.5 * dn).max(n1), (centre + 0.5 * dn).min(n2));
            if a >= b {
                continue;
            }
            f(
                k,
                bits,
                (2.0 * power_law_integral(self.g, self.w, a, b)).sqrt(),
            );
        }
    }

    /// Harmonic `k` with phase bits `bits` and amplitude `amplitude`.
    fn harmonic(&self, k: usize, bits: u64, amplitude: f64) -> Harmonic {
        Harmonic {
            frequency_hz: k as f64 / self.duration_s,
            amplitude_m: amplitude,
            phase_rad: 2.0 * std::f64::consts::PI * to_unit(bits),
        }
    }

    /// The deterministic amplitudes' harmonics, drawn again from the seed.
    fn deterministic_harmonics(&self, seed: u64) -> Vec<Harmonic> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut v = Vec::with_capacity(self.in_band_bound());
        self.draw(&mut rng, |k, bits, a| v.push(self.harmonic(k, bits, a)));
        v
    }
}

/// A synthesised random road record: samples at `t_j = j/fs`, periodic with its length.
///
/// With deterministic amplitudes the list of harmonics is not kept by the synthesis (at 24 bytes
/// a harmonic it was a fifth of the synthesis's memory): [`RandomRoad::harmonics`] draws it
/// again from the seed the first time it is asked for, the same numbers bit for bit.
#[derive(Debug, Clone)]
pub struct RandomRoad {
    spec: RoadSpec,
    fs_hz: f64,
    samples: Vec<f64>,
    bins: Bins,
    harmonic_count: usize,
    harmonics: std::sync::OnceLock<Vec<Harmonic>>,
    band_mean_square_m2: f64,
}

impl PartialEq for RandomRoad {
    fn eq(&self, other: &Self) -> bool {
        self.spec == other.spec
            && self.fs_hz == other.fs_hz
            && self.samples == other.samples
            && self.band_mean_square_m2 == other.band_mean_square_m2
            && self.harmonics() == other.harmonics()
    }
}

/// A vector of `len` copies of `value`, or [`RoadError::OutOfMemory`] instead of an abort.
fn try_filled<T: Clone>(len: usize, value: T, samples: usize) -> Result<Vec<T>, RoadError> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| RoadError::OutOfMemory {
            samples,
            bytes: len.saturating_mul(std::mem::size_of::<T>()),
        })?;
    v.resize(len, value);
    Ok(v)
}

/// `u ∈ [0, 1)` with 53 random bits.
fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    to_unit(rng.next_u64() >> 11)
}

/// `m·2⁻⁵³` for a 53-bit `m`.
fn to_unit(m53: u64) -> f64 {
    m53 as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Bits of the phasor table's index.
const TABLE_BITS: u32 = 10;

/// `e^{2πij/1024}`, `j < 1024`.
fn phasor_table() -> &'static [Complex64] {
    static TABLE: std::sync::OnceLock<Vec<Complex64>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let n = 1usize << TABLE_BITS;
        (0..n)
            .map(|j| {
                let a = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
                Complex64::new(a.cos(), a.sin())
            })
            .collect()
    })
}

/// `e^{2πiu}` for `u = m·2⁻⁵³`: the table entry of the top 10 bits times `e^{iθ}` of the rest,
/// `0 ≤ θ < 2π/1024`, by its Taylor series to degree 7 (truncation below 6·10⁻²⁰).
fn unit_phasor(m53: u64, table: &[Complex64]) -> Complex64 {
    let shift = 53 - TABLE_BITS;
    let j = (m53 >> shift) as usize;
    let rest = m53 & ((1u64 << shift) - 1);
    let t = 2.0 * std::f64::consts::PI * to_unit(rest);
    let t2 = t * t;
    let cos = 1.0 - t2 * (0.5 - t2 * (1.0 / 24.0 - t2 * (1.0 / 720.0)));
    let sin = t * (1.0 - t2 * (1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 * (1.0 / 5040.0))));
    table[j] * Complex64::new(cos, sin)
}

/// `∫_a^b G n^(−w) dn`.
fn power_law_integral(g: f64, w: f64, a: f64, b: f64) -> f64 {
    if (w - 1.0).abs() < 1e-12 {
        g * (b / a).ln()
    } else if w == 2.0 {
        // ISO 8608's waviness: n^-1 without two powf.
        g * (1.0 / a - 1.0 / b)
    } else {
        g * (b.powf(1.0 - w) - a.powf(1.0 - w)) / (1.0 - w)
    }
}

impl RandomRoad {
    /// Synthesises `n` samples at `fs_hz` (see the module documentation).
    pub fn synthesise(spec: &RoadSpec, fs_hz: f64, n: usize) -> Result<Self, RoadError> {
        let bins = Bins::new(spec, fs_hz, n)?;
        let deterministic = spec.amplitudes == Amplitudes::Deterministic;
        // Every buffer sized by the input is allocated fallibly (no abort on a huge record).
        let mut harmonics = Vec::new();
        if !deterministic {
            let bound = bins.in_band_bound();
            harmonics
                .try_reserve_exact(bound)
                .map_err(|_| RoadError::OutOfMemory {
                    samples: n,
                    bytes: bound * std::mem::size_of::<Harmonic>(),
                })?;
        }
        // The half spectrum of a real inverse FFT of length n: bins 0..=n/2. Planning it (its
        // twiddles: ≈ n sin_cos) and touching its output buffers take as long as drawing the
        // phases, so they run on a second thread meanwhile (inline when no thread can be
        // started).
        let half = if n > 0 { n / 2 + 1 } else { 0 };
        let draw = move || -> Result<(Vec<Complex64>, Vec<Harmonic>, usize), RoadError> {
            let mut spectrum = try_filled(half, Complex64::new(0.0, 0.0), n)?;
            let table = phasor_table();
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(spec.seed);
            let mut count = 0;
            // X_k = (A_k/2) e^{iφ_k}: the real inverse FFT adds the conjugate bin, so that
            // y_j = Σ A_k cos(2π jk/N + φ_k). Deterministic amplitudes are final here.
            bins.draw(&mut rng, |k, bits, amplitude| {
                spectrum[k] = unit_phasor(bits, table);
                count += 1;
                if deterministic {
                    spectrum[k] *= 0.5 * amplitude;
                } else {
                    harmonics.push(bins.harmonic(k, bits, amplitude));
                }
            });
            if !deterministic {
                // The Rayleigh draws follow all the phases.
                for h in &mut harmonics {
                    h.amplitude_m *= (-(1.0 - uniform(&mut rng)).ln()).sqrt();
                    let k = (h.frequency_hz * bins.duration_s).round() as usize;
                    spectrum[k] *= 0.5 * h.amplitude_m;
                }
            }
            Ok((spectrum, harmonics, count))
        };
        // The planning thread takes longer: the drawing thread also touches the output buffer.
        let (c2r, drawn) = std::thread::scope(|scope| {
            let planning = std::thread::Builder::new().spawn_scoped(scope, || plan_inverse(n));
            let drawn = draw().and_then(|d| Ok((d, try_filled(n, 0.0, n)?)));
            let c2r = match planning.map(|p| p.join()) {
                Ok(Ok(c2r)) => c2r,
                _ => plan_inverse(n),
            };
            (c2r, drawn)
        });
        let ((mut spectrum, harmonics, harmonic_count), mut samples) = drawn?;
        // No scratch for the lengths of the paper's records (0 for 120 000, 720 000, 2 880 000).
        let scratch_len = c2r.as_ref().map_or(0, |f| f.get_scratch_len());
        let mut scratch = try_filled(scratch_len, Complex64::new(0.0, 0.0), n)?;
        inverse(c2r.as_deref(), &mut spectrum, &mut samples, &mut scratch);
        Ok(RandomRoad {
            spec: *spec,
            fs_hz,
            samples,
            bins,
            harmonic_count,
            harmonics: match deterministic {
                true => std::sync::OnceLock::new(),
                false => std::sync::OnceLock::from(harmonics),
            },
            band_mean_square_m2: power_law_integral(bins.g, bins.w, bins.band.0, bins.band.1),
        })
    }

    /// The roads under several contacts of a vehicle, synthesised together (see
    /// [`ContactPlacement`]): contact `i` sees `y_{t(i)}(t + τ_i)` with `τ_i = advance_s`, the
    /// track `t(i) = 0` the road of [`RandomRoad::synthesise`] (same seed, same phases), the track
    /// 1 the road whose harmonic `k` is `A_k·(c_k cos(θ_k) − σ_k √(1 − c_k²) sin(θ_k))`, with
    /// `θ_k = 2π f_k t + φ_k`, `c_k = coherence(f_k/v)` (cycles/m) and a sign `σ_k = ±1` drawn
    /// per harmonic (the top bit of one more draw of the generator, in ascending `k`, after the
    /// phases and the Rayleigh draws). Per harmonic both tracks have the amplitude `A_k` and their
    /// co-spectrum is `c_k·A_k²/2`: exactly the one-sided cross-PSD `c(n)·G` of the bin; the
    /// quadrature part `±√(1 − c_k²)·A_k²/2` alternates in sign at random, so that it averages
    /// out of every response. With `c_k = 1` track 1 is track 0, bit for bit.
    ///
    /// # Errors
    /// As [`RandomRoad::synthesise`].
    pub fn synthesise_contacts(
        spec: &RoadSpec,
        fs_hz: f64,
        n: usize,
        contacts: &[ContactPlacement],
        coherence: &dyn Fn(f64) -> f64,
    ) -> Result<Vec<RandomRoad>, RoadError> {
        let base = RandomRoad::synthesise(spec, fs_hz, n)?;
        let duration = n as f64 / fs_hz;
        // The signs, drawn after every draw `synthesise` made.
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(spec.seed);
        let count = (n / 2).saturating_sub(1);
        let draws = count
            + if spec.amplitudes == Amplitudes::Rayleigh {
                base.harmonic_count
            } else {
                0
            };
        for _ in 0..draws {
            rng.next_u64();
        }
        let mixing: Vec<Complex64> = base
            .harmonics()
            .iter()
            .map(|h| {
                let c = coherence(h.frequency_hz / spec.speed_m_s).clamp(0.0, 1.0);
                let sign = if rng.next_u64() >> 63 == 1 { -1.0 } else { 1.0 };
                Complex64::new(c, sign * (1.0 - c * c).max(0.0).sqrt())
            })
            .collect();
        let mut planner = RealFftPlanner::<f64>::new();
        let c2r = (n > 0).then(|| planner.plan_fft_inverse(n));
        let half = c2r.as_ref().map_or(0, |f| f.complex_len());
        let mut out = Vec::with_capacity(contacts.len());
        for p in contacts {
            let right = p.track == 1;
            if p.advance_s == 0.0 && (!right || mixing.iter().all(|m| m.re == 1.0)) {
                out.push(base.clone());
                continue;
            }
            let mut spectrum = try_filled(half, Complex64::new(0.0, 0.0), n)?;
            let mut harmonics = base.harmonics().to_vec();
            for (h, m) in harmonics.iter_mut().zip(&mixing) {
                let k = (h.frequency_hz * duration).round() as usize;
                let mut shift = Complex64::from_polar(
                    1.0,
                    2.0 * std::f64::consts::PI * h.frequency_hz * p.advance_s,
                );
                if right && m.re != 1.0 {
                    shift *= m;
                }
                let x = Complex64::from_polar(0.5 * h.amplitude_m, h.phase_rad) * shift;
                spectrum[k] = x;
                h.phase_rad = x.arg();
                h.amplitude_m = 2.0 * x.norm();
            }
            let scratch_len = c2r.as_ref().map_or(0, |f| f.get_scratch_len());
            let (mut samples, mut scratch) = buffers(n, scratch_len)?;
            inverse(c2r.as_deref(), &mut spectrum, &mut samples, &mut scratch);
            out.push(RandomRoad {
                samples,
                harmonics: std::sync::OnceLock::from(harmonics),
                ..base.clone()
            });
        }
        Ok(out)
    }

    /// What was synthesised.
    pub fn spec(&self) -> &RoadSpec {
        &self.spec
    }

    /// Sampling rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The samples `y(t_j)`, m.
    pub fn samples(&self) -> &[f64] {
        &self.samples
    }

    /// Sample `k`, periodically extended (0 for an empty record).
    pub fn sample(&self, k: usize) -> f64 {
        if self.samples.is_empty() {
            0.0
        } else {
            self.samples[k % self.samples.len()]
        }
    }

    /// The harmonics inside the band, ascending in frequency (with deterministic amplitudes
    /// drawn again from the seed on the first call: a pass over the phases, no transform).
    pub fn harmonics(&self) -> &[Harmonic] {
        self.harmonics
            .get_or_init(|| self.bins.deterministic_harmonics(self.spec.seed))
    }

    /// The number of harmonics inside the band (without building their list).
    pub fn harmonic_count(&self) -> usize {
        self.harmonic_count
    }

    /// `∫ Gd(n) dn` over the generated spatial band, m²: the record's mean square for deterministic
    /// amplitudes.
    pub fn band_mean_square_m2(&self) -> f64 {
        self.band_mean_square_m2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table phasor against `sin_cos` of the angle `2πu` rounded to f64 (itself up to 4.4e-16
    /// off near 2π): within 1e-15 on the table's edges and on 10⁵ random angles (observed 8.9e-16).
    #[test]
    fn unit_phasor_equals_sin_cos_within_two_ulp() {
        let table = phasor_table();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        let edges = (0..1024u64).flat_map(|j| {
            let s = 1u64 << (53 - TABLE_BITS);
            [j * s, j * s + s - 1]
        });
        let random = (0..100_000).map(|_| rng.next_u64() >> 11);
        let mut worst: f64 = 0.0;
        for m in edges.chain(random) {
            let p = unit_phasor(m, table);
            let (s, c) = (2.0 * std::f64::consts::PI * to_unit(m)).sin_cos();
            worst = worst.max((p.re - c).abs()).max((p.im - s).abs());
        }
        assert!(worst <= 1e-15, "largest deviation {worst:e}");
    }
}
