//! The bodies of the fuzz targets. Each is a thin entry into the real code path — the reader, decoder,
//! unpacker, protocol engine or C ABI the project uses on untrusted input — and asserts the rule that
//! path promises (a named error, a status, an invariant of the state machine), so that a violated rule
//! is a crash the fuzzer reports. The cargo-fuzz crate (`fuzz/`, nightly features, not a workspace
//! member) calls them from libFuzzer; `tests/replay.rs` replays every committed corpus and regression
//! input through the same functions on stable, as a plain `cargo test`.

pub mod archive;
pub mod bytes;
pub mod c_abi;
pub mod c_abi3;
pub mod dcp_engine;
pub mod decoders;
pub mod hilp_endpoints;
pub mod replay;
pub mod ros2;
pub mod scenario;
pub mod ssp_files;

pub use archive::{fmu_archive, ssp_archive};
pub use c_abi::c_abi;
pub use c_abi3::c_abi3;
pub use dcp_engine::dcp_slave_engine;
pub use decoders::{dcp_pdu, dcp_slave_description, hilp_packet, model_description};
pub use hilp_endpoints::{hilp_serve, hilp_unit};
pub use ros2::{ros2_bridge, ros2_sample, ros2_unit};
pub use scenario::{campaign_file, scenario_file, Models};
pub use ssp_files::{ssd, ssm, ssp_import, ssv};

/// The model descriptions of the project's two FMUs, by FMU file name, made once (for the targets
/// that resolve scenarios). A macro, so that the caller links the FMU crates and this crate does not.
#[macro_export]
macro_rules! auv_models {
    () => {{
        static MODELS: std::sync::OnceLock<Vec<(&'static str, $crate::ModelDescription)>> =
            std::sync::OnceLock::new();
        MODELS
            .get_or_init(|| {
                vec![
                    ("AuvPlant.fmu", fmu_plant::model_description()),
                    ("AuvController.fmu", fmu_controller::model_description()),
                ]
            })
            .as_slice()
    }};
}

/// The FMI 3.0 model description type (for the FMI 3.0 C-ABI targets).
pub use model_description::fmi3::ModelDescription as Fmi3ModelDescription;
pub use model_description::ModelDescription;

/// The model descriptions of the two FMUs read from `dir/AuvPlant.xml` and `dir/AuvController.xml`
/// (the seeds example writes them): for the fuzz binaries, which cannot link both FMU crates (their
/// `fmi2*` symbols clash under the fuzzer's instrumentation).
pub fn models_from(dir: &std::path::Path) -> Vec<(&'static str, ModelDescription)> {
    [
        ("AuvPlant.fmu", "AuvPlant.xml"),
        ("AuvController.fmu", "AuvController.xml"),
    ]
    .into_iter()
    .map(|(fmu, xml)| {
        let path = dir.join(xml);
        let bytes = std::fs::read(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run `cargo run -p fuzz-targets --example seeds` first)",
                path.display()
            )
        });
        (fmu, ModelDescription::from_xml_bytes(&bytes).unwrap())
    })
    .collect()
}

/// The folder with the packaged AuvPlant.fmu and AuvController.fmu: `FUZZ_FMU_DIR`, else `target/fmu`
/// of the workspace (which `cargo run --release -p packaging` writes).
pub fn fmu_dir() -> std::path::PathBuf {
    std::env::var_os("FUZZ_FMU_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu"))
}

/// The packaged AuvController, loaded once per thread by the master's FFI layer (for `hilp_serve`).
pub fn served_fmu() -> &'static cosim::fmu::Fmu {
    thread_local! {
        static FMU: &'static cosim::fmu::Fmu = {
            let path = fmu_dir().join("AuvController.fmu");
            let fmu = cosim::fmu::Fmu::load(&path).unwrap_or_else(|e| {
                panic!("{}: {e} (run `cargo run --release -p packaging` first)", path.display())
            });
            Box::leak(Box::new(fmu))
        };
    }
    FMU.with(|fmu| *fmu)
}
