//! How numbers are written: CSV cells ([`Num`]) and message values ([`show`]).

/// A number as CSV writes it: the shortest decimal that reads back to the same f64, in exponent
/// form outside [1e-5, 1e16) (a decayed `1.2e-200` is 8 characters, not 200).
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v != 0.0 && v.is_finite() && !(1e-5..1e16).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

/// A number as a message shows it: shortest round-trip digits, in exponent form when very large
/// or very small (`1e300`, not three hundred digits).
pub fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-5..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
