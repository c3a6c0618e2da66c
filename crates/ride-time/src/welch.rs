//! Welch's PSD and cross-spectrum estimates: Hann-windowed segments with 50 % overlap, averaged
//! periodograms.
//!
//! Segments of `L` samples (even) start every `L/2` samples; each has its mean removed, is
//! multiplied by the periodic Hann window `w_i = ½ − ½ cos(2π i/L)` and transformed (rustfft). The
//! estimate is one-sided with density scaling, in units²/Hz:
//! `P_k = c_k Σ_segments |X_k|² / (K · fs · Σ w_i²)`, `c_k = 2` for `0 < k < L/2` and 1 at DC and
//! Nyquist, at `f_k = k·fs/L`, `k = 0 … L/2` — the conventions of `scipy.signal.welch` with its
//! defaults (`window='hann'`, `detrend='constant'`, `scaling='density'`). Samples after the last
//! whole segment are not used. [`Welch`] accumulates on the fly in `O(L)` memory.
//!
//! ## Cross-spectrum, transmissibility and coherence
//! [`CrossWelch`] runs the same segments over a pair `(x, y)` (input, output) and accumulates
//! `G_xx`, `G_yy` and the cross-spectrum `G_xy = c_k Σ conj(X_k)·Y_k / (K · fs · Σ w_i²)`: the
//! convention of `scipy.signal.csd(x, y)`, so that for `y = h ∗ x` the ratio is `H(f)`, not its
//! conjugate. From them ([`CrossSpectrum::transmissibility`]) the **H1 estimator**
//! `H1 = G_xy / G_xx` (magnitude, and phase in degrees in (−180, 180]: the phase of `y` relative to
//! `x`) and the **coherence** `γ² = |G_xy|² / (G_xx G_yy)` (`scipy.signal.coherence`), which is 1
//! for a noiseless linear pair and falls where noise, leakage or non-linearity enter. H1 is unbiased
//! by noise on the output, biased low by noise on the input.
use std::fmt;
use std::sync::Arc;

use rustfft::{num_complex::Complex64, Fft, FftPlanner};

/// A one-sided PSD estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Frequencies `k·fs/L`, Hz.
    pub frequency_hz: Vec<f64>,
    /// Density, units²/Hz.
    pub density: Vec<f64>,
    /// Number of averaged segments.
    pub segments: usize,
}

/// Why a Welch estimate could not be set up.
#[derive(Debug, Clone, PartialEq)]
pub enum WelchError {
    /// A segment length that is not even and ≥ 4.
    SegmentLength(usize),
    /// A sampling rate that is not finite and > 0.
    SamplingRate(f64),
}

impl fmt::Display for WelchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WelchError::SegmentLength(l) => {
                write!(f, "Welch segment length {l}: must be even and >= 4")
            }
            WelchError::SamplingRate(fs) => {
                write!(f, "sampling rate {fs} Hz: must be finite and > 0")
            }
        }
    }
}

impl std::error::Error for WelchError {}

/// The common part of [`Welch`] and [`CrossWelch`]: the window, its power and the FFT plan, and
/// the transform of one segment (mean removed, Hann-windowed).
struct Segmenter {
    fs_hz: f64,
    window: Vec<f64>,
    window_power: f64,
    fft: Arc<dyn Fft<f64>>,
}

impl Segmenter {
    fn new(fs_hz: f64, segment_len: usize) -> Result<Self, WelchError> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(WelchError::SamplingRate(fs_hz));
        }
        if segment_len < 4 || segment_len % 2 != 0 {
            return Err(WelchError::SegmentLength(segment_len));
        }
        let window: Vec<f64> = (0..segment_len)
            .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / segment_len as f64).cos())
            .collect();
        let window_power = window.iter().map(|w| w * w).sum();
        Ok(Segmenter {
            fs_hz,
            window_power,
            fft: FftPlanner::new().plan_fft_forward(segment_len),
            window,
        })
    }

    fn len(&self) -> usize {
        self.window.len()
    }

    /// Mean removed, windowed and transformed into `work` (of the segment's length).
    fn transform(&self, segment: &[f64], work: &mut [Complex64]) {
        let mean = segment.iter().sum::<f64>() / segment.len() as f64;
        for ((w, &b), &win) in work.iter_mut().zip(segment).zip(&self.window) {
            *w = Complex64::new((b - mean) * win, 0.0);
        }
        self.fft.process(work);
    }

    /// `f_k = k·fs/L`, `k = 0 … L/2`.
    fn frequencies(&self) -> Vec<f64> {
        let l = self.len();
        (0..=l / 2)
            .map(|k| k as f64 * self.fs_hz / l as f64)
            .collect()
    }

    /// The one-sided density scale of bin `k` after `segments` segments: `c_k / (K fs Σw²)`.
    fn scale(&self, segments: usize, k: usize) -> f64 {
        let l = self.len();
        let one_sided = if k == 0 || k == l / 2 { 1.0 } else { 2.0 };
        one_sided / (segments.max(1) as f64 * self.fs_hz * self.window_power)
    }
}

