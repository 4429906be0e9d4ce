//! Motion-record CSV reader on arbitrary bytes: Ok or InputErrors, never a panic;
//! an accepted record evaluates to finite values.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(rec) = ahcsim::env::sea::MotionRecord::from_csv_bytes(data, std::path::Path::new("fuzz.csv")) {
        for i in 0..8 {
            let t = rec.duration_s * i as f64 / 7.0;
            let [z, zd, zdd] = rec.heave.eval(t);
            assert!(z.is_finite() && zd.is_finite() && zdd.is_finite());
        }
    }
});
