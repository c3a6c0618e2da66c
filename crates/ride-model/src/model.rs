use crate::geometry::{parse_end, Body, Contact, EndSpec, EndTerms, Point};
use crate::response::{resolve_all, NamedResponse, Response, ResponseError};
use crate::{Matrix, ModelError};

/// Smallest mass, kg.
pub const MIN_MASS_KG: f64 = 1e-6;
/// Largest mass, kg.
pub const MAX_MASS_KG: f64 = 1e7;
/// Largest stiffness, N/m.
pub const MAX_STIFFNESS_N_M: f64 = 1e12;
/// Largest damping coefficient, N·s/m.
pub const MAX_DAMPING_N_S_M: f64 = 1e10;

/// What a parameter is: it decides the unit and the allowed range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParameterKind {
    /// A mass of a DOF, kg, finite and > 0.
    Mass,
    /// A spring stiffness, N/m, finite and ≥ 0.
    Stiffness,
    /// A viscous damping coefficient, N·s/m, finite and ≥ 0.
    Damping,
    /// A body's pitch or roll moment of inertia about its centre of mass, kg·m², finite and > 0.
    Inertia,
}

impl ParameterKind {
    /// The SI unit of the parameter.
    pub fn unit(self) -> &'static str {
        match self {
            ParameterKind::Mass => "kg",
            ParameterKind::Stiffness => "N/m",
            ParameterKind::Damping => "N·s/m",
            ParameterKind::Inertia => "kg·m²",
        }
    }

    /// The largest (and for a mass the smallest) value allowed: wide enough for any vehicle, seat
    /// or body part (1 mg to 10 000 t; springs to 1e12 N/m, dampers to 1e10 N·s/m), narrow enough
    /// that `K/m`, `C/m`, `ω²M` and their products stay far from overflow at every frequency ride
    /// accepts (≤ 1 MHz).
    pub fn range(self) -> (f64, f64) {
        match self {
            ParameterKind::Mass | ParameterKind::Inertia => (MIN_MASS_KG, MAX_MASS_KG),
            ParameterKind::Stiffness => (0.0, MAX_STIFFNESS_N_M),
            ParameterKind::Damping => (0.0, MAX_DAMPING_N_S_M),
        }
    }

    /// Checks a value against the allowed range of this kind.
    #[inline]
    pub fn check(self, name: &str, value: f64) -> Result<(), ModelError> {
        let (min, max) = self.range();
        // The common case, a value inside the range, without the error path (studies check
        // every changed parameter of every evaluation). NaN fails every comparison.
        let inside = match self {
            ParameterKind::Mass | ParameterKind::Inertia => {
                value > 0.0 && value >= min && value <= max
            }
            ParameterKind::Stiffness | ParameterKind::Damping => value >= 0.0 && value <= max,
        };
        if inside {
            return Ok(());
        }
        self.refuse(name, value)
    }

    /// The error of a value [`ParameterKind::check`] refuses (`Ok` for none it does not).
    #[cold]
    #[inline(never)]
    fn refuse(self, name: &str, value: f64) -> Result<(), ModelError> {
        let (min, max) = self.range();
        let positive = matches!(self, ParameterKind::Mass | ParameterKind::Inertia);
        if value.is_finite() && (value > max || (positive && value < min && value > 0.0)) {
            return Err(ModelError::OutOfRange {
                name: name.to_string(),
                value,
                min,
                max,
                unit: self.unit(),
            });
        }
        match self {
            ParameterKind::Mass if !(value.is_finite() && value > 0.0) => {
                Err(ModelError::NonPositiveMass {
                    name: name.to_string(),
                    value,
                })
            }
            ParameterKind::Inertia if !(value.is_finite() && value > 0.0) => {
                Err(ModelError::NonPositiveInertia {
                    name: name.to_string(),
                    value,
                })
            }
            ParameterKind::Stiffness | ParameterKind::Damping
                if !(value.is_finite() && value >= 0.0) =>
            {
                Err(ModelError::NegativeCoefficient {
                    name: name.to_string(),
                    value,
                    unit: self.unit(),
                })
            }
            _ => Ok(()),
        }
    }
}

/// A named value of the model: a mass, a stiffness or a damping coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Unique name, e.g. `m_h`, `k_tp`, `c_st`.
    pub name: String,
    /// Mass, stiffness or damping.
    pub kind: ParameterKind,
    /// Value in SI units (see [`ParameterKind::unit`]).
    pub value: f64,
}

/// One degree of freedom: a mass moving vertically.
#[derive(Debug, Clone, PartialEq)]
pub struct Dof {
    /// Unique short name, e.g. `h`.
    pub name: String,
    /// Human-readable description, e.g. `head and neck`.
    pub description: String,
    /// Index of its mass in [`Model::parameters`].
    pub mass: usize,
}

/// An end of an element: a DOF, a point of a rigid body or a road contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    /// A DOF, by index (a body's name alone is its heave DOF, the centre of mass).
    Dof(usize),
    /// A point of a rigid body, by index into [`Model::points`].
    Point(usize),
    /// A road contact, by index into [`Model::contacts`] (`"road"` is contact `(0, 0)`).
    Road(usize),
}

