//! The committed inputs of the `c_abi_plant` fuzz target, replayed against AuvPlant's C ABI as
//! linked into this test binary.

#[test]
fn c_abi_plant() {
    let md = fmu_plant::model_description();
    let n = fuzz_targets::replay::replay("c_abi_plant", |data| {
        fuzz_targets::c_abi(fmi2::api!(fmu_plant), &md, data)
    });
    println!("c_abi_plant: {n} inputs");
}
