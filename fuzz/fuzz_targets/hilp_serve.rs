#![no_main]
// The packaged AuvController.fmu, dlopened (FUZZ_FMU_DIR, default ../target/fmu).
libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_targets::hilp_serve(data, fuzz_targets::served_fmu()));