/// Spring or damper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementKind {
    /// Force `k·(x_a − x_b)`.
    Spring,
    /// Force `c·(ẋ_a − ẋ_b)`.
    Damper,
}

/// A spring or a damper between two ends (DOFs, points of bodies, road contacts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Element {
    /// Spring or damper.
    pub kind: ElementKind,
    /// Index of its coefficient in [`Model::parameters`].
    pub parameter: usize,
    /// The two ends in the order of its `between` (the order a force response is signed by:
    /// `k·(x_a − x_b)`).
    pub ends: [Node; 2],
}

impl Element {
    /// A DOF end and the other end, when one end is a DOF (the DOF first; if both are, the first of
    /// `between`): the form of every element of a plain network of DOFs.
    pub fn dof_and_other(&self) -> Option<(usize, Node)> {
        match self.ends {
            [Node::Dof(a), b] => Some((a, b)),
            [a, Node::Dof(b)] => Some((b, a)),
            _ => None,
        }
    }
}

/// DOFs that play a part in the seed paper's metrics (SEAT = seat surface / seat base, STHT = head /
/// seat surface). Any may be absent in a general model; the metrics that need it are then omitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Roles {
    /// The head DOF (`h` in the paper's chain).
    pub head: Option<usize>,
    /// The seat cushion, i.e. the seat surface (`st`).
    pub seat_surface: Option<usize>,
    /// The seat base on the cabin floor (`cf`).
    pub seat_base: Option<usize>,
}

/// A linear lumped-parameter network excited by the road displacement.
///
/// Build one with [`Model::builder`], load one from a file with [`crate::file::from_toml_str`] or take a
/// preset from [`crate::presets`]. A `Model` is always valid: every constructor and setter validates.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    description: String,
    dofs: Vec<Dof>,
    parameters: Vec<Parameter>,
    elements: Vec<Element>,
    bodies: Vec<Body>,
    points: Vec<Point>,
    contacts: Vec<Contact>,
    roles: Roles,
    responses: Vec<NamedResponse>,
}

/// The assembled second-order system `M q̈ + C q̇ + K q = b y + b_c ẏ`, in DOF order.
///
/// With several road contacts the input is the vector of the contacts' displacements,
/// `M q̈ + C q̇ + K q = B y + B_c ẏ` (`input_stiffness`, `input_damping`: DOFs × contacts);
/// `road_stiffness` and `road_damping` are then their row sums, the coupling of the *common* input
/// (every contact moving together, the limit of infinite speed on one track). With one contact the
/// two forms are the same numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrices {
    /// Diagonal of the mass matrix, kg.
    pub mass: Vec<f64>,
    /// Damping matrix, N·s/m (symmetric).
    pub damping: Matrix,
    /// Stiffness matrix, N/m (symmetric).
    pub stiffness: Matrix,
    /// Road stiffness coupling `b` (N/m per DOF).
    pub road_stiffness: Vec<f64>,
    /// Road damping coupling `b_c` (N·s/m per DOF).
    pub road_damping: Vec<f64>,
    /// Stiffness coupling of each contact `B` (DOFs × contacts, N/m).
    pub input_stiffness: Matrix,
    /// Damping coupling of each contact `B_c` (DOFs × contacts, N·s/m).
    pub input_damping: Matrix,
    /// True when every DOF translates (no pitch or roll DOF): `K` and `C` are then a weighted
    /// graph Laplacian plus the road couplings on the diagonal, the form the chain recursion and
    /// the chain closed forms are written in.
    pub translational: bool,
}

impl Matrices {
    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.mass.len()
    }

    /// True when there is no DOF (never for a valid model).
    pub fn is_empty(&self) -> bool {
        self.mass.is_empty()
    }

    /// Number of road contacts (inputs).
    pub fn contacts(&self) -> usize {
        self.input_stiffness.cols()
    }

    /// True when `K` and `C` are tridiagonal in DOF order and every DOF translates: the network is a
    /// chain of springs and dampers and `H(jω)` can be computed by the O(n) chain recursion (a rigid
    /// body's pitch or roll couples its DOFs with lever arms, which that recursion does not know).
    pub fn is_tridiagonal(&self) -> bool {
        let n = self.len();
        self.translational
            && (0..n).all(|i| {
                (0..n).all(|j| {
                    i.abs_diff(j) <= 1
                        || (self.stiffness[(i, j)] == 0.0 && self.damping[(i, j)] == 0.0)
                })
            })
    }
}

/// First-order realisation `ẋ = A x + B y`, with outputs
/// displacements `q = [I 0] x` and accelerations `q̈ = C_a x + D_a y + E_a ẏ`.
///
/// The state is `x = [q; q̇ − M⁻¹ b_c y]` (`2n` entries, DOF order in each half). `E_a = M⁻¹ b_c` is
/// zero unless a damper connects a DOF to the road.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix `A` (`2n × 2n`).
    pub a: Matrix,
    /// Input vector `B` (`2n`), per metre of road displacement.
    pub b: Vec<f64>,
    /// Acceleration output matrix `C_a` (`n × 2n`).
    pub acc_c: Matrix,
    /// Acceleration feed-through of the road displacement `D_a` (`n`), 1/s².
    pub acc_d: Vec<f64>,
    /// Acceleration feed-through of the road velocity `E_a` (`n`), 1/s.
    pub acc_e: Vec<f64>,
}

