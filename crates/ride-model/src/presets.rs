//! Built-in models.
//!
//! | name | DOFs | source |
//! |---|---|---|
//! | `paper-8dof` | h, ut, lt, tp, st, cf, s, u | the seed paper, Section 2.1 (Boileau–Rakheja driver, 2-DOF seat, quarter car) |
//! | `quarter-car` | s, u | the paper's quarter car alone |
//! | `seat-quarter-car` | st, cf, s, u | the paper's 2-DOF seat on its quarter car, without occupant |
//! | `driver-rigid-seat` | h, ut, lt, tp | the Boileau–Rakheja driver on a rigid seat (the seat is the base) |
//! | `half-car-driver` | h, ut, lt, tp, st, cf, u_f, u_r, car.z, car.pitch | the paper's driver and seat on a half car (body heave and pitch, two axles, two road contacts) |
//! | `full-car-driver` | h, ut, lt, tp, st, cf, u_fl, u_fr, u_rl, u_rr, car.z, car.pitch, car.roll | the paper's driver and seat on a full car (four wheels, two tracks) |
//! | `full-car-two-occupants` | the 13 above, then p_h, p_ut, p_lt, p_tp, p_st, p_cf | the same with a passenger on a second seat at `Y = −0.37` m (19 DOFs) |
//!
//! Every preset is also a file in `data/` (`data/<name>.toml`); tests hold them equal. The values of
//! the chains are the seed paper's (Section 2.1).
//!
//! ## The vehicle presets
//! The occupant (Boileau–Rakheja 4-DOF driver) and the 2-DOF seat are the paper's, unchanged; the
//! seat frame `cf` is mounted on the body at the driver's seat point. Each axle end is the paper's
//! quarter car: suspension `k_s` 20000 N/m, `c_s` 2000 N·s/m, unsprung mass 27 kg, tire 160000 N/m
//! (tire damper 0), so the body carries the paper's 270 kg per wheel: 540 kg for the half car (one
//! side of the vehicle), 1080 kg for the full car. What the paper does not give is stated here:
//! - wheelbase 2.7 m with the centre of mass mid-way (`a = b = 1.35` m; front and rear equal, so
//!   heave and pitch of the bare body decouple);
//! - pitch inertia from a dynamic index `k_y²/(a·b) = 1` (Gillespie, *Fundamentals of Vehicle
//!   Dynamics*, SAE 1992, ch. 5: passenger cars lie near 1), `I_pitch = m·a·b`: 984.15 kg·m² (half
//!   car), 1968.3 kg·m² (full car);
//! - track 1.5 m (contacts at `Y = ±0.75` m) and roll inertia 450 kg·m² (a roll radius of gyration
//!   of 0.65 m for 1080 kg, an assumed typical value; the issue's example uses 450 kg·m²);
//! - the driver's seat point 0.3 m behind the centre of mass (`X = −0.3` m; a front seat near the
//!   middle of the wheelbase), and in the full car 0.37 m left of the centre line (`Y = 0.37` m: a
//!   left-hand-drive driver, so that roll reaches the seat).
//!
//! Contacts: `road@1.35` and `road@-1.35` (half car, one track); `road@±1.35,±0.75` (full car, two
//! tracks), the vehicle reference being the centre of mass.
//!
//! Named responses ([`crate::response`]), where the model has the DOFs:
//!
//! | name | spec | what it is |
//! |---|---|---|
//! | `suspension_travel` | `rel:s:u` | suspension working space (the bump stops bound it) |
//! | `tire_deflection` | `rel:u:road` | tire deflection |
//! | `tire_force` | `force:k_u+c_u` | dynamic tire load (road holding), `k_u (x_u − y) + c_u (ẋ_u − ẏ)` |
//! | `seat_travel` | `rel:cf:s` | seat suspension travel (seat frame on the cabin) |
//! | `cushion_deflection` | `rel:st:cf` | seat cushion deflection |
//!
//! `paper-8dof` and `seat-quarter-car` name all five, `quarter-car` the first three;
//! `driver-rigid-seat` names none.
//!
//! Roles: `paper-8dof` has all three (head `h`, seat surface `st`, seat base `cf`), so SEAT and STHT
//! are defined. `seat-quarter-car` has the seat surface and base (SEAT, no STHT). In
//! `driver-rigid-seat` the seat is rigid and *is* the base: the "road" input is the seat-surface
//! motion, so the head's transmissibility `H_h` is itself the seat-to-head transmissibility; the
//! model names only the head role, and SEAT and STHT (which need seat DOFs) are omitted.
use crate::{ElementKind, Model};

