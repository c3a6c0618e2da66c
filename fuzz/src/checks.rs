//! What must hold for any input text, valid or not, of ride's two parsers. Shared by the
//! cargo-fuzz targets (`fuzz/fuzz_targets/`) and the stable test `tests/parsers.rs`.
//!
//! - The parser returns; it never panics, whatever the bytes.
//! - An error has a one-line, non-empty message; a model-file error's line and column lie inside
//!   the text; a profile error's line is a line of the text and its column is 0, 1 or 2.
//! - A model that parses is valid: masses finite and > 0, coefficients finite and ≥ 0, `M`, `C`,
//!   `K` finite and symmetric, and the state space finite; parsing its parameters back through
//!   `Model::set` succeeds.
//! - A profile that parses has at least 2 points, finite values, strictly increasing distances,
//!   and its linear interpolation stays within the range of its heights.

/// Checks `ride_model::file::from_toml_str` on `text`.
pub fn model_file(text: &str) {
    match ride_model::file::from_toml_str(text) {
        Ok(model) => {
            assert!(model.validate().is_ok());
            for p in model.parameters() {
                assert!(p.value.is_finite());
                assert!(p.kind.check(&p.name, p.value).is_ok());
            }
            let m = model.assemble();
            assert!(m.mass.iter().all(|v| v.is_finite() && *v > 0.0));
            for mat in [&m.stiffness, &m.damping] {
                assert!(mat.as_slice().iter().all(|v| v.is_finite()));
                assert_eq!(mat.asymmetry(), 0.0);
            }
            let ss = model.state_space();
            assert!(ss.a.as_slice().iter().all(|v| v.is_finite()));
            let mut copy = model.clone();
            for p in model.parameters() {
                assert!(copy.set(&p.name, p.value).is_ok());
            }
            assert_eq!(copy, model);
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.trim().is_empty(), "empty message");
            assert!(!msg.contains('\n'), "a multi-line message: {msg:?}");
            if let ride_model::file::FileError::Syntax { line, column, .. }
            | ride_model::file::FileError::UnknownKey { line, column, .. } = e
            {
                let lines = text.split('\n').count();
                assert!(line <= lines, "line {line} of {lines}");
                assert!(line == 0 || column >= 1);
            }
        }
    }
}

/// Checks `ride_time::Profile::from_csv_str` on `text`.
pub fn profile_csv(text: &str) {
    match ride_time::Profile::from_csv_str(text, "fuzz.csv") {
        Ok(p) => {
            let (d, h) = (p.distance_m(), p.height_m());
            assert!(d.len() >= 2 && d.len() == h.len());
            assert!(d.iter().chain(h).all(|v| v.is_finite()));
            assert!(d.windows(2).all(|w| w[1] > w[0]));
            let lo = h.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = h.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let tol = 1e-12 * lo.abs().max(hi.abs());
            let length = p.length_m();
            for k in 0..=16 {
                let s = if length.is_finite() {
                    length * (k as f64 / 8.0 - 0.5)
                } else {
                    k as f64
                };
                let v = p.at(s);
                assert!(
                    v.is_finite() && v >= lo - tol && v <= hi + tol,
                    "{v} outside [{lo}, {hi}]"
                );
            }
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.starts_with("fuzz.csv"), "{msg:?}");
            assert!(!msg.contains('\n'), "a multi-line message: {msg:?}");
            let lines = text.lines().count();
            assert!(e.line <= lines, "line {} of {lines}", e.line);
            assert!(e.column <= 2);
        }
    }
}
