//! Responses beyond absolute acceleration: what a vehicle, seat or biodynamics engineer asks of a
//! model besides `q̈` (suspension working space, tire deflection, dynamic tire load, seat travel,
//! absolute velocities and displacements).
//!
//! ## Specs
//! A response is asked for as `[LABEL=]SPEC` ([`Model::response`]), where `SPEC` is one of
//!
//! | spec | meaning | unit |
//! |---|---|---|
//! | `acc:DOF` | absolute acceleration `q̈_DOF` | m/s² |
//! | `vel:DOF` | absolute velocity `q̇_DOF` | m/s |
//! | `disp:DOF` | absolute displacement `q_DOF` | m |
//! | `rel:A:B` | relative displacement `x_A − x_B`; either end may be `road` (the road displacement `y`) | m |
//! | `force:E[+E…]` | the force carried by the springs and dampers `E` between their two ends, `Σ k·(x_a − x_b) + Σ c·(ẋ_a − ẋ_b)` | N |
//!
//! or the name of a response the model names (`[[response]]` in a model file, e.g.
//! `suspension_travel`). Without `LABEL=` the label is the spec with `:` and `+` replaced by `_`
//! (`rel:s:u` → `rel_s_u`), or the response's name. The elements of a `force` must join the same
//! two ends; `(a, b)` is the order of the first element's `between` (`force:k_u+c_u` of the
//! paper's chain is `k_u·(x_u − y) + c_u·(ẋ_u − ẏ)`: positive when the tire is stretched).
//!
//! ## What a resolved response is
//! A [`Response`] is a sum of [`Term`]s `gain·s^order·(x_plus − x_minus)`, with `x_road = y`, the
//! gain 1 or the value of a named parameter. It stays valid when parameters change (the gains are
//! read from the model when needed), so it is resolved once per model. From it:
//! - [`Response::coefficients`]: `R(s) = Σ_d p_d(s)·H_d(s) + r(s)` per metre of road displacement,
//!   with polynomials of degree ≤ 2 (the frequency domain's form, `H_d = X_d/Y`);
//! - [`Response::output`]: the output row `c·x + d·y + e·ẏ` over the state `x = [q; q̇ − M⁻¹ b_c y]`
//!   of [`Model::state_space`] (the time domain's form; for an acceleration it is the state space's
//!   own acceleration output).
use std::fmt;

use crate::model::check_name;
use crate::{ElementKind, InputsStateSpace, Model, Node, ParameterKind, StateSpace};

/// What a response measures; decides its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Absolute acceleration, m/s².
    Acceleration,
    /// Absolute velocity, m/s.
    Velocity,
    /// Absolute or relative displacement, m.
    Displacement,
    /// Force, N.
    Force,
}

impl Quantity {
    /// The SI unit (`m/s²`, `m/s`, `m`, `N`).
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Acceleration => "m/s²",
            Quantity::Velocity => "m/s",
            Quantity::Displacement => "m",
            Quantity::Force => "N",
        }
    }

    /// The unit of the response per metre of road displacement (`(m/s²)/m`, `(m/s)/m`, `m/m`,
    /// `N/m`): the unit of its frequency response.
    pub fn frf_unit(self) -> &'static str {
        match self {
            Quantity::Acceleration => "(m/s²)/m",
            Quantity::Velocity => "(m/s)/m",
            Quantity::Displacement => "m/m",
            Quantity::Force => "N/m",
        }
    }

    /// The unit of its one-sided PSD as a column-name suffix (`m2_s4_hz`, `m2_s2_hz`, `m2_hz`,
    /// `n2_hz`).
    pub fn psd_suffix(self) -> &'static str {
        match self {
            Quantity::Acceleration => "m2_s4_hz",
            Quantity::Velocity => "m2_s2_hz",
            Quantity::Displacement => "m2_hz",
            Quantity::Force => "n2_hz",
        }
    }
}

/// One term `gain·s^order·(x_plus − x_minus)` of a response (`x_road` = the road displacement).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Term {
    /// Time derivative: 0 displacement, 1 velocity, 2 acceleration.
    pub order: u8,
    /// The gain: `None` for 1, or the index of the parameter whose value it is
    /// ([`Model::parameters`]: a spring's stiffness, a damper's coefficient).
    pub gain: Option<usize>,
    /// The node counted positive.
    pub plus: Node,
    /// The node counted negative, if any.
    pub minus: Option<Node>,
}

