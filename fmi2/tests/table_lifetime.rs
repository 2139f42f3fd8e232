//! The variable table lives as long as an instance needs it: built by the first fmi2Instantiate, freed by
//! the fmi2FreeInstance of the last one, so nothing is left behind when an importer unloads the binary
//! (valgrind's "definitely lost" after dlclose, issue 15). One test in its own binary: the table is
//! per-binary, and tests of one binary run in parallel.

mod support;
fmi2::export_fmu!(support::integrator::Integrator);

use fmi2::types::*;
use support::Fmu;

#[test]
fn the_last_free_instance_frees_the_table_and_the_next_instantiate_builds_it_again() {
    assert!(!__FMI2_TABLE.is_built(), "no instance yet");
    let guid = model_description().guid;
    assert!(
        !__FMI2_TABLE.is_built(),
        "model_description() keeps nothing"
    );
    let a = Fmu::new("a");
    let b = Fmu::new("b");
    assert!(__FMI2_TABLE.is_built());
    a.free();
    assert!(__FMI2_TABLE.is_built(), "b still uses it");
    a_failed_instantiate_keeps_nothing_extra(&guid);
    assert!(__FMI2_TABLE.is_built(), "b still uses it");
    b.initialize();
    assert_eq!(b.step(0.0, 0.1), fmi2OK);
    b.free();
    assert!(!__FMI2_TABLE.is_built(), "freed with the last instance");
    a_failed_instantiate_keeps_nothing_extra(&guid);
    assert!(
        !__FMI2_TABLE.is_built(),
        "a failed fmi2Instantiate builds it and frees it again"
    );
    let c = Fmu::new("c");
    c.initialize();
    assert_eq!(c.step(0.0, 0.1), fmi2OK);
    assert_eq!(model_description().guid, guid, "the same table again");
    c.free();
    assert!(!__FMI2_TABLE.is_built());
}

/// fmi2Instantiate with a wrong GUID returns NULL.
fn a_failed_instantiate_keeps_nothing_extra(guid: &str) {
    let log = support::Log::default();
    let callbacks = support::callbacks(&log);
    let wrong = std::ffi::CString::new(format!("{guid}x")).unwrap();
    // SAFETY: valid strings and callbacks that outlive the call.
    let c = unsafe {
        fmi2Instantiate(
            c"bad".as_ptr(),
            fmi2CoSimulation,
            wrong.as_ptr(),
            std::ptr::null(),
            &callbacks,
            fmi2False,
            fmi2True,
        )
    };
    assert!(c.is_null());
    assert_eq!(log.take().len(), 1, "the GUID error is logged");
}
