//! Beyond the paper: the quarter-car driver against the half-car driver at the same seat.
//!
//! The paper's 8-DOF chain (the report's model) and `half-car-driver` (the same driver and seat
//! on a half car whose axles are each the paper's quarter car, the seat 0.3 m behind the centre
//! of mass) on the class E road over the report's speeds: head RMS, SEAT, STHT and the seat's Wk
//! RMS, each exactly what `ride spectral [--preset half-car-driver] --speed-kmh V` reports
//! (`tests/cli_paper.rs` re-evaluates rows of the CSV by the CLI). The wheelbase filter shows in
//! the body's PSDs at one speed: the rear axle meets the road `L/v` later, so the heave vanishes
//! at `(2k+1)·v/(2L)` and the pitch at `k·v/L`.
use std::fmt::Write as _;

use ride_model::{presets, Model};

use super::markdown::fmt;
use crate::error::Result;
use crate::number::CsvWriter;
use crate::plot::{Axis, Figure, Panel, Series};
use crate::spectral::{self, PsdCurve, SpectralConfig};

/// The speeds of the comparison, km/h.
pub const SPEEDS_KMH: [f64; 11] = [
    20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0,
];

/// The speed of the PSD figure, km/h.
pub const PSD_SPEED_KMH: f64 = 60.0;

/// The PSD figure's band, Hz, and its points.
const PSD_BAND_HZ: (f64, f64) = (0.5, 20.0);
const PSD_POINTS: usize = 400;

/// One model at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedRow {
    /// `quarter-car` (the report's model) or `half-car`.
    pub model: String,
    /// km/h.
    pub speed_kmh: f64,
    /// Head RMS, m/s² (0.5–80 Hz, unweighted).
    pub rms_h_m_s2: f64,
    /// SEAT.
    pub seat: f64,
    /// STHT.
    pub stht: f64,
    /// The seat surface's Wk-weighted RMS, m/s².
    pub seat_wk_rms_m_s2: f64,
}

/// The section's numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleSection {
    /// The two models' names.
    pub names: [String; 2],
    /// Per model (the quarter car first) and speed.
    pub rows: Vec<SpeedRow>,
    /// The half car's wheelbase, m.
    pub wheelbase_m: f64,
    /// Frequencies of the PSD figure, Hz.
    pub frequency_hz: Vec<f64>,
    /// Seat-surface acceleration PSD of the quarter car and of the half car, (m/s²)²/Hz.
    pub seat_psd: [Vec<f64>; 2],
    /// The half car's body heave acceleration PSD, (m/s²)²/Hz.
    pub heave_psd: Vec<f64>,
    /// The half car's pitch acceleration PSD at the axles' lever `L/2`, (m/s²)²/Hz.
    pub pitch_psd: Vec<f64>,
}

/// Computes the section for the report's `model` (the quarter car) and `half-car-driver`.
pub fn compute(model: &Model) -> Result<VehicleSection> {
    let half = presets::half_car_driver();
    let xs: Vec<f64> = half.contacts().iter().map(|c| c.x_m).collect();
    let wheelbase_m =
        xs.iter().fold(f64::MIN, |a, b| a.max(*b)) - xs.iter().fold(f64::MAX, |a, b| a.min(*b));
    let mut rows = Vec::new();
    for (label, m) in [("quarter-car", model), ("half-car", &half)] {
        for &v in &SPEEDS_KMH {
            let r = spectral::run(
                m,
                &SpectralConfig {
                    speed_kmh: v,
                    ..SpectralConfig::default()
                },
            )?;
            let get = |d: &str| {
                *r.rms_acceleration_m_s2
                    .get(d)
                    .expect("the seed paper's DOFs")
            };
            rows.push(SpeedRow {
                model: label.to_string(),
                speed_kmh: v,
                rms_h_m_s2: get("h"),
                seat: r.seat.unwrap_or(f64::NAN),
                stht: r.stht.unwrap_or(f64::NAN),
                seat_wk_rms_m_s2: r.comfort.as_ref().map_or(f64::NAN, |c| c.value_m_s2),
            });
        }
    }
    let request = SpectralConfig {
        speed_kmh: PSD_SPEED_KMH,
        band: ride_freq::Band::Hz {
            f1_hz: PSD_BAND_HZ.0,
            f2_hz: PSD_BAND_HZ.1,
        },
        ..SpectralConfig::default()
    }
    .request()?;
    let curve = |m: &Model, dofs: &[&str]| -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let mut c = PsdCurve::new(m, &request, PSD_POINTS)?;
        let idx: Vec<usize> = dofs
            .iter()
            .map(|d| m.dof_index(d).expect("known DOF"))
            .collect();
        let (mut f, mut out) = (Vec::new(), vec![Vec::new(); dofs.len()]);
        for i in 0..c.len() {
            let (fi, _, psd) = c.row(i)?;
            f.push(fi);
            for (o, &d) in out.iter_mut().zip(&idx) {
                o.push(psd[d]);
            }
        }
        Ok((f, out))
    };
    let (frequency_hz, q) = curve(model, &["st"])?;
    let (_, h) = curve(&half, &["st", "car.z", "car.pitch"])?;
    let lever2 = (0.5 * wheelbase_m).powi(2);
    Ok(VehicleSection {
        names: [model.name().to_string(), half.name().to_string()],
        rows,
        wheelbase_m,
        frequency_hz,
        seat_psd: [q[0].clone(), h[0].clone()],
        heave_psd: h[1].clone(),
        pitch_psd: h[2].iter().map(|p| p * lever2).collect(),
    })
}