/// A response resolved on a model: a label, the spec it came from and its terms.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    label: String,
    spec: String,
    name: Option<String>,
    quantity: Quantity,
    terms: Vec<Term>,
}

/// `R(s) = Σ_d p_d(s)·H_d(s) + r(s)` per metre of road displacement: ascending coefficients of
/// `s⁰, s¹, s²` per DOF (DOF order) and of the road.
///
/// With several road contacts `H_d` is the response to one contact at a time, and the road term is
/// per contact: `R_c(s) = Σ_d p_d(s)·H_dc(s) + r_c(s)` (`inputs[c]`); `road` is then the sum of
/// `inputs`, the term of the common input.
#[derive(Debug, Clone, PartialEq)]
pub struct Coefficients {
    /// `p_d` per DOF.
    pub dofs: Vec<[f64; 3]>,
    /// `r`.
    pub road: [f64; 3],
    /// `r_c` per road contact.
    pub inputs: Vec<[f64; 3]>,
}

impl Coefficients {
    /// The DOFs with a non-zero polynomial, with it (the sparse form the kernels loop over).
    pub fn sparse(&self) -> Vec<(usize, [f64; 3])> {
        self.dofs
            .iter()
            .enumerate()
            .filter(|(_, p)| p.iter().any(|c| *c != 0.0))
            .map(|(d, p)| (d, *p))
            .collect()
    }
}

/// An output row `r = c·x + d·y + e·ẏ` over the state `x = [q; q̇ − M⁻¹ b_c y]` (see
/// [`StateSpace`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// `c` (`2n`).
    pub c: Vec<f64>,
    /// Feed-through of the road displacement.
    pub d: f64,
    /// Feed-through of the road velocity.
    pub e: f64,
}

impl Output {
    /// `c·x + d·y + e·ẏ`.
    pub fn evaluate(&self, x: &[f64], y: f64, y_dot: f64) -> f64 {
        self.d * y + self.e * y_dot + self.c.iter().zip(x).map(|(c, x)| c * x).sum::<f64>()
    }
}

/// An output row `r = c·x + Σ_c d_c·y_c + Σ_c e_c·ẏ_c` over the state
/// `x = [q; q̇ − M⁻¹ B_c y]` of a model with several road contacts
/// ([`Model::inputs_state_space`]; `y` the vector of the contacts' displacements).
#[derive(Debug, Clone, PartialEq)]
pub struct InputsOutput {
    /// `c` (`2n`).
    pub c: Vec<f64>,
    /// Feed-through of each contact's displacement.
    pub d: Vec<f64>,
    /// Feed-through of each contact's velocity.
    pub e: Vec<f64>,
}

impl InputsOutput {
    /// `c·x + d·y + e·ẏ`.
    pub fn evaluate(&self, x: &[f64], y: &[f64], y_dot: &[f64]) -> f64 {
        let mut v: f64 = self.c.iter().zip(x).map(|(c, x)| c * x).sum();
        for ((d, e), (y, yd)) in self.d.iter().zip(&self.e).zip(y.iter().zip(y_dot)) {
            v += d * y + e * yd;
        }
        v
    }
}

/// A named response of a model (`[[response]]` in a model file).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NamedResponse {
    /// Its name, usable in place of a spec.
    pub name: String,
    /// The spec it stands for.
    pub spec: String,
}

/// Why a response cannot be resolved on a model. Each variant carries the request as given.
#[derive(Debug, Clone, PartialEq)]
pub enum ResponseError {
    /// Not `[LABEL=]SPEC` with a known kind and the right number of parts.
    Malformed {
        /// The request.
        spec: String,
        /// What is wrong, and what is allowed.
        reason: String,
    },
    /// A DOF the model does not have.
    UnknownDof {
        /// The request.
        spec: String,
        /// The DOF named.
        dof: String,
        /// The DOFs that exist.
        known: Vec<String>,
    },
    /// A name that is not a spring or damper parameter of the model.
    UnknownElement {
        /// The request.
        spec: String,
        /// The name given.
        element: String,
        /// The spring and damper parameters that exist.
        known: Vec<String>,
    },
    /// Elements of one `force` that do not join the same two ends.
    ElementEnds {
        /// The request.
        spec: String,
        /// The first element.
        first: String,
        /// The element with other ends.
        other: String,
    },
    /// A name without `:` that the model does not name as a response.
    UnknownName {
        /// The request.
        spec: String,
        /// The responses the model names.
        known: Vec<String>,
    },
    /// A label that is empty, too long, or has characters other than ASCII letters, digits, `_`,
    /// `-` and `.` (labels become CSV columns and JSON keys).
    InvalidLabel {
        /// The request.
        spec: String,
        /// The label.
        label: String,
    },
    /// A label that is a DOF's name, `seat` or `stht` (its columns would clash with theirs).
    ReservedLabel {
        /// The request.
        spec: String,
        /// The label.
        label: String,
    },
    /// Two responses with the same label (or two named responses with the same name).
    DuplicateLabel {
        /// The second request.
        spec: String,
        /// The label.
        label: String,
    },
}