/// Names of the built-in presets.
pub const NAMES: &[&str] = &[
    "paper-8dof",
    "quarter-car",
    "seat-quarter-car",
    "driver-rigid-seat",
    "half-car-driver",
    "full-car-driver",
    "full-car-two-occupants",
];

/// The preset called `name`, if there is one.
pub fn by_name(name: &str) -> Option<Model> {
    match name {
        "paper-8dof" => Some(paper_8dof()),
        "quarter-car" => Some(quarter_car()),
        "seat-quarter-car" => Some(seat_quarter_car()),
        "driver-rigid-seat" => Some(driver_rigid_seat()),
        "half-car-driver" => Some(half_car_driver()),
        "full-car-driver" => Some(full_car_driver()),
        "full-car-two-occupants" => Some(full_car_two_occupants()),
        _ => None,
    }
}

/// The named responses of the presets, in order (see the module documentation).
const RESPONSES: [(&str, &str); 5] = [
    ("suspension_travel", "rel:s:u"),
    ("tire_deflection", "rel:u:road"),
    ("tire_force", "force:k_u+c_u"),
    ("seat_travel", "rel:cf:s"),
    ("cushion_deflection", "rel:st:cf"),
];

/// A chain `dofs[0] – dofs[1] – … – road`: link i joins DOF i and DOF i+1 (the last joins the road)
/// with `k_<upper>` and `c_<upper>`; springs first, then dampers (the file order of `data/`).
fn chain(
    name: &str,
    description: &str,
    dofs: &[(&str, &str, f64)],
    k: &[f64],
    c: &[f64],
    responses: &[(&str, &str)],
) -> Model {
    let mut b = Model::builder(name).description(description);
    for (n, d, m) in dofs {
        b = b.dof(n, d, &format!("m_{n}"), *m);
    }
    let lower = |i: usize| dofs.get(i + 1).map_or("road", |d| d.0);
    for (i, k) in k.iter().enumerate() {
        b = b.spring(&format!("k_{}", dofs[i].0), dofs[i].0, lower(i), *k);
    }
    for (i, c) in c.iter().enumerate() {
        b = b.damper(&format!("c_{}", dofs[i].0), dofs[i].0, lower(i), *c);
    }
    for (n, spec) in responses {
        b = b.response(n, spec);
    }
    b.build()
        .unwrap_or_else(|e| panic!("the {name} preset is valid: {e}"))
}

/// The seed paper's 2-DOF seat (cushion `st`, frame `cf`) on its quarter car (`s`, `u`), without the
/// occupant: SEAT = `|H_st/H_cf|` is defined, STHT is not (no head).
pub fn seat_quarter_car() -> Model {
    chain(
        "seat-quarter-car",
        "Seed paper's 2-DOF seat on its 2-DOF quarter car, without occupant",
        &[
            ("st", "seat cushion", 1.0),
            ("cf", "cabin floor and seat frame", 15.0),
            ("s", "sprung mass", 270.0),
            ("u", "unsprung mass", 27.0),
        ],
        &[18000.0, 31000.0, 20000.0, 160000.0],
        &[200.0, 830.0, 2000.0, 0.0],
        &RESPONSES,
    )
}

/// The Boileau–Rakheja 4-DOF driver (head–neck `h`, upper torso `ut`, lower torso `lt`,
/// thighs–pelvis `tp`) on a rigid seat: `k_tp`, `c_tp` join `tp` to the base, which is the seat
/// surface. The input `y` is therefore the seat motion and `H_h` the seat-to-head transmissibility.
pub fn driver_rigid_seat() -> Model {
    chain(
        "driver-rigid-seat",
        "Boileau-Rakheja 4-DOF driver on a rigid seat: the base (input) is the seat surface",
        &[
            ("h", "head and neck", 5.31),
            ("ut", "chest and upper torso", 28.49),
            ("lt", "lower torso", 8.62),
            ("tp", "thighs and pelvis", 12.78),
        ],
        &[310000.0, 183000.0, 162800.0, 90000.0],
        &[400.0, 4750.0, 4585.0, 2064.0],
        &[],
    )
}

