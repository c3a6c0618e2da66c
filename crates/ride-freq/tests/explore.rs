use ride_freq::*;
use ride_iso::*;
#[test]
fn explore() {
    let m = ride_model::presets::paper_8dof();
    let grid = FrequencyGrid::log(0.1, 100.0, 2001);
    let d = FrequencyResponse::compute(&m, &grid, Method::Direct).unwrap();
    let mo = FrequencyResponse::compute(&m, &grid, Method::Modal).unwrap();
    for dof in 0..8 {
        let mut worst: f64 = 0.0;
        let mut at = 0.0;
        for i in 0..grid.0.len() {
            let r = (d.at(i, dof) - mo.at(i, dof)).norm() / d.at(i, dof).norm();
            if r > worst {
                worst = r;
                at = grid.0[i];
            }
        }
        println!(
            "dof {dof}: worst rel {worst:e} at {at} Hz; |H(100)|={:e}",
            d.at(2000, dof).norm()
        );
    }
    let modal = ModalForm::new(&m).unwrap();
    let modes = modal.modes(&m).unwrap();
    for md in &modes.oscillatory {
        println!(
            "mode {:.4} Hz zeta {:.4}",
            md.frequency_hz, md.damping_ratio
        );
    }
    println!("real {:?}", modes.real_poles_per_s);
    println!("undamped {:?}", modes.undamped_hz);
    let road = RoadPsd::from_class(RoadClass::E, 2.0)
        .unwrap()
        .at_speed(80.0 / 3.6)
        .unwrap();
    let names = m.dof_names();
    for band in [
        Band::Hz {
            f1_hz: 0.5,
            f2_hz: 80.0,
        },
        Band::Full,
    ] {
        let ex = exact::mean_square_white_velocity(&modal, &road, band, &names).unwrap();
        let mut plan = SpectralPlan::new(&m).unwrap();
        let t = std::time::Instant::now();
        let q = plan
            .evaluate(
                &road,
                &SpectralOptions {
                    band,
                    ..Default::default()
                },
            )
            .unwrap();
        println!("took {:?}", t.elapsed());
        let q2 = if band == Band::Full {
            let r = RoadPsd::from_class(RoadClass::E, 2.0000001)
                .unwrap()
                .at_speed(80.0 / 3.6)
                .unwrap();
            Some(
                plan.evaluate(
                    &r,
                    &SpectralOptions {
                        band,
                        ..Default::default()
                    },
                )
                .unwrap(),
            )
        } else {
            None
        };
        for dof in 0..8 {
            println!(
                "{band:?} dof {dof}: exact {:.12e} quad {:.12e} rel {:e} est {:e} evals {} {:?}",
                ex[dof].sqrt(),
                q.rms_m_s2[dof],
                (q.rms_m_s2[dof] - ex[dof].sqrt()) / ex[dof].sqrt(),
                q.rms_rel_error[dof],
                q.evaluations,
                q2.as_ref()
                    .map(|q| (q.rms_m_s2[dof] - ex[dof].sqrt()) / ex[dof].sqrt())
            );
        }
    }
}
