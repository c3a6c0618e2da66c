//! The region of (SEAT, STHT) pairs any input spectrum can produce. With input power `p_i ≥ 0` at
//! frequencies `f_i`, `SEAT² = Σp|H_st|²/Σp|H_cf|²` and `STHT² = Σp|H_h|²/Σp|H_st|²`; normalising
//! `Σp|H_st|² = 1`, the pair `(1/SEAT², STHT²)` ranges over exactly the convex hull of the points
//! `(|H_cf/H_st|², |H_h/H_st|²)`: the feasible set of a linear program over non-negative spectral
//! weights.
use ride_freq::{FrequencyGrid, FrequencyResponse, Method};
use ride_model::Model;

use crate::error::{AnalysisError, Result};

/// The reachable region.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatSthtRegion {
    /// The hull in `(1/SEAT², STHT²)`, counter-clockwise.
    pub hull: Vec<(f64, f64)>,
    /// Its boundary mapped back to (SEAT, STHT), 40 points per edge, closed.
    pub boundary: (Vec<f64>, Vec<f64>),
}

impl SeatSthtRegion {
    /// The region of `model` (DOFs `h`, `st`, `cf`) on 4000 frequencies from 0.01 to 1000 Hz.
    pub fn of(model: &Model) -> Result<Self> {
        let need = |d: &str| {
            model
                .dof_index(d)
                .ok_or_else(|| AnalysisError::failed(format!("the SEAT-STHT region needs DOF {d}")))
        };
        let (h, st, cf) = (need("h")?, need("st")?, need("cf")?);
        let rg = FrequencyGrid::log(0.01, 1000.0, 4000);
        let rr =
            FrequencyResponse::compute(model, &rg, Method::Direct).map_err(AnalysisError::Freq)?;
        let pts: Vec<(f64, f64)> = (0..rg.0.len())
            .map(|i| {
                let (hh, hs, hc) = (rr.at(i, h).norm(), rr.at(i, st).norm(), rr.at(i, cf).norm());
                ((hc / hs).powi(2), (hh / hs).powi(2))
            })
            .collect();
        let hull = convex_hull(&pts);
        let mut bx = Vec::new();
        let mut by = Vec::new();
        for k in 0..hull.len() {
            let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
            for j in 0..40 {
                let t = j as f64 / 40.0;
                let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
                bx.push(1.0 / x.sqrt());
                by.push(y.sqrt());
            }
        }
        if let (Some(&x0), Some(&y0)) = (bx.first(), by.first()) {
            bx.push(x0);
            by.push(y0);
        }
        Ok(SeatSthtRegion {
            hull,
            boundary: (bx, by),
        })
    }

    /// Whether some input spectrum produces the pair `(seat, stht)`.
    pub fn contains(&self, seat: f64, stht: f64) -> bool {
        point_in_polygon((1.0 / (seat * seat), stht * stht), &self.hull)
    }
}

/// Andrew's monotone chain; counter-clockwise, no repeated end point.
pub fn convex_hull(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|q| q.0.is_finite() && q.1.is_finite())
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &q in &p {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], q) <= 0.0 {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &q in p.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], q) <= 0.0 {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Whether `q` lies inside (or on) the convex counter-clockwise polygon `hull`.
pub fn point_in_polygon(q: (f64, f64), hull: &[(f64, f64)]) -> bool {
    if hull.len() < 3 {
        return false;
    }
    let scale = hull
        .iter()
        .map(|p| p.0.abs().max(p.1.abs()))
        .fold(0.0, f64::max);
    (0..hull.len()).all(|k| {
        let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
        (b.0 - a.0) * (q.1 - a.1) - (b.1 - a.1) * (q.0 - a.0) >= -1e-12 * scale * scale
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_of_a_square_with_an_inner_point_is_the_square() {
        let pts = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5)];
        let h = convex_hull(&pts);
        assert_eq!(h.len(), 4);
        assert!(point_in_polygon((0.5, 0.5), &h));
        assert!(point_in_polygon((1.0, 0.5), &h), "on the edge");
        assert!(!point_in_polygon((1.5, 0.5), &h));
    }
}
