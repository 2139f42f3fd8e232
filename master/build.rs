//! Compiles the variadic FMI logger shim (src/fmu/logger.c): stable Rust cannot define C variadics.
fn main() {
    println!("cargo:rerun-if-changed=src/fmu/logger.c");
    cc::Build::new()
        .file("src/fmu/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmu_master_logger");
}
