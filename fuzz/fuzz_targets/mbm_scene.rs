#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| armkit_fuzz::mbm_scene(data));