impl StateSpace {
    /// Number of states (`2n`).
    pub fn states(&self) -> usize {
        self.b.len()
    }

    /// Number of DOFs (`n`).
    pub fn dofs(&self) -> usize {
        self.acc_d.len()
    }
}

/// First-order realisation with one input per road contact, `ẋ = A x + B y` (`y`: the contacts'
/// displacements in [`Model::contacts`] order), accelerations `q̈ = C_a x + D_a y + E_a ẏ`.
///
/// The state is `x = [q; q̇ − M⁻¹ B_c y]`; column `c` of `B`, `D_a`, `E_a` is what
/// [`StateSpace`]'s vectors are for a model whose only contact is `c` (with one contact the same
/// numbers, bit for bit).
#[derive(Debug, Clone, PartialEq)]
pub struct InputsStateSpace {
    /// State matrix `A` (`2n × 2n`).
    pub a: Matrix,
    /// Input matrix `B` (`2n × contacts`), per metre of each contact's displacement.
    pub b: Matrix,
    /// Acceleration output matrix `C_a` (`n × 2n`).
    pub acc_c: Matrix,
    /// Acceleration feed-through of the contacts' displacements `D_a` (`n × contacts`), 1/s².
    pub acc_d: Matrix,
    /// Acceleration feed-through of the contacts' velocities `E_a` (`n × contacts`), 1/s.
    pub acc_e: Matrix,
}

/// One DOF or one rigid body, in the order the builder received them.
#[derive(Debug, Clone)]
enum Entry {
    Dof {
        name: String,
        description: String,
        mass_name: String,
        mass_kg: f64,
    },
    Body {
        name: String,
        description: String,
        mass_kg: f64,
        pitch_kg_m2: Option<f64>,
        roll_kg_m2: Option<f64>,
    },
}

/// Collects DOFs, bodies and elements by name; [`ModelBuilder::build`] resolves and validates them.
#[derive(Debug, Clone, Default)]
pub struct ModelBuilder {
    name: String,
    description: String,
    entries: Vec<Entry>,
    elements: Vec<(ElementKind, String, String, String, f64)>,
    roles: [Option<String>; 3],
    responses: Vec<(String, String)>,
}

/// The name that stands for the road in element definitions.
pub const ROAD: &str = "road";

/// Most DOFs a model may have: every matrix is dense (`2n × 2n` states), and no lumped ride model
/// comes near this.
pub const MAX_DOFS: usize = 256;

/// Longest DOF or parameter name.
pub const MAX_NAME_LEN: usize = 64;

/// Checks a DOF or parameter name: 1 to [`MAX_NAME_LEN`] characters, an ASCII letter first, then ASCII
/// letters, digits, `_`, `-` or `.` (names become CSV column names and JSON keys).
pub(crate) fn check_name(what: &'static str, name: &str) -> Result<(), ModelError> {
    let mut chars = name.chars();
    let ok = name.len() <= MAX_NAME_LEN
        && chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if ok {
        Ok(())
    } else {
        Err(ModelError::InvalidName {
            what,
            name: name.to_string(),
        })
    }
}

impl ModelBuilder {
    /// Sets the description.
    pub fn description(mut self, text: &str) -> Self {
        self.description = text.to_string();
        self
    }

    /// Adds a DOF with its mass parameter.
    pub fn dof(mut self, name: &str, description: &str, mass_name: &str, mass_kg: f64) -> Self {
        self.entries.push(Entry::Dof {
            name: name.to_string(),
            description: description.to_string(),
            mass_name: mass_name.to_string(),
            mass_kg,
        });
        self
    }

    /// Adds a rigid body (see [`crate::geometry`]): the DOF `NAME.z` with mass `m_NAME`, and, when
    /// the inertias are given, `NAME.pitch` (`I_pitch_NAME`, kg·m²) and `NAME.roll`
    /// (`I_roll_NAME`). Element ends may then be `NAME` (the centre of mass) or `NAME@X[,Y]`.
    pub fn body(
        mut self,
        name: &str,
        description: &str,
        mass_kg: f64,
        pitch_inertia_kg_m2: Option<f64>,
        roll_inertia_kg_m2: Option<f64>,
    ) -> Self {
        self.entries.push(Entry::Body {
            name: name.to_string(),
            description: description.to_string(),
            mass_kg,
            pitch_kg_m2: pitch_inertia_kg_m2,
            roll_kg_m2: roll_inertia_kg_m2,
        });
        self
    }

    /// Adds a spring of stiffness `stiffness_n_m` between DOF `a` and DOF (or `"road"`) `b`.
    pub fn spring(self, name: &str, a: &str, b: &str, stiffness_n_m: f64) -> Self {
        self.element(ElementKind::Spring, name, a, b, stiffness_n_m)
    }

    /// Adds a damper of coefficient `damping_n_s_m` between DOF `a` and DOF (or `"road"`) `b`.
    pub fn damper(self, name: &str, a: &str, b: &str, damping_n_s_m: f64) -> Self {
        self.element(ElementKind::Damper, name, a, b, damping_n_s_m)
    }

