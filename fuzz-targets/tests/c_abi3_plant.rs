//! The committed inputs of the `c_abi3_plant` fuzz target, replayed against the FMI 3.0 C ABI of the
//! plant as linked into this test binary.

#[test]
fn c_abi3_plant() {
    let md = fmu_plant::model_description_fmi3();
    let fmi2_state = fuzz_targets::c_abi3::fmi2_state(
        fmi2::api!(fmu_plant),
        &fmu_plant::model_description().guid,
    );
    let n = fuzz_targets::replay::replay("c_abi3_plant", |data| {
        fuzz_targets::c_abi3(fmi3::api3!(fmu_plant), &md, &fmi2_state, data)
    });
    println!("c_abi3_plant: {n} inputs");
}
