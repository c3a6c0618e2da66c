//! What `ride fit` fits: a frequency response of the model (or of its seated body) as a complex
//! function of the parameters, with its analytic Jacobian.
//!
//! ## The form
//! Every quantity is `Q = N/D` with `N` (and `D`, for `seat` only; else `D = 1`) a sum of terms
//! `g·s^o·(H_plus − H_minus)` ([`ride_model::Term`]: `g` 1 or a parameter, `H_road = 1`), `H`
//! the displacement transmissibility of the DOFs, from `Z(jω) H = F`, `Z = K − ω²M + jωC`,
//! `F = b + jω b_c`:
//! - `apparent-mass`: `Σ m_i H_i` over the body (driven by its seat, [`crate::biodynamics`]), kg;
//! - `impedance`: `jω Σ m_i H_i`, N·s/m;
//! - `stht`: `H_head` of the body;
//! - `seat`: `H_st/H_cf` of the whole model (seat surface over seat base);
//! - `frf:DOF`: `H_DOF`;
//! - `response:SPEC`: any response ([`ride_model::Response`]) per metre of road displacement.
//!
//! ## The Jacobian (no finite differences)
//! `∂H/∂p = Z⁻¹ (∂F/∂p − (∂Z/∂p) H)`, and because `Z` is complex symmetric
//! `∂N/∂p = λᵀ (∂F/∂p − (∂Z/∂p) H) + (terms whose gain is p)`, with one adjoint solve
//! `Z λ = a`, `a` the coefficients of `N` on the DOFs. The stamps: a spring `k` between `A` and
//! `B` (or the road) gives `∂F/∂k − (∂Z/∂k) H = (H_B − H_A)(e_A − e_B)`, a damper the same times
//! `jω`, a mass `m_i` gives `ω² H_i e_i`. Tests hold it to central differences.
use num_complex::Complex64 as C64;
use ride_freq::linalg::lu_solve_in_place;
use ride_model::{ElementKind, Model, Node, Term};

use crate::biodynamics::Body;
use crate::error::{AnalysisError, Result};
use crate::metrics::has_seat;

/// The quantities `ride fit` knows (the module documentation).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Quantity {
    /// The body's apparent mass `F/ẍ_seat`, kg.
    ApparentMass,
    /// The body's mechanical impedance `F/ẋ_seat`, N·s/m.
    Impedance,
    /// The body's seat-to-head transmissibility.
    Stht,
    /// The seat's transmissibility `H_st/H_cf`.
    Seat,
    /// A DOF's transmissibility from the road.
    Frf(String),
    /// A response per metre of road displacement.
    Response(String),
}

/// The spellings [`Quantity::parse`] takes.
pub const QUANTITIES: &str = "apparent-mass, impedance, stht, seat, frf:DOF, response:SPEC";

impl Quantity {
    /// Whether the quantity is a driving-point function of the seated body alone (apparent mass,
    /// impedance, STHT), which no road input enters.
    pub fn is_of_the_body(&self) -> bool {
        matches!(
            self,
            Quantity::ApparentMass | Quantity::Impedance | Quantity::Stht
        )
    }

    /// Parses `apparent-mass`, `impedance`, `stht`, `seat`, `frf:DOF` or `response:SPEC`.
    pub fn parse(text: &str) -> Result<Quantity> {
        let t = text.trim();
        let bad = || {
            AnalysisError::invalid(
                "quantity",
                crate::sanitize(t),
                format!("expected one of {QUANTITIES}"),
            )
        };
        Ok(match t {
            "apparent-mass" => Quantity::ApparentMass,
            "impedance" => Quantity::Impedance,
            "stht" => Quantity::Stht,
            "seat" => Quantity::Seat,
            _ => match t.split_once(':') {
                Some(("frf", d)) if !d.is_empty() => Quantity::Frf(d.to_string()),
                Some(("response", s)) if !s.is_empty() => Quantity::Response(s.to_string()),
                _ => return Err(bad()),
            },
        })
    }