    /// Adds a spring or a damper.
    pub fn element(mut self, kind: ElementKind, name: &str, a: &str, b: &str, value: f64) -> Self {
        self.elements
            .push((kind, name.to_string(), a.to_string(), b.to_string(), value));
        self
    }

    /// Names the head, seat-surface and seat-base DOFs used by SEAT and STHT.
    pub fn roles(
        mut self,
        head: Option<&str>,
        seat_surface: Option<&str>,
        seat_base: Option<&str>,
    ) -> Self {
        self.roles = [
            head.map(str::to_string),
            seat_surface.map(str::to_string),
            seat_base.map(str::to_string),
        ];
        self
    }

    /// Names a response (`suspension_travel` for `rel:s:u`, see [`crate::response`]), usable by
    /// name wherever a spec is.
    pub fn response(mut self, name: &str, spec: &str) -> Self {
        self.responses.push((name.to_string(), spec.to_string()));
        self
    }

    /// The DOFs (a body's heave, pitch and roll in its place), their mass and inertia parameters and
    /// the bodies, with every name checked and recorded in `names`.
    fn resolve_dofs(
        &self,
        dofs: &mut Vec<Dof>,
        parameters: &mut Vec<Parameter>,
        bodies: &mut Vec<Body>,
        names: &mut Vec<String>,
    ) -> Result<(), ModelError> {
        let add = |what: &'static str, name: &str, names: &mut Vec<String>| {
            check_name(what, name)?;
            if name == ROAD {
                return Err(ModelError::ReservedName {
                    name: name.to_string(),
                });
            }
            if names.iter().any(|n| n == name) {
                return Err(ModelError::DuplicateName {
                    name: name.to_string(),
                });
            }
            names.push(name.to_string());
            Ok(())
        };
        let mut push = |dofs: &mut Vec<Dof>, name: String, description: String, p: Parameter| {
            dofs.push(Dof {
                name,
                description,
                mass: parameters.len(),
            });
            parameters.push(p);
            dofs.len() - 1
        };
        for entry in &self.entries {
            match entry {
                Entry::Dof {
                    name,
                    description,
                    mass_name,
                    mass_kg,
                } => {
                    add("DOF", name, names)?;
                    add("parameter", mass_name, names)?;
                    let p = Parameter {
                        name: mass_name.clone(),
                        kind: ParameterKind::Mass,
                        value: *mass_kg,
                    };
                    push(dofs, name.clone(), description.clone(), p);
                }
                Entry::Body {
                    name,
                    description,
                    mass_kg,
                    pitch_kg_m2,
                    roll_kg_m2,
                } => {
                    add("body", name, names)?;
                    let what = if description.is_empty() {
                        name.as_str()
                    } else {
                        description.as_str()
                    };
                    let mut dof = |suffix: &str, text: String, p: Parameter, names: &mut Vec<_>| {
                        add("DOF", &format!("{name}.{suffix}"), names)?;
                        add("parameter", &p.name, names)?;
                        Ok::<usize, ModelError>(push(dofs, format!("{name}.{suffix}"), text, p))
                    };
                    let heave = dof(
                        "z",
                        format!("{what}: heave (m)"),
                        Parameter {
                            name: format!("m_{name}"),
                            kind: ParameterKind::Mass,
                            value: *mass_kg,
                        },
                        names,
                    )?;
                    let mut rotation = |suffix: &str, value: &Option<f64>, text: &str| {
                        value
                            .map(|v| {
                                let p = Parameter {
                                    name: format!("I_{suffix}_{name}"),
                                    kind: ParameterKind::Inertia,
                                    value: v,
                                };
                                dof(suffix, format!("{what}: {text}"), p, names)
                            })
                            .transpose()
                    };
                    let pitch = rotation("pitch", pitch_kg_m2, "pitch (rad, nose down)")?;
                    let roll = rotation("roll", roll_kg_m2, "roll (rad, left side up)")?;
                    bodies.push(Body {
                        name: name.clone(),
                        heave,
                        pitch,
                        roll,
                    });
                }
            }
        }
        if dofs.is_empty() {
            return Err(ModelError::Empty);
        }
        if dofs.len() > MAX_DOFS {
            return Err(ModelError::TooManyDofs {
                found: dofs.len(),
                max: MAX_DOFS,
            });
        }
        Ok(())
    }

    /// Resolves names and validates the model.
    pub fn build(self) -> Result<Model, ModelError> {
        let mut dofs = Vec::new();
        let mut parameters = Vec::new();
        let mut bodies = Vec::new();
        let mut names: Vec<String> = Vec::new();
        self.resolve_dofs(&mut dofs, &mut parameters, &mut bodies, &mut names)?;
        let mut model = Model {
            name: self.name.clone(),
            description: self.description.clone(),
            dofs,
            parameters,
            elements: Vec::new(),
            bodies,
            points: Vec::new(),
            contacts: Vec::new(),
            roles: Roles::default(),
            responses: Vec::new(),
        };
        for (kind, name, a, b, value) in &self.elements {
            model.add_element(&mut names, *kind, name, [a, b], *value)?;
        }
        let dof_names: Vec<String> = model.dofs.iter().map(|d| d.name.clone()).collect();
        let role = |role: &'static str, value: &Option<String>, default: &str| match value {
            Some(d) => dof_names
                .iter()
                .position(|n| n == d)
                .map(Some)
                .ok_or_else(|| ModelError::UnknownRole {
                    role,
                    dof: d.clone(),
                }),
            None => Ok(dof_names.iter().position(|n| n == default)),
        };
        let roles = Roles {
            head: role("head", &self.roles[0], "h")?,
            seat_surface: role("seat_surface", &self.roles[1], "st")?,
            seat_base: role("seat_base", &self.roles[2], "cf")?,
        };
        model.roles = roles;
        model.validate()?;
        // Named responses: each a spec (not another name), valid on the model, names unique.
        let mut named: Vec<NamedResponse> = Vec::new();
        for (name, spec) in &self.responses {
            let fail = |source: ResponseError| ModelError::Response {
                name: name.clone(),
                source: Box::new(source),
            };
            check_name("response", name)?;
            if named.iter().any(|n| &n.name == name) {
                return Err(fail(ResponseError::DuplicateLabel {
                    spec: spec.clone(),
                    label: name.clone(),
                }));
            }
            if !spec.contains(':') {
                return Err(fail(ResponseError::Malformed {
                    spec: spec.clone(),
                    reason: "a named response stands for a spec (acc:DOF, vel:DOF, disp:DOF, \
                             rel:A:B, force:E[+E...]), not for another name"
                        .into(),
                }));
            }
            let r = Response::resolve(&model, &format!("{name}={spec}")).map_err(fail)?;
            named.push(NamedResponse {
                name: name.clone(),
                spec: r.spec().to_string(),
            });
        }
        model.responses = named;
        Ok(model)
    }
}

