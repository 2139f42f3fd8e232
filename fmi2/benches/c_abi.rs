//! Cost of the export layer per call: each fmi2 function through the C ABI (state check, argument
//! checks, O(1) value-reference lookup, panic guard) side by side with the model method it wraps.
//! `cargo bench -p fmi2 --bench c_abi`.

#[path = "../examples/integrator_model/mod.rs"]
mod integrator_model;

use std::ffi::{c_char, c_void};
use std::hint::black_box;
use std::ptr;

use criterion::{criterion_group, criterion_main, Criterion};
use fmi2::types::*;
use fmi2::{Environment, Logger, Model};
use integrator_model::*;

fmi2::export_fmu!(integrator_model::Integrator);

unsafe extern "C" fn quiet(
    _: fmi2ComponentEnvironment,
    _: fmi2String,
    _: fmi2Status,
    _: fmi2String,
    _: fmi2String,
    message: *const c_char,
) {
    // SAFETY: the layer calls its logger with a NUL-terminated message valid for the call.
    let text = unsafe { std::ffi::CStr::from_ptr(message) }.to_string_lossy();
    eprintln!("{text}");
}

fn instance() -> fmi2Component {
    // SAFETY: same register ABI for the six arguments the layer passes (see tests/support).
    let logger = unsafe {
        std::mem::transmute::<
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                *const c_char,
            ),
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(quiet)
    };
    let cb = Box::leak(Box::new(fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut::<c_void>(),
    }));
    let guid = std::ffi::CString::new(model_description().guid).unwrap();
    // SAFETY: valid strings and callbacks (leaked, outlive the instance).
    unsafe {
        let c = fmi2Instantiate(
            c"bench".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        c
    }
}

fn bench(cr: &mut Criterion) {
    let c = instance();
    let mut g = cr.benchmark_group("fmi2 C ABI vs model");
    g.bench_function("fmi2GetReal (1 vr)", |b| {
        let mut v = 0.0;
        // SAFETY: live instance, locals.
        b.iter(|| unsafe { fmi2GetReal(c, black_box(&ANGLE), 1, &mut v) });
    });
    let direct = Integrator::instantiate(&Environment {
        instance_name: "d".into(),
        resource_dir: None,
    })
    .unwrap();
    g.bench_function("Integrator::get_real", |b| {
        b.iter(|| black_box(&direct).get_real(black_box(ANGLE)))
    });
    g.bench_function("fmi2SetReal (1 vr)", |b| {
        // SAFETY: live instance, locals.
        b.iter(|| unsafe { fmi2SetReal(c, black_box(&RATE), 1, &0.5) });
    });
    let mut m = direct.clone();
    g.bench_function("Integrator::set_real", |b| {
        b.iter(|| black_box(&mut m).set_real(black_box(RATE), 0.5))
    });
    let vrs: Vec<u32> = vec![
        RATE, ANGLE, GAIN, ANGLE0, RATE_OUT, RATE, ANGLE, GAIN, ANGLE0, RATE_OUT, RATE, ANGLE,
    ];
    g.bench_function("fmi2GetReal (12 vrs)", |b| {
        let mut out = [0.0; 12];
        // SAFETY: live instance, arrays of 12.
        b.iter(|| unsafe { fmi2GetReal(c, vrs.as_ptr(), 12, out.as_mut_ptr()) });
    });
    // Criterion calls the routine several times; the FMU's time carries over between them.
    let mut t = 0.0;
    g.bench_function("fmi2DoStep", |b| {
        b.iter(|| {
            // SAFETY: live instance.
            let s = unsafe { fmi2DoStep(c, t, 1e-3, 1) };
            t += 1e-3;
            assert_eq!(s, fmi2OK);
        });
    });
    g.bench_function("Integrator::do_step", |b| {
        let mut m = direct.clone();
        let logger = Logger::silent("direct");
        let mut t = 0.0;
        b.iter(|| {
            let r = m.do_step(t, 1e-3, &logger);
            t += 1e-3;
            r
        });
    });
    g.finish();
    // SAFETY: the live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
}

criterion_group!(benches, bench);
criterion_main!(benches);