/// A streaming Welch estimator of one signal.
pub struct Welch {
    core: Segmenter,
    buffer: Vec<f64>,
    power: Vec<f64>,
    segments: usize,
    work: Vec<Complex64>,
}

impl fmt::Debug for Welch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Welch")
            .field("fs_hz", &self.core.fs_hz)
            .field("segment", &self.core.len())
            .field("segments", &self.segments)
            .finish()
    }
}

impl Welch {
    /// An estimator with segments of `segment_len` samples at `fs_hz`.
    ///
    /// # Errors
    /// [`WelchError::SamplingRate`] unless `fs_hz` is finite and > 0; [`WelchError::SegmentLength`]
    /// unless `segment_len` is even and ≥ 4.
    pub fn new(fs_hz: f64, segment_len: usize) -> Result<Self, WelchError> {
        let core = Segmenter::new(fs_hz, segment_len)?;
        Ok(Welch {
            buffer: Vec::with_capacity(segment_len),
            power: vec![0.0; segment_len / 2 + 1],
            segments: 0,
            work: vec![Complex64::new(0.0, 0.0); segment_len],
            core,
        })
    }

    /// Adds one sample.
    pub fn push(&mut self, x: f64) {
        self.buffer.push(x);
        let l = self.core.len();
        if self.buffer.len() == l {
            self.core.transform(&self.buffer, &mut self.work);
            for (p, w) in self.power.iter_mut().zip(&self.work) {
                *p += w.norm_sqr();
            }
            self.segments += 1;
            self.buffer.drain(..l / 2);
        }
    }

    /// The estimate so far (zeros before the first whole segment).
    pub fn finish(&self) -> Psd {
        Psd {
            frequency_hz: self.core.frequencies(),
            density: self
                .power
                .iter()
                .enumerate()
                .map(|(k, p)| p * self.core.scale(self.segments, k))
                .collect(),
            segments: self.segments,
        }
    }
}

/// One-sided auto- and cross-spectral densities of a pair `(x, y)`, at the Welch frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossSpectrum {
    /// Frequencies `k·fs/L`, `k = 0 … L/2`, Hz.
    pub frequency_hz: Vec<f64>,
    /// `G_xx`, units of `x`²/Hz.
    pub gxx: Vec<f64>,
    /// `G_yy`, units of `y`²/Hz.
    pub gyy: Vec<f64>,
    /// `G_xy` (`conj(X)·Y`, scipy's `csd(x, y)`), units of `x`·`y`/Hz.
    pub gxy: Vec<Complex64>,
    /// Number of averaged segments.
    pub segments: usize,
}

/// The H1 transmissibility estimate `y/x` and the coherence, at the Welch frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct Transmissibility {
    /// Frequencies `k·fs/L`, Hz.
    pub frequency_hz: Vec<f64>,
    /// `|H1| = |G_xy| / G_xx` (0 where `G_xx = 0`).
    pub magnitude: Vec<f64>,
    /// `arg H1`, degrees in (−180, 180]: the phase of `y` relative to `x` (0 where `G_xx = 0`).
    pub phase_deg: Vec<f64>,
    /// `γ² = |G_xy|² / (G_xx G_yy)`, in [0, 1] (0 where either auto-spectrum is 0).
    pub coherence: Vec<f64>,
    /// Number of averaged segments.
    pub segments: usize,
    /// Segment length `L`, samples.
    pub segment_samples: usize,
}

impl CrossSpectrum {
    /// H1 `= G_xy/G_xx`, its phase in degrees and the coherence `|G_xy|²/(G_xx G_yy)`.
    pub fn transmissibility(&self) -> Transmissibility {
        let n = self.frequency_hz.len();
        let mut magnitude = Vec::with_capacity(n);
        let mut phase_deg = Vec::with_capacity(n);
        let mut coherence = Vec::with_capacity(n);
        for k in 0..n {
            let (gxx, gyy, gxy) = (self.gxx[k], self.gyy[k], self.gxy[k]);
            if gxx > 0.0 {
                let h = gxy / gxx;
                magnitude.push(h.norm());
                phase_deg.push(phase_degrees(h));
            } else {
                magnitude.push(0.0);
                phase_deg.push(0.0);
            }
            coherence.push(if gxx > 0.0 && gyy > 0.0 {
                (gxy.norm_sqr() / (gxx * gyy)).min(1.0)
            } else {
                0.0
            });
        }
        Transmissibility {
            frequency_hz: self.frequency_hz.clone(),
            magnitude,
            phase_deg,
            coherence,
            segments: self.segments,
            segment_samples: 2 * (n.max(1) - 1),
        }
    }
}