impl Model {
    /// Resolves an element's two ends and adds it with its parameter (the builder's second step).
    fn add_element(
        &mut self,
        names: &mut Vec<String>,
        kind: ElementKind,
        name: &str,
        between: [&str; 2],
        value: f64,
    ) -> Result<(), ModelError> {
        check_name("parameter", name)?;
        let specs = [parse_end(name, between[0])?, parse_end(name, between[1])?];
        if matches!(specs, [EndSpec::Road(..), EndSpec::Road(..)]) {
            return Err(ModelError::RoadToRoad {
                element: name.to_string(),
            });
        }
        if name == ROAD {
            return Err(ModelError::ReservedName {
                name: name.to_string(),
            });
        }
        if names.iter().any(|n| n == name) {
            return Err(ModelError::DuplicateName {
                name: name.to_string(),
            });
        }
        names.push(name.to_string());
        let ends = [self.end(name, &specs[0])?, self.end(name, &specs[1])?];
        if let Some(what) = self.same_body(ends) {
            return Err(ModelError::SelfConnection {
                element: name.to_string(),
                dof: what,
            });
        }
        self.elements.push(Element {
            kind,
            parameter: self.parameters.len(),
            ends,
        });
        self.parameters.push(Parameter {
            name: name.to_string(),
            kind: match kind {
                ElementKind::Spring => ParameterKind::Stiffness,
                ElementKind::Damper => ParameterKind::Damping,
            },
            value,
        });
        Ok(())
    }

    /// The node of a parsed end, adding its point or contact on first use.
    fn end(&mut self, element: &str, spec: &EndSpec<'_>) -> Result<Node, ModelError> {
        match *spec {
            EndSpec::Road(x_m, y_m) => {
                let c = Contact { x_m, y_m };
                let i = match self.contacts.iter().position(|k| *k == c) {
                    Some(i) => i,
                    None => {
                        self.contacts.push(c);
                        self.contacts.len() - 1
                    }
                };
                Ok(Node::Road(i))
            }
            EndSpec::Name(n) => {
                if let Some(b) = self.bodies.iter().find(|b| b.name == n) {
                    return Ok(Node::Dof(b.heave));
                }
                self.dof_index(n)
                    .map(Node::Dof)
                    .ok_or_else(|| ModelError::UnknownDof {
                        element: element.to_string(),
                        dof: n.to_string(),
                        known: self.end_names(),
                    })
            }
            EndSpec::Point(n, x_m, y_m) => {
                let Some(body) = self.bodies.iter().position(|b| b.name == n) else {
                    return Err(ModelError::UnknownBody {
                        element: element.to_string(),
                        body: n.to_string(),
                        known: self.bodies.iter().map(|b| b.name.clone()).collect(),
                    });
                };
                let p = Point { body, x_m, y_m };
                let i = match self.points.iter().position(|k| *k == p) {
                    Some(i) => i,
                    None => {
                        self.points.push(p);
                        self.points.len() - 1
                    }
                };
                Ok(Node::Point(i))
            }
        }
    }