impl fmt::Display for ResponseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ResponseError::Malformed { spec, reason } => write!(f, "response {spec:?}: {reason}"),
            ResponseError::UnknownDof { spec, dof, known } => write!(
                f,
                "response {spec:?}: DOF {dof:?} does not exist; known DOFs: {}",
                known.join(", ")
            ),
            ResponseError::UnknownElement {
                spec,
                element,
                known,
            } => write!(
                f,
                "response {spec:?}: {element:?} is not a spring or damper of the model; known: {}",
                known.join(", ")
            ),
            ResponseError::ElementEnds { spec, first, other } => write!(
                f,
                "response {spec:?}: {other} does not join the same two ends as {first}; a force \
                 sums the springs and dampers of one connection"
            ),
            ResponseError::UnknownName { spec, known } => {
                write!(
                    f,
                    "response {spec:?}: not a spec (acc:DOF, vel:DOF, disp:DOF, rel:A:B, \
                     force:E[+E...]) and not a response the model names"
                )?;
                if known.is_empty() {
                    write!(f, " (it names none)")
                } else {
                    write!(f, "; it names: {}", known.join(", "))
                }
            }
            ResponseError::InvalidLabel { spec, label } => write!(
                f,
                "response {spec:?}: label {label:?} must be 1 to {} characters, start with an ASCII \
                 letter and contain only ASCII letters, digits, '_', '-' and '.'",
                crate::MAX_NAME_LEN
            ),
            ResponseError::ReservedLabel { spec, label } => write!(
                f,
                "response {spec:?}: label {label:?} is a DOF's name or a metric's (seat, stht); \
                 its columns would clash; give another label (LABEL=SPEC)"
            ),
            ResponseError::DuplicateLabel { spec, label } => write!(
                f,
                "response {spec:?}: label {label:?} is used twice; give another label (LABEL=SPEC)"
            ),
        }
    }
}

impl std::error::Error for ResponseError {}

/// The default label of a spec: `:`, `+`, `@` and `,` replaced by `_`.
pub fn default_label(spec: &str) -> String {
    spec.replace([':', '+', '@', ','], "_")
}

const KINDS: &str = "acc:DOF, vel:DOF, disp:DOF, rel:A:B (B may be road, or road@X[,Y] with several contacts) or force:E[+E...]";

impl Response {
    /// The label (a CSV column prefix and JSON key).
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The spec, as written (`rel:s:u`).
    pub fn spec(&self) -> &str {
        &self.spec
    }

    /// The model's name for it, when it is a named response.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// What it measures.
    pub fn quantity(&self) -> Quantity {
        self.quantity
    }