/// The argument of `z` in degrees, in (−180, 180].
fn phase_degrees(z: Complex64) -> f64 {
    let p = z.im.atan2(z.re).to_degrees();
    if p <= -180.0 {
        p + 360.0
    } else {
        p
    }
}

/// A streaming Welch estimator of a pair `(x, y)`: auto-spectra, cross-spectrum, H1 and coherence
/// (see the module documentation). Memory `O(L)`.
pub struct CrossWelch {
    core: Segmenter,
    x: Vec<f64>,
    y: Vec<f64>,
    gxx: Vec<f64>,
    gyy: Vec<f64>,
    gxy: Vec<Complex64>,
    segments: usize,
    work_x: Vec<Complex64>,
    work_y: Vec<Complex64>,
}

impl fmt::Debug for CrossWelch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CrossWelch")
            .field("fs_hz", &self.core.fs_hz)
            .field("segment", &self.core.len())
            .field("segments", &self.segments)
            .finish()
    }
}

impl CrossWelch {
    /// An estimator with segments of `segment_len` samples at `fs_hz`.
    ///
    /// # Errors
    /// As [`Welch::new`].
    pub fn new(fs_hz: f64, segment_len: usize) -> Result<Self, WelchError> {
        let core = Segmenter::new(fs_hz, segment_len)?;
        let bins = segment_len / 2 + 1;
        let zero = Complex64::new(0.0, 0.0);
        Ok(CrossWelch {
            x: Vec::with_capacity(segment_len),
            y: Vec::with_capacity(segment_len),
            gxx: vec![0.0; bins],
            gyy: vec![0.0; bins],
            gxy: vec![zero; bins],
            segments: 0,
            work_x: vec![zero; segment_len],
            work_y: vec![zero; segment_len],
            core,
        })
    }

    /// Segment length `L`, samples.
    pub fn segment_samples(&self) -> usize {
        self.core.len()
    }

    /// Whole segments averaged so far.
    pub fn segments(&self) -> usize {
        self.segments
    }

    /// Adds one sample of the input `x` and the output `y`.
    pub fn push(&mut self, x: f64, y: f64) {
        self.x.push(x);
        self.y.push(y);
        let l = self.core.len();
        if self.x.len() == l {
            self.core.transform(&self.x, &mut self.work_x);
            self.core.transform(&self.y, &mut self.work_y);
            for k in 0..self.gxx.len() {
                let (a, b) = (self.work_x[k], self.work_y[k]);
                self.gxx[k] += a.norm_sqr();
                self.gyy[k] += b.norm_sqr();
                self.gxy[k] += a.conj() * b;
            }
            self.segments += 1;
            self.x.drain(..l / 2);
            self.y.drain(..l / 2);
        }
    }

    /// The densities so far (zeros before the first whole segment).
    pub fn finish(&self) -> CrossSpectrum {
        let scale = |k| self.core.scale(self.segments, k);
        CrossSpectrum {
            frequency_hz: self.core.frequencies(),
            gxx: (0..self.gxx.len())
                .map(|k| self.gxx[k] * scale(k))
                .collect(),
            gyy: (0..self.gyy.len())
                .map(|k| self.gyy[k] * scale(k))
                .collect(),
            gxy: (0..self.gxy.len())
                .map(|k| self.gxy[k] * scale(k))
                .collect(),
            segments: self.segments,
        }
    }
}

/// Welch's estimate of a whole signal (see the module documentation).
///
/// # Errors
/// As [`Welch::new`].
pub fn welch(signal: &[f64], fs_hz: f64, segment_len: usize) -> Result<Psd, WelchError> {
    let mut w = Welch::new(fs_hz, segment_len)?;
    for &x in signal {
        w.push(x);
    }
    Ok(w.finish())
}

/// Welch's cross-spectrum of a whole pair `(x, y)` (input, output), over their common length.
///
/// # Errors
/// As [`Welch::new`].
pub fn cross_welch(
    x: &[f64],
    y: &[f64],
    fs_hz: f64,
    segment_len: usize,
) -> Result<CrossSpectrum, WelchError> {
    let mut w = CrossWelch::new(fs_hz, segment_len)?;
    for (&a, &b) in x.iter().zip(y) {
        w.push(a, b);
    }
    Ok(w.finish())
}
