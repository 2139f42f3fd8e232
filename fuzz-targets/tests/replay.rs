//! Every committed corpus and regression input of the fuzz targets, replayed through the same bodies
//! the fuzzer runs (on stable, as a plain test). The C-ABI targets are in `c_abi_*.rs` (one FMU per
//! test binary: both export the same `fmi2*` symbols).

use fuzz_targets::replay::replay;

macro_rules! replay_test {
    ($name:ident) => {
        #[test]
        fn $name() {
            let n = replay(stringify!($name), fuzz_targets::$name);
            println!("{}: {n} inputs", stringify!($name));
        }
    };
    ($name:ident, models) => {
        #[test]
        fn $name() {
            let models = fuzz_targets::auv_models!();
            let n = replay(stringify!($name), |data| fuzz_targets::$name(data, models));
            println!("{}: {n} inputs", stringify!($name));
        }
    };
}

replay_test!(model_description);
replay_test!(fmu_archive);
replay_test!(ssp_archive);
replay_test!(ssd);
replay_test!(ssv);
replay_test!(ssm);
replay_test!(ssp_import, models);
replay_test!(dcp_pdu);
replay_test!(dcp_slave_engine);
replay_test!(dcp_slave_description);
replay_test!(hilp_packet);
replay_test!(scenario_file, models);
replay_test!(campaign_file);
replay_test!(hilp_unit);
replay_test!(ros2_bridge);
replay_test!(ros2_unit);
replay_test!(ros2_sample);

/// Serves the packaged AuvController (`cargo run --release -p packaging`, or `FUZZ_FMU_DIR`).
#[test]
fn hilp_serve() {
    let fmu = fuzz_targets::served_fmu();
    let n = replay("hilp_serve", |data| fuzz_targets::hilp_serve(data, fmu));
    println!("hilp_serve: {n} inputs");
}