/// The section's files: the CSV and the two figures.
pub fn files(s: &VehicleSection) -> Vec<(String, String)> {
    vec![
        ("vehicle/quarter_vs_half.csv".into(), csv(s)),
        ("plots/vehicle_speed.svg".into(), speed_svg(s)),
        ("plots/vehicle_wheelbase_psd.svg".into(), psd_svg(s)),
    ]
}

/// `model,speed_kmh,rms_h_m_s2,seat,stht,seat_wk_rms_m_s2`.
fn csv(s: &VehicleSection) -> String {
    let mut csv = CsvWriter::string();
    let put = |w: std::io::Result<()>| w.expect("writing CSV into memory");
    put(csv.text_row([
        "model",
        "speed_kmh",
        "rms_h_m_s2",
        "seat",
        "stht",
        "seat_wk_rms_m_s2",
    ]));
    for r in &s.rows {
        put(csv.text(&r.model));
        put(csv.number_row(&[
            r.speed_kmh,
            r.rms_h_m_s2,
            r.seat,
            r.stht,
            r.seat_wk_rms_m_s2,
        ]));
    }
    csv.finish_string()
}

fn series(s: &VehicleSection, model: &str, f: fn(&SpeedRow) -> f64) -> Vec<f64> {
    s.rows.iter().filter(|r| r.model == model).map(f).collect()
}

fn speed_svg(s: &VehicleSection) -> String {
    // Four panels stacked on one speed axis; the first names the two models for all of them (the
    // same colours below), so that no legend repeats.
    let panel = |y: &str, f: fn(&SpeedRow) -> f64, named: bool| {
        let label = |name: &'static str| if named { name } else { "" };
        Panel::new(
            "",
            Axis::new("speed [km/h]", false),
            Axis::new(y, false).span_at_least(0.1),
            vec![
                Series::line(
                    label("quarter car (paper-8dof)"),
                    &SPEEDS_KMH,
                    &series(s, "quarter-car", f),
                ),
                Series::line(
                    label("half car (half-car-driver)"),
                    &SPEEDS_KMH,
                    &series(s, "half-car", f),
                ),
            ],
        )
    };
    Figure::grid(
        "Quarter-car vs half-car driver at the same seat, class E, 0.5–80 Hz",
        vec![
            panel("head RMS [m/s²]", |r| r.rms_h_m_s2, true),
            panel("seat Wk RMS [m/s²]", |r| r.seat_wk_rms_m_s2, false),
            panel("SEAT [-]", |r| r.seat, false),
            panel("STHT [-]", |r| r.stht, false),
        ],
        1,
        210.0,
    )
    .to_svg()
}

/// The wheelbase filter's nulls in the band: heave at `(2k+1)·v/(2L)`, pitch at `k·v/L`.
pub fn nulls_hz(wheelbase_m: f64, speed_kmh: f64) -> (Vec<f64>, Vec<f64>) {
    let f0 = speed_kmh / 3.6 / wheelbase_m;
    let inside = |f: &f64| *f > PSD_BAND_HZ.0 && *f < PSD_BAND_HZ.1;
    let heave = (0..)
        .map(|k| (2 * k + 1) as f64 * 0.5 * f0)
        .take_while(|f| *f < PSD_BAND_HZ.1)
        .filter(inside)
        .collect();
    let pitch = (1..)
        .map(|k| k as f64 * f0)
        .take_while(|f| *f < PSD_BAND_HZ.1)
        .filter(inside)
        .collect();
    (heave, pitch)
}