    /// The spelling [`Quantity::parse`] reads.
    pub fn name(&self) -> String {
        match self {
            Quantity::ApparentMass => "apparent-mass".into(),
            Quantity::Impedance => "impedance".into(),
            Quantity::Stht => "stht".into(),
            Quantity::Seat => "seat".into(),
            Quantity::Frf(d) => format!("frf:{d}"),
            Quantity::Response(s) => format!("response:{s}"),
        }
    }

    /// True for the quantities of the seated body (driven by its seat).
    pub fn of_body(&self) -> bool {
        matches!(
            self,
            Quantity::ApparentMass | Quantity::Impedance | Quantity::Stht
        )
    }
}

/// One fitted parameter's stamps: the elements it is the value of, and the DOFs it is the mass of.
#[derive(Debug, Clone)]
struct Stamp {
    parameter: usize,
    elements: Vec<(ElementKind, usize, Node)>,
    masses: Vec<usize>,
}

/// A quantity on a model, planned for a set of fitted parameters: `Q(f; p)` and `∂Q/∂p`.
#[derive(Debug, Clone)]
pub struct QuantityModel {
    model: Model,
    numerator: Vec<Term>,
    denominator: Option<Vec<Term>>,
    stamps: Vec<Stamp>,
    values: Vec<f64>,
}

/// Per-frequency work space of [`QuantityModel::evaluate`].
#[derive(Debug, Clone)]
pub struct Scratch {
    z: Vec<C64>,
    lu: Vec<C64>,
    h: Vec<C64>,
    lambda: Vec<C64>,
    mu: Vec<C64>,
    dn: Vec<C64>,
    dd: Vec<C64>,
}

impl QuantityModel {
    /// Plans `quantity` on `model` for the parameters `names` (refused: an unknown name, one
    /// named twice, one that does not act on a body quantity).
    pub fn new(model: &Model, quantity: &Quantity, names: &[String]) -> Result<Self> {
        // The driving-point functions of the seated body (apparent mass, impedance, STHT) are
        // the body's alone, driven at the seat surface: the road, its contacts and the vehicle's
        // rigid bodies below the seat do not enter them. The road-driven quantities need the
        // model's one road input and its network of point masses.
        if !quantity.is_of_the_body() {
            crate::input::single_input(
                model,
                "the fit's road-driven quantities (seat, frf, response)",
            )?;
            if !model.bodies().is_empty() {
                return Err(AnalysisError::invalid(
                    "model_spec",
                    crate::sanitize(model.name()),
                    "has rigid bodies; the fit's stamps are of point masses (a network of DOFs); \
                     the seated body's apparent-mass, impedance and stht can be fitted on it",
                ));
            }
        }
        let body_error = |e: crate::biodynamics::BiodynamicsError| {
            AnalysisError::invalid("quantity", quantity.name(), e.to_string())
        };
        let single = |d: usize| {
            vec![Term {
                order: 0,
                gain: None,
                plus: Node::Dof(d),
                minus: None,
            }]
        };
        let (on, numerator, denominator) = match quantity {
            Quantity::ApparentMass | Quantity::Impedance | Quantity::Stht => {
                let body = Body::of(model).map_err(body_error)?;
                let order = u8::from(*quantity == Quantity::Impedance);
                let num = if *quantity == Quantity::Stht {
                    single(body.head)
                } else {
                    body.model
                        .dofs()
                        .iter()
                        .enumerate()
                        .map(|(i, d)| Term {
                            order,
                            gain: Some(d.mass),
                            plus: Node::Dof(i),
                            minus: None,
                        })
                        .collect()
                };
                (body.model, num, None)
            }
            Quantity::Seat => {
                let r = model.roles();
                if !has_seat(r) {
                    return Err(AnalysisError::invalid(
                        "quantity",
                        "seat",
                        "the model names no seat surface and seat base (roles.seat_surface, roles.seat_base)",
                    ));
                }
                let (st, cf) = (r.seat_surface.unwrap_or(0), r.seat_base.unwrap_or(0));
                (model.clone(), single(st), Some(single(cf)))
            }
            Quantity::Frf(d) => {
                let i = model.dof_index(d).ok_or_else(|| {
                    AnalysisError::invalid(
                        "quantity",
                        crate::sanitize(&quantity.name()),
                        format!(
                            "no DOF {}; the DOFs are {}",
                            crate::sanitize(d),
                            model.dof_names().join(", ")
                        ),
                    )
                })?;
                (model.clone(), single(i), None)
            }
            Quantity::Response(spec) => {
                let r = model.response(spec).map_err(|e| {
                    AnalysisError::invalid(
                        "quantity",
                        crate::sanitize(&quantity.name()),
                        e.to_string(),
                    )
                })?;
                (model.clone(), r.terms().to_vec(), None)
            }
        };
        let mut stamps: Vec<Stamp> = Vec::with_capacity(names.len());
        for name in names {
            let p = on.parameter_index(name).map_err(|_| {
                let known = on.parameter_names().join(", ");
                let rule = if quantity.of_body() && model.parameter_index(name).is_ok() {
                    format!(
                        "does not act on the {} (a parameter of the seated body: {known})",
                        quantity.name()
                    )
                } else {
                    format!("unknown parameter; the model's are {known}")
                };
                AnalysisError::invalid("params", crate::sanitize(name), rule)
            })?;
            if stamps.iter().any(|s| s.parameter == p) {
                return Err(AnalysisError::invalid(
                    "params",
                    crate::sanitize(name),
                    "named twice; name each parameter once",
                ));
            }
            stamps.push(Stamp {
                parameter: p,
                elements: on
                    .elements()
                    .iter()
                    .filter(|e| e.parameter == p)
                    .map(|e| {
                        let (dof, other) = e.dof_and_other().expect("no bodies (checked above)");
                        (e.kind, dof, other)
                    })
                    .collect(),
                masses: (0..on.len()).filter(|&i| on.dofs()[i].mass == p).collect(),
            });
        }
        let values = on.parameters().iter().map(|p| p.value).collect();
        Ok(QuantityModel {
            model: on,
            numerator,
            denominator,
            stamps,
            values,
        })
    }

