//! `ModalForm::poles_of` (the stability check's poles, without the deflation plans) against the
//! poles of the whole modal form: bit for bit, errors included.
use ride_freq::ModalForm;
use ride_model::presets;

#[test]
fn poles_of_are_the_modal_forms_poles_bit_for_bit() {
    let mut models: Vec<_> = presets::NAMES
        .iter()
        .map(|n| presets::by_name(n).unwrap())
        .collect();
    let mut undamped = presets::quarter_car();
    undamped.set("c_s", 0.0).unwrap();
    models.push(undamped);
    let mut stiff = presets::paper_8dof();
    stiff.set("k_h", 1e11).unwrap();
    models.push(stiff);
    for m in &models {
        let bits = |p: &[num_complex::Complex64]| -> Vec<(u64, u64)> {
            p.iter().map(|c| (c.re.to_bits(), c.im.to_bits())).collect()
        };
        match (ModalForm::poles_of(m), ModalForm::new(m)) {
            (Ok(p), Ok(f)) => assert_eq!(bits(&p), bits(f.poles()), "{}", m.name()),
            (a, b) => assert_eq!(a.err(), b.err(), "{}", m.name()),
        }
    }
}