fn psd_svg(s: &VehicleSection) -> String {
    let f = &s.frequency_hz;
    let x = || Axis::new("frequency [Hz]", true);
    let y =
        || Axis::new("acceleration PSD [(m/s²)²/Hz]", true).decades(super::figures::PSD_DECADES);
    let seat = Panel::new(
        "seat surface st",
        x(),
        y(),
        vec![
            Series::line(&format!("quarter car ({})", s.names[0]), f, &s.seat_psd[0]),
            Series::line(
                "half car, seat 0.3 m behind the centre of mass",
                f,
                &s.seat_psd[1],
            ),
        ],
    );
    let (heave_nulls, pitch_nulls) = nulls_hz(s.wheelbase_m, PSD_SPEED_KMH);
    let mut heave = Panel::new(
        "half car body: heave car.z, and pitch at the axles (L/2 · car.pitch)",
        x(),
        y(),
        vec![
            Series::line("heave car.z", f, &s.heave_psd),
            Series::dashed("pitch × L/2", f, &s.pitch_psd),
        ],
    );
    for (k, n) in heave_nulls.iter().enumerate() {
        heave = heave.vmark(&format!("{}v/2L {:.2} Hz", 2 * k + 1, n), *n);
    }
    let mut pitch = Panel::new(
        "the same, with the pitch nulls k·v/L",
        x(),
        y(),
        vec![
            Series::line("heave car.z", f, &s.heave_psd),
            Series::dashed("pitch × L/2", f, &s.pitch_psd),
        ],
    );
    for (k, n) in pitch_nulls.iter().enumerate() {
        pitch = pitch.vmark(&format!("{}v/L {:.2} Hz", k + 1, n), *n);
    }
    Figure::stacked(
        &format!(
            "The wheelbase filter at {PSD_SPEED_KMH} km/h, class E (L = {} m): heave nulls at (2k+1)v/2L, pitch nulls at kv/L",
            crate::number::significant(s.wheelbase_m, 6)
        ),
        vec![seat, heave, pitch],
        300.0,
    )
    .to_svg()
}

/// The section of `report.md`.
pub fn markdown(md: &mut String, s: &VehicleSection) {
    let _ = writeln!(
        md,
        "### Quarter-car driver vs half-car driver at the same seat\n"
    );
    let _ = writeln!(md, "The paper's driver sits on a quarter car: the seat follows the body's heave alone. In a car the seat is ahead of or behind the centre of mass, so the body's pitch adds to the motion under it, and the rear wheels meet the road L/v after the front ones. `{}` puts the same seat and driver on a half car whose axles are each the paper's quarter car (270 kg of body and 27 kg of wheel per axle, wheelbase L = {} m, the seat 0.3 m behind the centre of mass, pitch inertia m·a·b); on the class E road over 0.5–80 Hz (one row is `ride spectral --preset {} --speed-kmh V`; the quarter car's `ride spectral --speed-kmh V`; `vehicle/quarter_vs_half.csv`):\n", s.names[1], fmt(s.wheelbase_m), s.names[1]);
    let _ = writeln!(md, "| speed [km/h] | head RMS [m/s²] quarter / half | seat Wk RMS [m/s²] quarter / half | SEAT quarter / half | STHT quarter / half |\n|---|---|---|---|---|");
    let n = SPEEDS_KMH.len();
    for i in 0..n {
        let (q, h) = (&s.rows[i], &s.rows[n + i]);
        let _ = writeln!(
            md,
            "| {} | {} / {} | {} / {} | {} / {} | {} / {} |",
            fmt(q.speed_kmh),
            fmt(q.rms_h_m_s2),
            fmt(h.rms_h_m_s2),
            fmt(q.seat_wk_rms_m_s2),
            fmt(h.seat_wk_rms_m_s2),
            fmt(q.seat),
            fmt(h.seat),
            fmt(q.stht),
            fmt(h.stht)
        );
    }
    let ratio: Vec<f64> = (0..n)
        .map(|i| s.rows[n + i].rms_h_m_s2 / s.rows[i].rms_h_m_s2)
        .collect();
    let (lo, hi) = ratio
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), r| (a.min(*r), b.max(*r)));
    let at = |r: f64| SPEEDS_KMH[ratio.iter().position(|x| *x == r).expect("in the list")];
    let _ = writeln!(md, "\nThe half car's head RMS is {:.1} % (at {:.0} km/h) to {:.1} % (at {:.0} km/h) of the quarter car's. The rear axle's delayed input is the difference: at a frequency where the wheelbase holds an odd number of half wavelengths, f = (2k+1)·v/(2L), the two axles move in opposition and the body does not heave; where it holds whole wavelengths, f = k·v/L, the body does not pitch. The figure below shows these nulls at {PSD_SPEED_KMH:.0} km/h; the seat behind the centre of mass sees the heave's nulls filled in by the pitch.\n", 100.0 * lo, at(lo), 100.0 * hi, at(hi));
    let _ = writeln!(
        md,
        "![quarter vs half car against speed](plots/vehicle_speed.svg)\n"
    );
    let _ = writeln!(
        md,
        "![the wheelbase filter](plots/vehicle_wheelbase_psd.svg)\n"
    );
}