    /// The model the quantity lives on (the body, for a body quantity).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The fitted parameters' values in the model.
    pub fn initial(&self) -> Vec<f64> {
        self.stamps
            .iter()
            .map(|s| self.values[s.parameter])
            .collect()
    }

    /// Work space for [`QuantityModel::evaluate`].
    pub fn scratch(&self) -> Scratch {
        let n = self.model.len();
        let z = C64::new(0.0, 0.0);
        let np = self.stamps.len();
        Scratch {
            z: vec![z; n * n],
            lu: vec![z; n * n],
            h: vec![z; n],
            lambda: vec![z; n],
            mu: vec![z; n],
            dn: vec![z; np],
            dd: vec![z; np],
        }
    }

    /// `Q(f)` at the fitted parameters `p` (physical units, [`QuantityModel::initial`] order), the
    /// others at the model's values, and `∂Q/∂p_k` into `dq` (one per fitted parameter). `None`
    /// when the dynamic stiffness is singular at `f` (an undamped resonance) or `D` vanishes.
    pub fn evaluate(&self, p: &[f64], f_hz: f64, dq: &mut [C64], s: &mut Scratch) -> Option<C64> {
        let n = self.model.len();
        let omega = 2.0 * std::f64::consts::PI * f_hz;
        let jw = C64::new(0.0, omega);
        let value = |i: usize| -> f64 {
            match self.stamps.iter().position(|st| st.parameter == i) {
                Some(k) => p[k],
                None => self.values[i],
            }
        };
        // Z and F.
        s.z.iter_mut().for_each(|v| *v = C64::new(0.0, 0.0));
        s.h.iter_mut().for_each(|v| *v = C64::new(0.0, 0.0));
        for (i, d) in self.model.dofs().iter().enumerate() {
            s.z[i * n + i] -= omega * omega * value(d.mass);
        }
        for e in self.model.elements() {
            let y = match e.kind {
                ElementKind::Spring => C64::new(value(e.parameter), 0.0),
                ElementKind::Damper => jw * value(e.parameter),
            };
            let (a, other) = e.dof_and_other().expect("no bodies (QuantityModel::new)");
            s.z[a * n + a] += y;
            match other {
                Node::Dof(b) => {
                    s.z[b * n + b] += y;
                    s.z[a * n + b] -= y;
                    s.z[b * n + a] -= y;
                }
                Node::Road(_) => s.h[a] += y,
                Node::Point(_) => unreachable!("no bodies (QuantityModel::new)"),
            }
        }
        s.lu.copy_from_slice(&s.z);
        if !lu_solve_in_place(n, &mut s.lu, &mut s.h) {
            return None;
        }
        let h_of = |h: &[C64], node: Node| match node {
            Node::Dof(d) => h[d],
            Node::Road(_) => C64::new(1.0, 0.0),
            Node::Point(_) => unreachable!("no bodies (QuantityModel::new)"),
        };
        let pow = |o: u8| match o {
            0 => C64::new(1.0, 0.0),
            1 => jw,
            _ => jw * jw,
        };
        // A functional's value, its adjoint and its derivatives.
        let functional =
            |terms: &[Term], adj: &mut [C64], lu: &mut [C64], d: &mut [C64]| -> Option<C64> {
                let mut v = C64::new(0.0, 0.0);
                adj.iter_mut().for_each(|a| *a = C64::new(0.0, 0.0));
                d.iter_mut().for_each(|x| *x = C64::new(0.0, 0.0));
                for t in terms {
                    let g = t.gain.map_or(1.0, value);
                    let so = pow(t.order);
                    let diff =
                        h_of(&s.h, t.plus) - t.minus.map_or(C64::new(0.0, 0.0), |m| h_of(&s.h, m));
                    v += g * so * diff;
                    if let Node::Dof(a) = t.plus {
                        adj[a] += g * so;
                    }
                    if let Some(Node::Dof(b)) = t.minus {
                        adj[b] -= g * so;
                    }
                    if let Some(gp) = t.gain {
                        if let Some(k) = self.stamps.iter().position(|st| st.parameter == gp) {
                            d[k] += so * diff;
                        }
                    }
                }
                lu.copy_from_slice(&s.z);
                if !lu_solve_in_place(n, lu, adj) {
                    return None;
                }
                for (k, st) in self.stamps.iter().enumerate() {
                    for &i in &st.masses {
                        d[k] += adj[i] * omega * omega * s.h[i];
                    }
                    for &(kind, a, other) in &st.elements {
                        let factor = match kind {
                            ElementKind::Spring => C64::new(1.0, 0.0),
                            ElementKind::Damper => jw,
                        };
                        let lam_other = match other {
                            Node::Dof(b) => adj[b],
                            Node::Road(_) | Node::Point(_) => C64::new(0.0, 0.0),
                        };
                        d[k] += factor * (h_of(&s.h, other) - s.h[a]) * (adj[a] - lam_other);
                    }
                }
                Some(v)
            };
        let num = functional(&self.numerator, &mut s.lambda, &mut s.lu, &mut s.dn)?;
        let q = match &self.denominator {
            None => {
                dq.copy_from_slice(&s.dn);
                num
            }
            Some(terms) => {
                let den = functional(terms, &mut s.mu, &mut s.lu, &mut s.dd)?;
                if den == C64::new(0.0, 0.0) {
                    return None;
                }
                let q = num / den;
                for k in 0..dq.len() {
                    dq[k] = (s.dn[k] - q * s.dd[k]) / den;
                }
                q
            }
        };
        (q.re.is_finite()
            && q.im.is_finite()
            && dq.iter().all(|d| d.re.is_finite() && d.im.is_finite()))
        .then_some(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::biodynamics::DrivingPoint;

    fn paper() -> Model {
        ride_model::presets::by_name("paper-8dof").unwrap()
    }

    /// The values agree with `ride biodynamics` and `ride frf` (a second route: the planned
    /// direct solver) and the Jacobian with central differences (step 1e-6 relative).
    #[test]
    fn values_match_the_other_routes_and_derivatives_match_central_differences() {
        let model = paper();
        let mut dp = DrivingPoint::new(&model).unwrap();
        for (quantity, names) in [
            ("apparent-mass", vec!["k_tp", "c_tp", "m_ut", "k_h"]),
            ("impedance", vec!["c_lt", "m_tp"]),
            ("apparent-mass", vec!["k_ut", "c_ut", "k_lt", "c_lt"]),
            ("stht", vec!["k_ut", "c_h"]),
            ("seat", vec!["k_st", "c_st", "m_st", "k_s"]),
            ("frf:h", vec!["k_u", "c_cf", "m_s"]),
            ("response:force:k_cf+c_cf", vec!["k_cf", "c_cf", "k_s"]),
        ] {
            let names: Vec<String> = names.into_iter().map(String::from).collect();
            let q = Quantity::parse(quantity).unwrap();
            let qm = QuantityModel::new(&model, &q, &names).unwrap();
            let p0 = qm.initial();
            let mut s = qm.scratch();
            let mut dq = vec![C64::new(0.0, 0.0); names.len()];
            let mut dm = dq.clone();
            for f in [0.7, 2.3, 4.9, 11.0] {
                let v = qm.evaluate(&p0, f, &mut dq, &mut s).unwrap();
                let (m, t) = dp.at(f).unwrap();
                let oracle = match quantity {
                    "apparent-mass" => Some(m),
                    "impedance" => Some(C64::new(0.0, 2.0 * std::f64::consts::PI * f) * m),
                    "stht" => Some(t),
                    _ => None,
                };
                if let Some(o) = oracle {
                    assert!(
                        (v - o).norm() <= 1e-12 * o.norm(),
                        "{quantity} {f}: {v} vs {o}"
                    );
                }
                for k in 0..names.len() {
                    let h = 1e-6 * p0[k];
                    let mut pp = p0.clone();
                    pp[k] += h;
                    let up = qm.evaluate(&pp, f, &mut dm, &mut s).unwrap();
                    pp[k] -= 2.0 * h;
                    let down = qm.evaluate(&pp, f, &mut dm, &mut s).unwrap();
                    let fd = (up - down) / (2.0 * h);
                    let scale = v.norm() / p0[k];
                    assert!(
                        (dq[k] - fd).norm() <= 1e-6 * scale,
                        "{quantity} d/d{} at {f} Hz: {} vs {fd}",
                        names[k],
                        dq[k]
                    );
                }
            }
        }
    }

    #[test]
    fn seat_and_frf_match_the_direct_solver() {
        let model = paper();
        let solver = ride_freq::DirectSolver::new(&model.assemble());
        for (quantity, f) in [("seat", 3.1), ("frf:h", 5.0), ("frf:u", 12.0)] {
            let qm = QuantityModel::new(&model, &Quantity::parse(quantity).unwrap(), &[]).unwrap();
            let mut s = qm.scratch();
            let v = qm.evaluate(&[], f, &mut [], &mut s).unwrap();
            let h = solver.solve(2.0 * std::f64::consts::PI * f).unwrap();
            let o = match quantity {
                "seat" => h[4] / h[5],
                "frf:h" => h[0],
                _ => h[7],
            };
            assert!((v - o).norm() <= 1e-12 * o.norm(), "{quantity}: {v} vs {o}");
        }
    }

    #[test]
    fn parameters_that_do_not_act_are_refused() {
        let model = paper();
        let e = QuantityModel::new(&model, &Quantity::ApparentMass, &["k_s".into()]).unwrap_err();
        assert!(e.to_string().contains("does not act"), "{e}");
        let e = QuantityModel::new(&model, &Quantity::Seat, &["k_nope".into()]).unwrap_err();
        assert!(e.to_string().contains("unknown parameter"), "{e}");
        let e = Quantity::parse("mass").unwrap_err();
        assert!(e.to_string().contains("apparent-mass"), "{e}");
    }
}