    /// What an element end may name: the DOFs, then the bodies.
    fn end_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.dofs.iter().map(|d| d.name.clone()).collect();
        names.extend(self.bodies.iter().map(|b| b.name.clone()));
        names
    }

    /// The DOF or body that both ends belong to, if they do (an element inside one rigid body, or
    /// from a DOF to itself).
    fn same_body(&self, ends: [Node; 2]) -> Option<String> {
        let owner = |n: Node| match n {
            Node::Dof(d) => Some(
                self.bodies
                    .iter()
                    .find(|b| b.dofs().any(|x| x == d))
                    .map_or_else(|| self.dofs[d].name.clone(), |b| b.name.clone()),
            ),
            Node::Point(p) => Some(self.bodies[self.points[p].body].name.clone()),
            Node::Road(_) => None,
        };
        match (owner(ends[0]), owner(ends[1])) {
            (Some(a), Some(b)) if a == b => Some(a),
            _ => None,
        }
    }

    /// Starts a model called `name`.
    pub fn builder(name: &str) -> ModelBuilder {
        ModelBuilder {
            name: name.to_string(),
            ..ModelBuilder::default()
        }
    }

    /// The model's name (e.g. `paper-8dof`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The model's description.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// The DOFs in order.
    pub fn dofs(&self) -> &[Dof] {
        &self.dofs
    }

    /// The DOF names in order.
    pub fn dof_names(&self) -> Vec<&str> {
        self.dofs.iter().map(|d| d.name.as_str()).collect()
    }

    /// Index of the DOF called `name`.
    pub fn dof_index(&self, name: &str) -> Option<usize> {
        self.dofs.iter().position(|d| d.name == name)
    }

    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.dofs.len()
    }

    /// Always false: a valid model has at least one DOF.
    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }

    /// The named parameters: masses in DOF order, then element coefficients in declaration order.
    pub fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }

    /// The elements in declaration order.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// The DOFs used by SEAT and STHT.
    pub fn roles(&self) -> Roles {
        self.roles
    }

    /// The two ends of element `index` in the order of its `between` (the order a force response
    /// is signed by: `k·(x_a − x_b)`).
    ///
    /// # Panics
    /// If `index` is out of range.
    pub fn element_ends(&self, index: usize) -> (Node, Node) {
        let [a, b] = self.elements[index].ends;
        (a, b)
    }

    /// The rigid bodies in declaration order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The points of bodies that elements are attached to, in order of first use.
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// The road contacts (inputs) in order of first use; `"road"` is the contact at `(0, 0)`.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The body whose DOF `dof` is, with the motion (`"heave"`, `"pitch"` or `"roll"`).
    pub fn body_of(&self, dof: usize) -> Option<(&Body, &'static str)> {
        self.bodies.iter().find_map(|b| {
            if b.heave == dof {
                Some((b, "heave"))
            } else if b.pitch == Some(dof) {
                Some((b, "pitch"))
            } else if b.roll == Some(dof) {
                Some((b, "roll"))
            } else {
                None
            }
        })
    }

    /// True when some DOF is a pitch or a roll.
    pub fn has_rotations(&self) -> bool {
        self.bodies
            .iter()
            .any(|b| b.pitch.is_some() || b.roll.is_some())
    }

    /// The vertical displacement of an end as a linear form over the DOFs (and its contact).
    ///
    /// # Panics
    /// If `node` does not belong to this model.
    pub fn end_terms(&self, node: Node) -> EndTerms {
        match node {
            Node::Dof(d) => EndTerms::dof(d),
            Node::Point(p) => {
                let p = &self.points[p];
                EndTerms::point(&self.bodies[p.body], p)
            }
            Node::Road(c) => EndTerms::contact(c),
        }
    }

    /// The responses the model names (`[[response]]` in a model file), in declaration order.
    pub fn named_responses(&self) -> &[NamedResponse] {
        &self.responses
    }

    /// Resolves a response request `[LABEL=]SPEC` or `[LABEL=]NAME` (see [`crate::response`]).
    pub fn response(&self, request: &str) -> Result<Response, ResponseError> {
        Response::resolve(self, request)
    }

    /// Resolves every request; a label used twice is refused.
    pub fn responses<S: AsRef<str>>(&self, requests: &[S]) -> Result<Vec<Response>, ResponseError> {
        resolve_all(self, requests)
    }

    /// The parameter names in order.
    pub fn parameter_names(&self) -> Vec<String> {
        self.parameters.iter().map(|p| p.name.clone()).collect()
    }

    /// Index of the parameter called `name`, or an error listing the known names.
    pub fn parameter_index(&self, name: &str) -> Result<usize, ModelError> {
        self.parameters
            .iter()
            .position(|p| p.name == name)
            .ok_or_else(|| ModelError::UnknownParameter {
                name: name.to_string(),
                known: self.parameter_names(),
            })
    }

    /// The value of the parameter called `name`.
    pub fn get(&self, name: &str) -> Result<f64, ModelError> {
        Ok(self.parameters[self.parameter_index(name)?].value)
    }

    /// Sets the parameter called `name`; the model is unchanged if the result would be invalid.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        let i = self.parameter_index(name)?;
        self.set_index(i, value)
    }

    /// Sets parameter `index` (see [`Model::parameters`]); the model is unchanged on error.
    ///
    /// # Panics
    /// If `index` is out of range.
    pub fn set_index(&mut self, index: usize, value: f64) -> Result<(), ModelError> {
        let p = &self.parameters[index];
        p.kind.check(&p.name, value)?;
        let old = p.value;
        self.parameters[index].value = value;
        if let Err(e) = self.check_grounded() {
            self.parameters[index].value = old;
            return Err(e);
        }
        Ok(())
    }

    /// Checks every parameter value and that every DOF has a stiff path to the road.
    pub fn validate(&self) -> Result<(), ModelError> {
        for p in &self.parameters {
            p.kind.check(&p.name, p.value)?;
        }
        self.check_grounded()
    }

    fn check_grounded(&self) -> Result<(), ModelError> {
        // Union–find over DOFs plus the road (index n), joined by springs with k > 0: an element
        // joins every DOF its ends move (a point moves its body's heave, pitch and roll).
        let n = self.dofs.len();
        let mut parent: Vec<usize> = (0..=n).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for e in &self.elements {
            if e.kind != ElementKind::Spring || self.parameters[e.parameter].value <= 0.0 {
                continue;
            }
            let mut joined: Option<usize> = None;
            for end in e.ends {
                let t = self.end_terms(end);
                let nodes = t
                    .dofs()
                    .iter()
                    .filter(|(_, g)| *g != 0.0)
                    .map(|(d, _)| *d)
                    .chain(t.contact.map(|_| n));
                for i in nodes {
                    let ri = root(&mut parent, i);
                    match joined {
                        None => joined = Some(ri),
                        Some(j) => {
                            let rj = root(&mut parent, j);
                            parent[ri] = rj;
                        }
                    }
                }
            }
        }
        let road = root(&mut parent, n);
        let loose: Vec<usize> = (0..n).filter(|&i| root(&mut parent, i) != road).collect();
        // A loose pitch or roll (no spring with a lever arm for it) is a rigid-body mode of its
        // body; any other loose DOF is ungrounded.
        let rotation = |i: usize| self.body_of(i).filter(|(_, m)| *m != "heave");
        let plain: Vec<String> = loose
            .iter()
            .filter(|&&i| rotation(i).is_none())
            .map(|&i| self.dofs[i].name.clone())
            .collect();
        if !plain.is_empty() {
            return Err(ModelError::NotGrounded { dofs: plain });
        }
        if let Some((i, (body, motion))) = loose.iter().find_map(|&i| rotation(i).map(|r| (i, r))) {
            return Err(ModelError::RigidBodyMode {
                body: Some(body.name.clone()),
                dof: self.dofs[i].name.clone(),
                motion,
            });
        }
        if self.has_rotations() {
            self.check_rigid_modes()?;
        }
        Ok(())
    }

    /// With pitch or roll DOFs, being connected is not enough: springs all at one X leave the pitch
    /// free. `K` (springs only) must be positive definite; a Cholesky factorisation of `K` scaled
    /// to a unit diagonal finds the first DOF (in DOF order) that the others leave unconstrained.
    fn check_rigid_modes(&self) -> Result<(), ModelError> {
        /// A pivot below this (relative to its diagonal) is a free motion: f64 factors of a
        /// well-posed model are far above it.
        const PIVOT: f64 = 1e-10;
        let k = self.assemble().stiffness;
        let n = self.dofs.len();
        let scale: Vec<f64> = (0..n).map(|i| k[(i, i)].max(0.0).sqrt()).collect();
        let mut l = Matrix::zeros(n, n);
        for j in 0..n {
            let free = |j: usize| {
                let (body, motion) = match self.body_of(j) {
                    Some((b, m)) => (Some(b.name.clone()), m),
                    None => (None, "heave"),
                };
                ModelError::RigidBodyMode {
                    body,
                    dof: self.dofs[j].name.clone(),
                    motion,
                }
            };
            if scale[j] == 0.0 {
                return Err(free(j));
            }
            let mut d = 1.0;
            for p in 0..j {
                d -= l[(j, p)] * l[(j, p)];
            }
            if d <= PIVOT {
                return Err(free(j));
            }
            let d = d.sqrt();
            l[(j, j)] = d;
            for i in j + 1..n {
                let mut v = if scale[i] == 0.0 {
                    0.0
                } else {
                    k[(i, j)] / (scale[i] * scale[j])
                };
                for p in 0..j {
                    v -= l[(i, p)] * l[(j, p)];
                }
                l[(i, j)] = v / d;
            }
        }
        Ok(())
    }

    /// Assembles `M`, `C`, `K`, `b`, `b_c` and the per-contact `B`, `B_c` (see [`Matrices`]).
    ///
    /// An element of coefficient `v` whose ends move `gᵀq + rᵀy` each adds `v·G·Gᵀ` to `K` (or `C`)
    /// and `−v·G·Rᵀ` to `B` (`B_c`), with `G = g_a − g_b`, `R = r_a − r_b`.
    pub fn assemble(&self) -> Matrices {
        let n = self.dofs.len();
        let contacts = self.contacts.len();
        let mut m = Matrices {
            mass: self
                .dofs
                .iter()
                .map(|d| self.parameters[d.mass].value)
                .collect(),
            damping: Matrix::zeros(n, n),
            stiffness: Matrix::zeros(n, n),
            road_stiffness: vec![0.0; n],
            road_damping: vec![0.0; n],
            input_stiffness: Matrix::zeros(n, contacts),
            input_damping: Matrix::zeros(n, contacts),
            translational: !self.has_rotations(),
        };
        for e in &self.elements {
            let v = self.parameters[e.parameter].value;
            let (mat, input) = match e.kind {
                ElementKind::Spring => (&mut m.stiffness, &mut m.input_stiffness),
                ElementKind::Damper => (&mut m.damping, &mut m.input_damping),
            };
            let [a, b] = e.ends.map(|end| self.end_terms(end));
            // G as (dof, gain) pairs, a's first; R as (contact, sign).
            let g: Vec<(usize, f64)> = a
                .dofs()
                .iter()
                .copied()
                .chain(b.dofs().iter().map(|&(d, x)| (d, -x)))
                .filter(|(_, x)| *x != 0.0)
                .collect();
            let r: Vec<(usize, f64)> = a
                .contact
                .map(|c| (c, 1.0))
                .into_iter()
                .chain(b.contact.map(|c| (c, -1.0)))
                .collect();
            for &(i, gi) in &g {
                for &(j, gj) in &g {
                    mat[(i, j)] += v * gi * gj;
                }
                for &(c, rc) in &r {
                    input[(i, c)] -= v * gi * rc;
                }
            }
        }
        for i in 0..n {
            for c in 0..contacts {
                m.road_stiffness[i] += m.input_stiffness[(i, c)];
                m.road_damping[i] += m.input_damping[(i, c)];
            }
        }
        m
    }

    /// The first-order realisation (see [`StateSpace`] for the state and output conventions).
    pub fn state_space(&self) -> StateSpace {
        let m = self.assemble();
        let n = m.len();
        let mut a = Matrix::zeros(2 * n, 2 * n);
        let mut b = vec![0.0; 2 * n];
        let mut acc_c = Matrix::zeros(n, 2 * n);
        let mut acc_d = vec![0.0; n];
        let acc_e: Vec<f64> = (0..n).map(|i| m.road_damping[i] / m.mass[i]).collect();
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            b[i] = acc_e[i];
            let mut cme = 0.0; // (C M⁻¹ b_c)_i
            for j in 0..n {
                a[(n + i, j)] = -m.stiffness[(i, j)] / m.mass[i];
                a[(n + i, n + j)] = -m.damping[(i, j)] / m.mass[i];
                cme += m.damping[(i, j)] * acc_e[j];
            }
            b[n + i] = (m.road_stiffness[i] - cme) / m.mass[i];
            acc_d[i] = b[n + i];
            for j in 0..2 * n {
                acc_c[(i, j)] = a[(n + i, j)];
            }
        }
        StateSpace {
            a,
            b,
            acc_c,
            acc_d,
            acc_e,
        }
    }

    /// The first-order realisation with one input per road contact ([`InputsStateSpace`]); `A`
    /// and `C_a` are those of [`Model::state_space`].
    pub fn inputs_state_space(&self) -> InputsStateSpace {
        let m = self.assemble();
        let ss = self.state_space();
        let (n, contacts) = (m.len(), m.contacts());
        let acc_e = Matrix::from_fn(n, contacts, |i, c| m.input_damping[(i, c)] / m.mass[i]);
        let mut b = Matrix::zeros(2 * n, contacts);
        for c in 0..contacts {
            for i in 0..n {
                b[(i, c)] = acc_e[(i, c)];
                let mut cme = 0.0; // (C M⁻¹ B_c)_ic
                for j in 0..n {
                    cme += m.damping[(i, j)] * acc_e[(j, c)];
                }
                b[(n + i, c)] = (m.input_stiffness[(i, c)] - cme) / m.mass[i];
            }
        }
        let acc_d = Matrix::from_fn(n, contacts, |i, c| b[(n + i, c)]);
        InputsStateSpace {
            a: ss.a,
            b,
            acc_c: ss.acc_c,
            acc_d,
            acc_e,
        }
    }
}

