//! The committed inputs of the `c_abi_controller` fuzz target, replayed against AuvController's C ABI as
//! linked into this test binary.

#[test]
fn c_abi_controller() {
    let md = fmu_controller::model_description();
    let n = fuzz_targets::replay::replay("c_abi_controller", |data| {
        fuzz_targets::c_abi(fmi2::api!(fmu_controller), &md, data)
    });
    println!("c_abi_controller: {n} inputs");
}