/// The seed paper's 8-DOF vehicle–seat–driver chain with its default values.
///
/// Link i joins DOF i and DOF i+1 with a spring and a damper named after the upper DOF; the tire
/// spring `k_u` and the tire damper `c_u` (0 by default, as in the paper) join `u` to the road.
/// The lt–tp damper is `c_lt` (the paper's Eq. 4 misprints it as `c_ut`).
pub fn paper_8dof() -> Model {
    let dofs = [
        ("h", "head and neck", 5.31),
        ("ut", "chest and upper torso", 28.49),
        ("lt", "lower torso", 8.62),
        ("tp", "thighs and pelvis", 12.78),
        ("st", "seat cushion", 1.0),
        ("cf", "cabin floor and seat frame", 15.0),
        ("s", "sprung mass", 270.0),
        ("u", "unsprung mass", 27.0),
    ];
    let k = [
        310000.0, 183000.0, 162800.0, 90000.0, 18000.0, 31000.0, 20000.0,
    ];
    let c = [400.0, 4750.0, 4585.0, 2064.0, 200.0, 830.0, 2000.0];
    let mut b = Model::builder("paper-8dof").description(
        "Seed paper's 8-DOF chain: Boileau-Rakheja 4-DOF driver, 2-DOF seat, 2-DOF quarter car",
    );
    for (name, description, mass) in dofs {
        b = b.dof(name, description, &format!("m_{name}"), mass);
    }
    for i in 0..7 {
        let (upper, lower) = (dofs[i].0, dofs[i + 1].0);
        b = b.spring(&format!("k_{upper}"), upper, lower, k[i]);
    }
    b = b.spring("k_u", "u", "road", 160000.0);
    for i in 0..7 {
        let (upper, lower) = (dofs[i].0, dofs[i + 1].0);
        b = b.damper(&format!("c_{upper}"), upper, lower, c[i]);
    }
    b = b.damper("c_u", "u", "road", 0.0);
    for (n, spec) in RESPONSES {
        b = b.response(n, spec);
    }
    b.build().expect("the paper-8dof preset is valid")
}

/// The paper's 2-DOF quarter car (sprung mass `s`, unsprung mass `u`).
pub fn quarter_car() -> Model {
    Model::builder("quarter-car")
        .description("2-DOF quarter car of the seed paper")
        .dof("s", "sprung mass", "m_s", 270.0)
        .dof("u", "unsprung mass", "m_u", 27.0)
        .spring("k_s", "s", "u", 20000.0)
        .spring("k_u", "u", "road", 160000.0)
        .damper("c_s", "s", "u", 2000.0)
        .damper("c_u", "u", "road", 0.0)
        .response(RESPONSES[0].0, RESPONSES[0].1)
        .response(RESPONSES[1].0, RESPONSES[1].1)
        .response(RESPONSES[2].0, RESPONSES[2].1)
        .build()
        .expect("the quarter-car preset is valid")
}

/// The paper's driver (`h`, `ut`, `lt`, `tp`) and seat (`st`, `cf`): DOFs, and the links down to
/// `cf` (springs, then dampers are added by the caller in file order).
const OCCUPANT: [(&str, &str, f64); 6] = [
    ("h", "head and neck", 5.31),
    ("ut", "chest and upper torso", 28.49),
    ("lt", "lower torso", 8.62),
    ("tp", "thighs and pelvis", 12.78),
    ("st", "seat cushion", 1.0),
    ("cf", "cabin floor and seat frame", 15.0),
];
const OCCUPANT_K: [f64; 5] = [310000.0, 183000.0, 162800.0, 90000.0, 18000.0];
const OCCUPANT_C: [f64; 5] = [400.0, 4750.0, 4585.0, 2064.0, 200.0];

/// One wheel of a vehicle preset: suffix, the body point of its suspension, its road contact.
struct Wheel {
    suffix: &'static str,
    point: &'static str,
    road: &'static str,
}

