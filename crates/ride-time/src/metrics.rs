//! Time metrics over a window, accumulated on the fly (constant memory), and the seed paper's ratios.
use ride_model::Roles;

use crate::Sample;

/// Streaming max, min and mean-square accumulators per DOF over the samples with index ≥ `start`.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    start: usize,
    count: usize,
    max: Vec<f64>,
    min: Vec<f64>,
    sum_sq: Vec<f64>,
    sum_4: Vec<f64>,
    road_sum_sq: f64,
}

/// [`Metrics`] in fixed-size arrays, accumulated inside a stepping kernel: the same operations in
/// the same order as [`Metrics::observe`] (so the same bits), compiled with the kernel's SIMD
/// level. Lanes past the model's outputs see zeros and are dropped when stored back.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FixedMetrics<const P: usize> {
    start: usize,
    count: usize,
    max: [f64; P],
    min: [f64; P],
    sum_sq: [f64; P],
    sum_4: [f64; P],
    road_sum_sq: f64,
}

impl<const P: usize> FixedMetrics<P> {
    /// Adds the sample `index` (road `y`, outputs `acc`), in `simd`'s vectors: a compare and a
    /// select per extreme (the comparisons of [`Metrics::observe`], so a NaN never replaces an
    /// extreme), then the squares and fourth powers added, lane by lane; the lanes past the last
    /// full vector as scalars, the same operations.
    #[inline(always)]
    pub(crate) fn observe<Sm: pulp::Simd>(
        &mut self,
        simd: Sm,
        index: usize,
        y: f64,
        acc: &[f64; P],
    ) {
        if index < self.start {
            return;
        }
        self.count += 1;
        self.road_sum_sq += y * y;
        let (a, a_tail) = Sm::as_simd_f64s(acc);
        let (max, max_tail) = Sm::as_mut_simd_f64s(&mut self.max);
        let (min, min_tail) = Sm::as_mut_simd_f64s(&mut self.min);
        let (s2, s2_tail) = Sm::as_mut_simd_f64s(&mut self.sum_sq);
        let (s4, s4_tail) = Sm::as_mut_simd_f64s(&mut self.sum_4);
        for ((((&a, max), min), s2), s4) in a.iter().zip(max).zip(min).zip(s2).zip(s4) {
            *max = simd.select_f64s(simd.greater_than_f64s(a, *max), a, *max);
            *min = simd.select_f64s(simd.less_than_f64s(a, *min), a, *min);
            let a2 = simd.mul_f64s(a, a);
            *s2 = simd.add_f64s(*s2, a2);
            *s4 = simd.add_f64s(*s4, simd.mul_f64s(a2, a2));
        }
        let tails = a_tail
            .iter()
            .zip(max_tail)
            .zip(min_tail)
            .zip(s2_tail)
            .zip(s4_tail);
        for ((((&a, max), min), s2), s4) in tails {
            *max = if a > *max { a } else { *max };
            *min = if a < *min { a } else { *min };
            let a2 = a * a;
            *s2 += a2;
            *s4 += a2 * a2;
        }
    }
}

/// The metrics of a window, DOF order.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Samples in the window.
    pub samples: usize,
    /// Largest acceleration per DOF, m/s².
    pub max_m_s2: Vec<f64>,
    /// Smallest (most negative) acceleration per DOF, m/s².
    pub min_m_s2: Vec<f64>,
    /// RMS acceleration per DOF, m/s².
    pub rms_m_s2: Vec<f64>,
    /// Unweighted vibration dose value `(Σ a⁴ Δt)^¼` per DOF, m/s^1.75.
    pub vdv_m_s175: Vec<f64>,
    /// Crest factor `max |a| / RMS` per DOF (0 where the RMS is 0).
    pub crest_factor: Vec<f64>,
    /// RMS of the road displacement over the window, m.
    pub road_rms_m: f64,
    /// SEAT = RMS(seat surface)/RMS(seat base), when both roles exist and the base moves.
    pub seat: Option<f64>,
    /// STHT = RMS(head)/RMS(seat surface), when both roles exist and the seat moves.
    pub stht: Option<f64>,
}

