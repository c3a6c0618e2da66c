//! Fuzzes the measured-profile CSV parser (`ride_time::Profile::from_csv_str`).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        ride_fuzz::checks::profile_csv(text);
    }
});
