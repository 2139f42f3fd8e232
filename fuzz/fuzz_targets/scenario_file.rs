#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_targets::scenario_file(data, fuzz_targets::auv_models!()));
