//! `cargo bench -p ride-time`: ns per time step for an hour of 200 Hz driving (sizes in
//! `ride_time::bench`).
use ride_iso::WeightingCurve;
use ride_time::bench::{time_road, time_steps, time_weighted_steps, Consumer, DURATION_S, FS_HZ};
use ride_time::Hold;

fn main() {
    let model = ride_model::presets::paper_8dof();
    println!(
        "ride-time step kernel: {} ({} states, 1 input, {} outputs), {DURATION_S} s at {FS_HZ} Hz",
        model.name(),
        2 * model.len(),
        model.len()
    );
    for (hold, consumer) in [
        (Hold::Foh, Consumer::StateOnly),
        (Hold::Foh, Consumer::Minimal),
        (Hold::Foh, Consumer::Metrics),
        (Hold::Zoh, Consumer::Minimal),
        (Hold::Zoh, Consumer::Metrics),
    ] {
        let t = time_steps(&model, FS_HZ, DURATION_S, hold, consumer, 11)
            .expect("paper model discretises");
        println!(
            "{} {consumer:?}: {} steps, best {:.2} ms ({:.2} ns/step), median {:.2} ms ({:.2} ns/step); discretise {:.1} µs",
            hold.name(),
            t.steps,
            t.best_s * 1e3,
            t.best_ns_per_step,
            t.median_s * 1e3,
            t.median_ns_per_step,
            t.discretise_us
        );
    }
    let r = time_road(FS_HZ, DURATION_S, 11).expect("class E road synthesises");
    println!(
        "road synthesis (class E, 80 km/h, {} samples): first {:.2} ms, best {:.2} ms, median {:.2} ms",
        r.samples,
        r.first_s * 1e3,
        r.best_s * 1e3,
        r.median_s * 1e3
    );
    // ISO 2631-1 weighting: the model at K·fs, one Wk filter per DOF, both metrics.
    for (k, curve) in [
        (1, None),
        (1, Some(WeightingCurve::Wk)),
        (4, None),
        (4, Some(WeightingCurve::Wk)),
    ] {
        let t = time_weighted_steps(&model, FS_HZ, DURATION_S, k, curve, 11)
            .expect("paper model discretises");
        println!(
            "weighted K {k} {}: {} steps, best {:.2} ms ({:.2} ns/step), median {:.2} ms; discretise {:.1} µs",
            curve.map_or("none", |c| c.name()),
            t.steps,
            t.best_s * 1e3,
            t.best_ns_per_step,
            t.median_s * 1e3,
            t.discretise_us
        );
    }
}