impl Metrics {
    /// Accumulators for `dofs` DOFs that ignore samples with index < `start` (the settle time).
    pub fn new(dofs: usize, start: usize) -> Self {
        Metrics {
            start,
            count: 0,
            max: vec![f64::NEG_INFINITY; dofs],
            min: vec![f64::INFINITY; dofs],
            sum_sq: vec![0.0; dofs],
            sum_4: vec![0.0; dofs],
            road_sum_sq: 0.0,
        }
    }

    /// Adds one sample.
    #[inline(always)]
    pub fn observe(&mut self, s: &Sample<'_>) {
        if s.index < self.start {
            return;
        }
        self.count += 1;
        self.road_sum_sq += s.road_m * s.road_m;
        let acc = s.acceleration_m_s2;
        let n = acc.len().min(self.max.len());
        // Zipped slices of one length: no bounds checks, and a plain compare for max/min (a NaN
        // acceleration still poisons the sums, which the callers check for finiteness).
        for ((((&a, max), min), s2), s4) in acc[..n]
            .iter()
            .zip(&mut self.max[..n])
            .zip(&mut self.min[..n])
            .zip(&mut self.sum_sq[..n])
            .zip(&mut self.sum_4[..n])
        {
            if a > *max {
                *max = a;
            }
            if a < *min {
                *min = a;
            }
            let a2 = a * a;
            *s2 += a2;
            *s4 += a2 * a2;
        }
    }

    /// Samples in the window so far.
    pub fn samples(&self) -> usize {
        self.count
    }

    /// The accumulators in fixed-size arrays for a stepping kernel with `P ≥ dofs` output lanes.
    pub(crate) fn to_fixed<const P: usize>(&self) -> FixedMetrics<P> {
        let mut f = FixedMetrics {
            start: self.start,
            count: self.count,
            max: [f64::NEG_INFINITY; P],
            min: [f64::INFINITY; P],
            sum_sq: [0.0; P],
            sum_4: [0.0; P],
            road_sum_sq: self.road_sum_sq,
        };
        let n = self.max.len().min(P);
        f.max[..n].copy_from_slice(&self.max[..n]);
        f.min[..n].copy_from_slice(&self.min[..n]);
        f.sum_sq[..n].copy_from_slice(&self.sum_sq[..n]);
        f.sum_4[..n].copy_from_slice(&self.sum_4[..n]);
        f
    }

    /// Takes back the accumulators of a kernel's run (its first `dofs` lanes).
    pub(crate) fn take_fixed<const P: usize>(&mut self, f: &FixedMetrics<P>) {
        let n = self.max.len().min(P);
        self.count = f.count;
        self.road_sum_sq = f.road_sum_sq;
        self.max[..n].copy_from_slice(&f.max[..n]);
        self.min[..n].copy_from_slice(&f.min[..n]);
        self.sum_sq[..n].copy_from_slice(&f.sum_sq[..n]);
        self.sum_4[..n].copy_from_slice(&f.sum_4[..n]);
    }

    /// The summary at sampling rate `fs_hz` (for the VDV) with the model's `roles`; `None` when the
    /// window is empty.
    pub fn summary(&self, fs_hz: f64, roles: Roles) -> Option<Summary> {
        if self.count == 0 {
            return None;
        }
        let n = self.count as f64;
        let rms: Vec<f64> = self.sum_sq.iter().map(|s| (s / n).sqrt()).collect();
        let ratio = |num: Option<usize>, den: Option<usize>| match (num, den) {
            (Some(a), Some(b)) if rms[b] > 0.0 => Some(rms[a] / rms[b]),
            _ => None,
        };
        Some(Summary {
            samples: self.count,
            crest_factor: (0..rms.len())
                .map(|d| {
                    let peak = self.max[d].abs().max(self.min[d].abs());
                    if rms[d] > 0.0 {
                        peak / rms[d]
                    } else {
                        0.0
                    }
                })
                .collect(),
            vdv_m_s175: self.sum_4.iter().map(|s| (s / fs_hz).powf(0.25)).collect(),
            seat: ratio(roles.seat_surface, roles.seat_base),
            stht: ratio(roles.head, roles.seat_surface),
            road_rms_m: (self.road_sum_sq / n).sqrt(),
            max_m_s2: self.max.clone(),
            min_m_s2: self.min.clone(),
            rms_m_s2: rms,
        })
    }
}