#[cfg(test)]
mod check_tests {
    use super::ParameterKind;

    /// The fast path of `check` decides every value as the full test (`refuse`, the check as it
    /// was) does: the edges of each range, zeros, subnormals, infinities, NaN and a sweep.
    #[test]
    fn the_fast_path_agrees_with_the_full_check() {
        let kinds = [
            ParameterKind::Mass,
            ParameterKind::Stiffness,
            ParameterKind::Damping,
            ParameterKind::Inertia,
        ];
        for kind in kinds {
            let (min, max) = kind.range();
            let mut values = vec![
                0.0,
                -0.0,
                f64::MIN_POSITIVE,
                5e-324,
                -5e-324,
                min,
                min * (1.0 - f64::EPSILON),
                min * (1.0 + f64::EPSILON),
                max,
                max * (1.0 + f64::EPSILON),
                max * (1.0 - f64::EPSILON),
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NAN,
                -1.0,
                1.0,
                f64::MAX,
            ];
            values.extend((-330..=330).map(|e| 10f64.powi(e)));
            values.extend((-330..=330).map(|e| -(10f64.powi(e))));
            for v in values {
                // Compared as text: a NaN in an error is not equal to itself.
                let (fast, full) = (kind.check("p", v), kind.refuse("p", v));
                assert_eq!(format!("{fast:?}"), format!("{full:?}"), "{kind:?} {v:e}");
            }
        }
    }
}
