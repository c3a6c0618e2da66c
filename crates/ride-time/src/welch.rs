//! Welch's PSD estimate: Hann-windowed segments with 50 % overlap, averaged periodograms.
//!
//! Segments of `L` samples (even) start every `L/2` samples; each has its mean removed, is
//! multiplied by the periodic Hann window `w_i = ½ − ½ cos(2π i/L)` and transformed (rustfft). The
//! estimate is one-sided with density scaling, in units²/Hz:
//! `P_k = c_k Σ_segments |X_k|² / (K · fs · Σ w_i²)`, `c_k = 2` for `0 < k < L/2` and 1 at DC and
//! Nyquist, at `f_k = k·fs/L`, `k = 0 … L/2` — the conventions of `scipy.signal.welch` with its
//! defaults (`window='hann'`, `detrend='constant'`, `scaling='density'`). Samples after the last
//! whole segment are not used. [`Welch`] accumulates on the fly in `O(L)` memory.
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

/// A streaming Welch estimator of one signal.
pub struct Welch {
    fs_hz: f64,
    window: Vec<f64>,
    window_power: f64,
    buffer: Vec<f64>,
    power: Vec<f64>,
    segments: usize,
    fft: Arc<dyn Fft<f64>>,
    work: Vec<Complex64>,
}

impl fmt::Debug for Welch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Welch")
            .field("fs_hz", &self.fs_hz)
            .field("segment", &self.window.len())
            .field("segments", &self.segments)
            .finish()
    }
}

impl Welch {
    /// An estimator with segments of `segment_len` samples at `fs_hz`.
    pub fn new(fs_hz: f64, segment_len: usize) -> Result<Self, WelchError> {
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
        Ok(Welch {
            fs_hz,
            window_power,
            buffer: Vec::with_capacity(segment_len),
            power: vec![0.0; segment_len / 2 + 1],
            segments: 0,
            fft: FftPlanner::new().plan_fft_forward(segment_len),
            work: vec![Complex64::new(0.0, 0.0); segment_len],
            window,
        })
    }

    /// Adds one sample.
    pub fn push(&mut self, x: f64) {
        self.buffer.push(x);
        let l = self.window.len();
        if self.buffer.len() == l {
            let mean = self.buffer.iter().sum::<f64>() / l as f64;
            for ((w, &b), &win) in self.work.iter_mut().zip(&self.buffer).zip(&self.window) {
                *w = Complex64::new((b - mean) * win, 0.0);
            }
            self.fft.process(&mut self.work);
            for (p, w) in self.power.iter_mut().zip(&self.work) {
                *p += w.norm_sqr();
            }
            self.segments += 1;
            self.buffer.drain(..l / 2);
        }
    }

    /// The estimate so far (zeros before the first whole segment).
    pub fn finish(&self) -> Psd {
        let l = self.window.len();
        let scale = 1.0 / (self.segments.max(1) as f64 * self.fs_hz * self.window_power);
        Psd {
            frequency_hz: (0..=l / 2)
                .map(|k| k as f64 * self.fs_hz / l as f64)
                .collect(),
            density: self
                .power
                .iter()
                .enumerate()
                .map(|(k, p)| p * scale * if k == 0 || k == l / 2 { 1.0 } else { 2.0 })
                .collect(),
            segments: self.segments,
        }
    }
}

/// Welch's estimate of a whole signal (see the module documentation).
pub fn welch(signal: &[f64], fs_hz: f64, segment_len: usize) -> Result<Psd, WelchError> {
    let mut w = Welch::new(fs_hz, segment_len)?;
    for &x in signal {
        w.push(x);
    }
    Ok(w.finish())
}
