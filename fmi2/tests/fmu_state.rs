//! FMU-state snapshots and serialization: independent copies, bit-for-bit continuation, restore
//! into a fresh instance, and the importer habits of issue 2.

mod support;
fmi2::export_fmu!(support::integrator::Integrator);

use fmi2::types::*;
use support::integrator::*;
use support::Fmu;

const H: f64 = 0.01;

/// Steps from `t0` with a varying input, returning the angle bits after each step.
fn run(f: &Fmu, t0: f64, n: usize) -> Vec<u64> {
    let mut t = t0;
    (0..n)
        .map(|k| {
            assert_eq!(f.set_real(RATE, (t * 3.0).sin() + 0.1 * k as f64), fmi2OK);
            assert_eq!(f.step(t, H), fmi2OK);
            t += H;
            f.real(ANGLE).to_bits()
        })
        .collect()
}

fn started() -> Fmu {
    let f = Fmu::new("state");
    assert_eq!(f.set_real(GAIN, 1.7), fmi2OK);
    assert_eq!(f.set_real(ANGLE0, 0.3), fmi2OK);
    f.initialize();
    f
}

#[test]
fn snapshot_restore_continues_bit_for_bit() {
    let f = started();
    let warmup = run(&f, 0.0, 50);
    assert_ne!(warmup[49], 0.3f64.to_bits());
    let t = (0..50).fold(0.0, |t: f64, _| t + H); // the master's accumulated time
    let s = f.get_state().unwrap();
    let first = run(&f, t, 100);
    assert_eq!(f.set_state(s), fmi2OK);
    let again = run(&f, t, 100);
    assert_eq!(first, again);
    // The snapshot is an independent copy: still valid after the instance moved on and after use.
    assert_eq!(f.set_state(s), fmi2OK);
    assert_eq!(run(&f, t, 100), first);
    // Overwriting an existing state in place (GetFMUstate with *state != NULL).
    let mut s2 = s;
    // SAFETY: live instance, our own state.
    assert_eq!(unsafe { crate::fmi2GetFMUstate(f.c, &mut s2) }, fmi2OK);
    assert_eq!(s2, s);
}

#[test]
fn serialized_state_restores_into_a_fresh_instance_without_initialization() {
    let a = started();
    run(&a, 0.0, 30);
    let t = (0..30).fold(0.0, |t: f64, _| t + H);
    let s = a.get_state().unwrap();
    let bytes = a.serialize(s).unwrap();
    let expected = run(&a, t, 80);

    // Importer habit: DeSerializeFMUstate + SetFMUstate straight after Instantiate.
    let b = Fmu::new("restored");
    let sb = b.deserialize(&bytes).unwrap();
    assert_eq!(b.set_state(sb), fmi2OK);
    assert_eq!(b.real(GAIN), 1.7);
    assert_eq!(b.get_integer(STEPS), Ok(30));
    assert_eq!(run(&b, t, 80), expected);
    // Serializing again gives the same bytes (portable, deterministic format).
    let sb2 = {
        let b2 = Fmu::new("again");
        let s = b2.deserialize(&bytes).unwrap();
        b2.serialize(s).unwrap()
    };
    assert_eq!(sb2, bytes);
}

#[test]
fn format_is_little_endian_with_header() {
    let f = started();
    let s = f.get_state().unwrap();
    let bytes = f.serialize(s).unwrap();
    assert_eq!(&bytes[..8], b"FMI2RSST");
    assert_eq!(u16::from_le_bytes([bytes[8], bytes[9]]), 1);
    let g = support::guid();
    let n = u16::from_le_bytes([bytes[10], bytes[11]]) as usize;
    assert_eq!(&bytes[12..12 + n], g.to_bytes());
    // Model payload: rate, angle, gain, angle0 as LE f64 after the 34-byte fixed part.
    let payload = &bytes[12 + n + 34..];
    let gain = f64::from_le_bytes(payload[16..24].try_into().unwrap());
    assert_eq!(gain, 1.7);
}

#[test]
fn a_master_that_never_frees_its_states() {
    // Many states, never freed: FreeInstance releases them (run under a leak checker to see it;
    // here: no crash, and each state is usable until then).
    let f = started();
    let mut states = Vec::new();
    for k in 0..1000 {
        assert_eq!(f.step(k as f64 * H, H), fmi2OK);
        states.push(f.get_state().unwrap());
    }
    assert_eq!(f.set_state(states[10]), fmi2OK);
    assert_eq!(f.get_integer(STEPS), Ok(11));
    f.free();
}

#[test]
fn importer_habits() {
    // resourceLocation NULL and file:////; visible/loggingOn either way.
    for (resource, visible, logging) in [
        (std::ptr::null(), 0, 0),
        (c"file:////tmp/x/resources".as_ptr(), 1, 1),
        (c"file:/tmp/x".as_ptr(), 1, 0),
        (c"http://example.org/".as_ptr(), 0, 1),
    ] {
        let log = support::Log::default();
        let cb = support::callbacks(&log);
        let g = support::guid();
        // SAFETY: valid strings and callbacks; freed below.
        unsafe {
            let c = crate::fmi2Instantiate(
                c"habits".as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                resource,
                &cb,
                visible,
                logging,
            );
            assert!(!c.is_null());
            // Inputs set before SetupExperiment; SetupExperiment with a tolerance and no stop time.
            assert_eq!(crate::fmi2SetReal(c, &RATE, 1, &2.0), fmi2OK);
            assert_eq!(
                crate::fmi2SetupExperiment(c, 1, 1e-6, 0.0, 0, 123.0),
                fmi2OK
            );
            assert_eq!(crate::fmi2EnterInitializationMode(c), fmi2OK);
            // GetReal during initialization mode, one variable per call.
            let mut v = f64::NAN;
            assert_eq!(crate::fmi2GetReal(c, &ANGLE, 1, &mut v), fmi2OK);
            assert_eq!(v, 0.0);
            assert_eq!(crate::fmi2GetReal(c, &RATE_OUT, 1, &mut v), fmi2OK);
            assert_eq!(v, 2.0);
            assert_eq!(crate::fmi2ExitInitializationMode(c), fmi2OK);
            // No stop time defined: stepping far is fine.
            assert_eq!(crate::fmi2DoStep(c, 0.0, 500.0, 1), fmi2OK);
            assert_eq!(crate::fmi2GetReal(c, &ANGLE, 1, &mut v), fmi2OK);
            assert_eq!(v, 1000.0);
            crate::fmi2FreeInstance(c);
        }
    }
}