    /// Its unit ([`Quantity::unit`]).
    pub fn unit(&self) -> &'static str {
        self.quantity.unit()
    }

    /// True for an absolute acceleration (the only kind a frequency weighting applies to).
    pub fn is_acceleration(&self) -> bool {
        self.quantity == Quantity::Acceleration
    }

    /// Its terms.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// True when the response is zero for a static (constant) road displacement: every term is a
    /// velocity, an acceleration or a difference (`H_d(0) = 1` for every DOF of a grounded model).
    /// An absolute displacement is not; its full-band mean square on an ISO 8608 road diverges.
    pub fn zero_static_gain(&self) -> bool {
        self.terms.iter().all(|t| t.order > 0 || t.minus.is_some())
    }

    /// Resolves a request `[LABEL=]SPEC` (or `[LABEL=]NAME` of a named response) on `model`.
    pub fn resolve(model: &Model, request: &str) -> Result<Response, ResponseError> {
        let request = request.trim();
        let (label, body) = match request.split_once('=') {
            Some((l, b)) => (Some(l.trim().to_string()), b.trim()),
            None => (None, request),
        };
        let malformed = |reason: String| ResponseError::Malformed {
            spec: request.to_string(),
            reason,
        };
        if body.is_empty() {
            return Err(malformed(format!("give a spec: {KINDS}")));
        }
        let mut r = if body.contains(':') {
            Response::parse_spec(model, request, body)?
        } else {
            let named = model.named_responses();
            let Some(n) = named.iter().find(|n| n.name == body) else {
                return Err(ResponseError::UnknownName {
                    spec: request.to_string(),
                    known: named.iter().map(|n| n.name.clone()).collect(),
                });
            };
            let mut r = Response::parse_spec(model, request, &n.spec)?;
            r.label = n.name.clone();
            r.name = Some(n.name.clone());
            r
        };
        if let Some(l) = label {
            r.label = l;
        }
        if check_name("label", &r.label).is_err() {
            return Err(ResponseError::InvalidLabel {
                spec: request.to_string(),
                label: r.label,
            });
        }
        if r.label == "seat" || r.label == "stht" || model.dof_index(&r.label).is_some() {
            return Err(ResponseError::ReservedLabel {
                spec: request.to_string(),
                label: r.label,
            });
        }
        Ok(r)
    }

    /// Parses `body` (a spec) on `model`; `request` is what errors name.
    fn parse_spec(model: &Model, request: &str, body: &str) -> Result<Response, ResponseError> {
        let malformed = |reason: String| ResponseError::Malformed {
            spec: request.to_string(),
            reason,
        };
        let parts: Vec<&str> = body.split(':').map(str::trim).collect();
        let dof = |name: &str| -> Result<usize, ResponseError> {
            model
                .dof_index(name)
                .ok_or_else(|| ResponseError::UnknownDof {
                    spec: request.to_string(),
                    dof: name.to_string(),
                    known: model.dof_names().iter().map(|s| s.to_string()).collect(),
                })
        };
        let node = |name: &str| -> Result<Node, ResponseError> {
            let contacts = model.contacts();
            let listed = || {
                contacts
                    .iter()
                    .map(|c| format!("road@{},{}", c.x_m, c.y_m))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            if name == crate::ROAD {
                if contacts.len() > 1 {
                    return Err(malformed(format!(
                        "the model has {} road contacts; \"road\" in rel:A:B names one road, \
                         which this model does not have: name a contact ({})",
                        contacts.len(),
                        listed()
                    )));
                }
                Ok(Node::Road(0))
            } else if name.starts_with("road@") {
                // A road contact by its place, as element ends name it.
                let at = match crate::geometry::parse_end(request, name) {
                    Ok(crate::geometry::EndSpec::Road(x, y)) => (x, y),
                    Ok(_) => unreachable!("a road@ end parses as a road contact"),
                    Err(e) => return Err(malformed(e.to_string())),
                };
                contacts
                    .iter()
                    .position(|c| (c.x_m, c.y_m) == at)
                    .map(Node::Road)
                    .ok_or_else(|| {
                        malformed(format!(
                            "{name} is no road contact of this model; its contacts: {}",
                            listed()
                        ))
                    })
            } else {
                dof(name).map(Node::Dof)
            }
        };
        let spec: String = parts.join(":");
        let (quantity, terms) = match parts.as_slice() {
            [kind @ ("acc" | "vel" | "disp"), d] => {
                if *d == crate::ROAD {
                    return Err(malformed(format!(
                        "{kind}:road is the road's own motion, not a response; give a DOF"
                    )));
                }
                let (quantity, order) = match *kind {
                    "acc" => (Quantity::Acceleration, 2),
                    "vel" => (Quantity::Velocity, 1),
                    _ => (Quantity::Displacement, 0),
                };
                let term = Term {
                    order,
                    gain: None,
                    plus: Node::Dof(dof(d)?),
                    minus: None,
                };
                (quantity, vec![term])
            }
            ["rel", a, b] => {
                let (a, b) = (node(a)?, node(b)?);
                if a == b {
                    return Err(malformed(
                        "rel:A:B needs two different ends (DOFs, or a DOF and road)".into(),
                    ));
                }
                let term = Term {
                    order: 0,
                    gain: None,
                    plus: a,
                    minus: Some(b),
                };
                (Quantity::Displacement, vec![term])
            }
            ["force", list] => (
                Quantity::Force,
                Response::force_terms(model, request, list)?,
            ),
            [kind, ..] if !matches!(*kind, "acc" | "vel" | "disp" | "rel" | "force") => {
                return Err(malformed(format!(
                    "unknown kind {kind:?}; allowed: {KINDS}"
                )));
            }
            _ => {
                return Err(malformed(format!(
                    "wrong number of ':'-separated parts; allowed: {KINDS}"
                )));
            }
        };
        Ok(Response {
            label: default_label(&spec),
            spec,
            name: None,
            quantity,
            terms,
        })
    }

    fn force_terms(model: &Model, request: &str, list: &str) -> Result<Vec<Term>, ResponseError> {
        let known = || -> Vec<String> {
            model
                .parameters()
                .iter()
                .filter(|p| !matches!(p.kind, ParameterKind::Mass | ParameterKind::Inertia))
                .map(|p| p.name.clone())
                .collect()
        };
        let names: Vec<&str> = list.split('+').map(str::trim).collect();
        let mut terms: Vec<Term> = Vec::new();
        let mut first: Option<(&str, Node, Node)> = None;
        for name in names {
            if name.is_empty() {
                return Err(ResponseError::Malformed {
                    spec: request.to_string(),
                    reason: "force:E[+E...] needs spring or damper names between the '+'".into(),
                });
            }
            let Some(e) = model
                .elements()
                .iter()
                .position(|e| model.parameters()[e.parameter].name == name)
            else {
                return Err(ResponseError::UnknownElement {
                    spec: request.to_string(),
                    element: name.to_string(),
                    known: known(),
                });
            };
            let element = model.elements()[e];
            if terms.iter().any(|t| t.gain == Some(element.parameter)) {
                return Err(ResponseError::Malformed {
                    spec: request.to_string(),
                    reason: format!("{name} is named twice"),
                });
            }
            let (a, b) = model.element_ends(e);
            let (plus, minus) = match first {
                None => {
                    first = Some((name, a, b));
                    (a, b)
                }
                Some((_, fa, fb)) if (a, b) == (fa, fb) || (b, a) == (fa, fb) => (fa, fb),
                Some((f, _, _)) => {
                    return Err(ResponseError::ElementEnds {
                        spec: request.to_string(),
                        first: f.to_string(),
                        other: name.to_string(),
                    });
                }
            };
            terms.push(Term {
                order: match element.kind {
                    ElementKind::Spring => 0,
                    ElementKind::Damper => 1,
                },
                gain: Some(element.parameter),
                plus,
                minus: Some(minus),
            });
        }
        Ok(terms)
    }

    /// The gain of a term at the model's parameter values.
    fn gain(model: &Model, t: &Term) -> f64 {
        t.gain.map_or(1.0, |p| model.parameters()[p].value)
    }

    /// `R(s) = Σ_d p_d(s)·H_d(s) + r(s)` per metre of road displacement at `model`'s parameter
    /// values (see [`Coefficients`]).
    ///
    /// # Panics
    /// If `model` is not the model the response was resolved on (a DOF index out of range).
    pub fn coefficients(&self, model: &Model) -> Coefficients {
        let mut c = Coefficients {
            dofs: vec![[0.0; 3]; model.len()],
            road: [0.0; 3],
            inputs: vec![[0.0; 3]; model.contacts().len()],
        };
        for t in &self.terms {
            let g = Response::gain(model, t);
            let o = usize::from(t.order);
            for (node, sign) in [(Some(t.plus), 1.0), (t.minus, -1.0)] {
                let Some(node) = node else { continue };
                let e = model.end_terms(node);
                for &(d, x) in e.dofs() {
                    if x != 0.0 {
                        c.dofs[d][o] += sign * g * x;
                    }
                }
                if let Some(k) = e.contact {
                    c.road[o] += sign * g;
                    c.inputs[k][o] += sign * g;
                }
            }
        }
        c
    }

    /// The output row over the state of `ss` (the realisation of `model`, [`Model::state_space`]):
    /// displacement `x_d`; velocity `q̇_d = x_{n+d} + (M⁻¹ b_c)_d y`; acceleration the state
    /// space's own row `C_a x + D_a y + E_a ẏ`; the road's displacement `y` and velocity `ẏ`.
    ///
    /// # Panics
    /// If `ss` does not belong to the model the response was resolved on.
    pub fn output(&self, model: &Model, ss: &StateSpace) -> Output {
        let n = ss.dofs();
        let mut out = Output {
            c: vec![0.0; 2 * n],
            d: 0.0,
            e: 0.0,
        };
        for t in &self.terms {
            let g = Response::gain(model, t);
            for (node, sign) in [(Some(t.plus), 1.0), (t.minus, -1.0)] {
                let Some(node) = node else { continue };
                let e = model.end_terms(node);
                for &(d, x) in e.dofs() {
                    if x == 0.0 {
                        continue;
                    }
                    let gs = sign * g * x;
                    match t.order {
                        0 => out.c[d] += gs,
                        1 => {
                            out.c[n + d] += gs;
                            out.d += gs * ss.acc_e[d];
                        }
                        _ => {
                            for j in 0..2 * n {
                                out.c[j] += gs * ss.acc_c[(d, j)];
                            }
                            out.d += gs * ss.acc_d[d];
                            out.e += gs * ss.acc_e[d];
                        }
                    }
                }
                if e.contact.is_some() {
                    let gs = sign * g;
                    match t.order {
                        0 => out.d += gs,
                        1 => out.e += gs,
                        // No spec asks for the road's acceleration.
                        _ => unreachable!("no response has a road acceleration"),
                    }
                }
            }
        }
        out
    }
}

