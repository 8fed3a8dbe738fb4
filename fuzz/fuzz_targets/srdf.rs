#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| armkit_fuzz::srdf(data));
