//! Fuzzes the TOML model-file parser (`ride_model::file::from_toml_str`).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        ride_fuzz::checks::model_file(text);
    }
});