impl Response {
    /// The output row over the state of `ss` (the realisation of `model` with one input per road
    /// contact, [`Model::inputs_state_space`]): as [`Response::output`], with the road terms and
    /// the feed-throughs per contact (an element to contact `k` feeds `y_k`, `ẏ_k`).
    ///
    /// # Panics
    /// If `ss` does not belong to the model the response was resolved on.
    pub fn inputs_output(&self, model: &Model, ss: &InputsStateSpace) -> InputsOutput {
        let (n, m) = (ss.acc_c.rows(), ss.acc_d.cols());
        let mut out = InputsOutput {
            c: vec![0.0; 2 * n],
            d: vec![0.0; m],
            e: vec![0.0; m],
        };
        for t in &self.terms {
            let g = Response::gain(model, t);
            for (node, sign) in [(Some(t.plus), 1.0), (t.minus, -1.0)] {
                let Some(node) = node else { continue };
                let e = model.end_terms(node);
                for &(d, x) in e.dofs() {
                    if x != 0.0 {
                        out.add_dof(ss, t.order, d, sign * g * x);
                    }
                }
                if let Some(k) = e.contact {
                    match t.order {
                        0 => out.d[k] += sign * g,
                        1 => out.e[k] += sign * g,
                        _ => unreachable!("no response has a road acceleration"),
                    }
                }
            }
        }
        out
    }
}