/// The occupants and seats on a body `car` with the given wheels (each the paper's quarter car):
/// per seat its DOFs' prefix (`""` for the driver, `p_` for a passenger: `p_h`, …, `p_cf`) and
/// the body point its frame is mounted at.
fn vehicle(
    name: &str,
    description: &str,
    (mass_kg, pitch, roll): (f64, Option<f64>, Option<f64>),
    seats: &[(&str, &str)],
    wheels: &[Wheel],
) -> Model {
    let mut b = Model::builder(name).description(description);
    for (prefix, _) in seats {
        for (n, d, m) in OCCUPANT {
            let n = format!("{prefix}{n}");
            b = b.dof(&n, d, &format!("m_{n}"), m);
        }
    }
    for w in wheels {
        let u = format!("u_{}", w.suffix);
        b = b.dof(
            &u,
            &format!("unsprung mass {}", w.suffix),
            &format!("m_{u}"),
            27.0,
        );
    }
    b = b.body("car", "vehicle body", mass_kg, pitch, roll);
    // Springs, then dampers: per seat the occupant's chain and the frame's mount, then the wheels.
    for (kind, values, mount, s_u) in [
        (
            ElementKind::Spring,
            OCCUPANT_K,
            31000.0,
            [20000.0, 160000.0],
        ),
        (ElementKind::Damper, OCCUPANT_C, 830.0, [2000.0, 0.0]),
    ] {
        let letter = if kind == ElementKind::Spring {
            "k"
        } else {
            "c"
        };
        for (prefix, seat) in seats {
            for i in 0..5 {
                let (upper, lower) = (
                    format!("{prefix}{}", OCCUPANT[i].0),
                    format!("{prefix}{}", OCCUPANT[i + 1].0),
                );
                b = b.element(
                    kind,
                    &format!("{letter}_{upper}"),
                    &upper,
                    &lower,
                    values[i],
                );
            }
            let cf = format!("{prefix}cf");
            b = b.element(kind, &format!("{letter}_{cf}"), &cf, seat, mount);
        }
        for w in wheels {
            let u = format!("u_{}", w.suffix);
            b = b.element(
                kind,
                &format!("{letter}_s_{}", w.suffix),
                w.point,
                &u,
                s_u[0],
            );
            b = b.element(
                kind,
                &format!("{letter}_u_{}", w.suffix),
                &u,
                w.road,
                s_u[1],
            );
        }
    }
    b.roles(Some("h"), Some("st"), Some("cf"))
        .build()
        .unwrap_or_else(|e| panic!("the {name} preset is valid: {e}"))
}

/// The paper's driver and seat on a half car: body heave `car.z` and pitch `car.pitch` (540 kg,
/// 984.15 kg·m²), front and rear wheels `u_f`, `u_r` 1.35 m either side of the centre of mass on
/// one track, the seat frame mounted 0.3 m behind the centre of mass (see the module documentation
/// for the sources and assumptions).
pub fn half_car_driver() -> Model {
    vehicle(
        "half-car-driver",
        "Seed paper's driver and seat on a half car (heave, pitch; wheelbase 2.7 m, seat 0.3 m behind the centre of mass)",
        (540.0, Some(984.15), None),
        &[("", "car@-0.3")],
        &[
            Wheel {
                suffix: "f",
                point: "car@1.35",
                road: "road@1.35",
            },
            Wheel {
                suffix: "r",
                point: "car@-1.35",
                road: "road@-1.35",
            },
        ],
    )
}

/// The paper's driver and seat on a full car: body heave, pitch and roll (1080 kg, 1968.3 kg·m²,
/// 450 kg·m²), four wheels `u_fl`, `u_fr`, `u_rl`, `u_rr` at `X = ±1.35`, `Y = ±0.75` m on two
/// tracks, the seat frame mounted at `X = −0.3`, `Y = 0.37` m.
pub fn full_car_driver() -> Model {
    vehicle(
        "full-car-driver",
        "Seed paper's driver and seat on a full car (heave, pitch, roll; wheelbase 2.7 m, track 1.5 m, seat at X -0.3 m, Y 0.37 m)",
        (1080.0, Some(1968.3), Some(450.0)),
        &[("", "car@-0.3,0.37")],
        &FULL_CAR_WHEELS,
    )
}

/// The four wheels of the full car: `X = ±1.35`, `Y = ±0.75` m, on two tracks.
const FULL_CAR_WHEELS: [Wheel; 4] = [
    Wheel {
        suffix: "fl",
        point: "car@1.35,0.75",
        road: "road@1.35,0.75",
    },
    Wheel {
        suffix: "fr",
        point: "car@1.35,-0.75",
        road: "road@1.35,-0.75",
    },
    Wheel {
        suffix: "rl",
        point: "car@-1.35,0.75",
        road: "road@-1.35,0.75",
    },
    Wheel {
        suffix: "rr",
        point: "car@-1.35,-0.75",
        road: "road@-1.35,-0.75",
    },
];

/// [`full_car_driver`] with the seat and occupant of a passenger beside the driver (`p_h`, `p_ut`,
/// `p_lt`, `p_tp`, `p_st`, `p_cf`: the paper's driver and seat again, its frame at `X = −0.3`,
/// `Y = −0.37` m): 19 DOFs, 4 road inputs. The roles stay the driver's.
pub fn full_car_two_occupants() -> Model {
    vehicle(
        "full-car-two-occupants",
        "Seed paper's driver and seat, and a passenger on a second one, on a full car (heave, pitch, roll; wheelbase 2.7 m, track 1.5 m, seats at X -0.3 m, Y +/-0.37 m)",
        (1080.0, Some(1968.3), Some(450.0)),
        &[("", "car@-0.3,0.37"), ("p_", "car@-0.3,-0.37")],
        &FULL_CAR_WHEELS,
    )
}