impl InputsOutput {
    /// Adds `gs` times DOF `d`'s displacement, velocity (`x_{n+d} + Σ_c E_dc y_c`) or
    /// acceleration (the state space's row) by `order`.
    fn add_dof(&mut self, ss: &InputsStateSpace, order: u8, d: usize, gs: f64) {
        let n = ss.acc_c.rows();
        match order {
            0 => self.c[d] += gs,
            1 => {
                self.c[n + d] += gs;
                for (k, dk) in self.d.iter_mut().enumerate() {
                    *dk += gs * ss.acc_e[(d, k)];
                }
            }
            _ => {
                for j in 0..2 * n {
                    self.c[j] += gs * ss.acc_c[(d, j)];
                }
                for k in 0..self.d.len() {
                    self.d[k] += gs * ss.acc_d[(d, k)];
                    self.e[k] += gs * ss.acc_e[(d, k)];
                }
            }
        }
    }
}

/// Resolves every request on `model` ([`Response::resolve`]) and refuses a label used twice.
pub fn resolve_all<S: AsRef<str>>(
    model: &Model,
    requests: &[S],
) -> Result<Vec<Response>, ResponseError> {
    let mut out: Vec<Response> = Vec::with_capacity(requests.len());
    for q in requests {
        let r = Response::resolve(model, q.as_ref())?;
        if out.iter().any(|o| o.label == r.label) {
            return Err(ResponseError::DuplicateLabel {
                spec: q.as_ref().trim().to_string(),
                label: r.label,
            });
        }
        out.push(r);
    }
    Ok(out)
}
