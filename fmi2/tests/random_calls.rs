//! Randomised calls through the C ABI: thousands of sequences of valid and invalid calls (NULL
//! instance and arrays, unknown and wrong-type value references, out-of-range values, bad step
//! sizes and communication points, foreign and freed FMU states, bad status kinds and log
//! categories). Every call's status is compared with an oracle: an independent re-statement of the
//! standard's state table (`support::standard_table`) and of the test model's dynamics; values
//! read back are compared with the oracle's too. Seeded, so a failure is reproducible.

mod support;
fmi2::export_fmu!(support::integrator::Integrator);

use std::collections::HashMap;
use std::ffi::CString;
use std::ptr;

use fmi2::types::*;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use support::integrator::*;
use support::Fmu;

const SEQUENCES: usize = 4000;
const CALLS_PER_SEQUENCE: usize = 40;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ph {
    Instantiated,
    Init,
    Complete,
    Failed,
    Terminated,
    Error,
    Fatal,
}

impl Ph {
    fn column(self) -> usize {
        self as usize
    }
}

/// The oracle: what the FMU should be.
#[derive(Debug, Clone, PartialEq)]
struct Oracle {
    phase: Ph,
    time: f64,
    stop: Option<f64>,
    last_ok: f64,
    m: Integrator,
}

impl Oracle {
    fn new() -> Self {
        Oracle {
            phase: Ph::Instantiated,
            time: 0.0,
            stop: None,
            last_ok: 0.0,
            m: Integrator::default(),
        }
    }
}

/// Per variable: (vr, base type letter, causality kind) of the test model, restated here.
/// Kinds: 'i' input, 'o' output, 'f' fixed parameter, 't' tunable parameter.
const VARS: [(u32, char, char); 10] = [
    (RATE, 'R', 'i'),
    (ANGLE, 'R', 'o'),
    (GAIN, 'R', 'f'),
    (ANGLE0, 'R', 'f'),
    (RATE_OUT, 'R', 'o'),
    (FAULT, 'I', 't'),
    (FROZEN, 'B', 't'),
    (LABEL, 'S', 't'),
    (DIRECTION, 'I', 'f'),
    (STEPS, 'I', 'o'),
];

fn var(vr: u32) -> Option<(char, char)> {
    VARS.iter().find(|v| v.0 == vr).map(|v| (v.1, v.2))
}

fn settable(kind: char, phase: Ph) -> bool {
    match (kind, phase) {
        ('o', _) => false,
        ('i', Ph::Instantiated | Ph::Init | Ph::Complete) => true,
        ('f', Ph::Instantiated | Ph::Init) => true,
        ('t', Ph::Instantiated | Ph::Init | Ph::Complete) => true,
        _ => false,
    }
}

fn sign(m: &Integrator) -> f64 {
    if m.direction == 2 {
        -1.0
    } else {
        1.0
    }
}

fn real_of(m: &Integrator, vr: u32) -> f64 {
    match vr {
        RATE => m.rate,
        ANGLE => m.angle,
        GAIN => m.gain,
        ANGLE0 => m.angle0,
        _ => sign(m) * m.gain * m.rate,
    }
}

struct Run {
    rng: StdRng,
    table: Vec<(&'static str, [bool; 7])>,
    allowed: HashMap<&'static str, [bool; 7]>,
    calls: usize,
    /// Calls made in each state, and successful steps (to show the sequences reach everywhere).
    visited: [usize; 7],
    good_steps: usize,
}

impl Run {
    fn allowed(&self, f: &str, o: &Oracle) -> bool {
        self.allowed[f][o.phase.column()]
    }

    fn pick_vr(&mut self) -> u32 {
        match self.rng.random_range(0..10) {
            0 => self.rng.random_range(10..40),
            1 => u32::MAX,
            _ => VARS[self.rng.random_range(0..VARS.len())].0,
        }
    }

    fn pick_vrs(&mut self) -> Vec<u32> {
        let n = self.rng.random_range(0..4);
        (0..n).map(|_| self.pick_vr()).collect()
    }

    /// One random call on `f`; asserts its status against the oracle and updates the oracle.
    fn one_call(
        &mut self,
        f: &Fmu,
        o: &mut Oracle,
        states: &mut Vec<(fmi2FMUstate, Oracle)>,
        freed: &mut Vec<fmi2FMUstate>,
    ) {
        self.calls += 1;
        self.visited[o.phase.column()] += 1;
        // Half of the calls push the state machine forward (as a master would), the rest are
        // drawn uniformly from every kind of call, valid or not.
        let op = if self.rng.random_bool(0.5) {
            match o.phase {
                Ph::Instantiated => self.rng.random_range(0..2),
                Ph::Init => 2,
                Ph::Complete => [5, 6, 7, 12][self.rng.random_range(0..4)],
                _ => self.rng.random_range(0..22),
            }
        } else {
            self.rng.random_range(0..22)
        };
        let c = f.c;
        let null_arrays = self.rng.random_bool(0.05);
        // SAFETY: `c` is live; every pointer is a local valid for the call, or NULL on purpose.
        unsafe {
            match op {
                0 => {
                    let start = [0.0, 1.5, f64::NAN][self.rng.random_range(0..3)];
                    let stop_defined = self.rng.random_bool(0.3);
                    let stop = start + [0.5, 100.0, -1.0][self.rng.random_range(0..3)];
                    let s =
                        crate::fmi2SetupExperiment(c, 1, 1e-6, start, stop_defined as i32, stop);
                    let ok = self.allowed("fmi2SetupExperiment", o)
                        && start.is_finite()
                        && !(stop_defined && stop < start);
                    assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                    if ok {
                        o.time = start;
                        o.last_ok = start;
                        o.stop = stop_defined.then_some(stop);
                    }
                }
                1 => {
                    let s = crate::fmi2EnterInitializationMode(c);
                    let ok = self.allowed("fmi2EnterInitializationMode", o);
                    assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                    if ok {
                        o.phase = Ph::Init;
                    }
                }
                2 => {
                    let s = crate::fmi2ExitInitializationMode(c);
                    let ok = self.allowed("fmi2ExitInitializationMode", o);
                    assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                    if ok {
                        o.phase = Ph::Complete;
                    }
                }
                3 => {
                    let s = crate::fmi2Terminate(c);
                    let ok = self.allowed("fmi2Terminate", o);
                    assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                    if ok {
                        o.phase = Ph::Terminated;
                    }
                }
                4 if self.rng.random_bool(0.3) => {
                    let s = crate::fmi2Reset(c);
                    if !self.allowed("fmi2Reset", o) {
                        assert_eq!(s, fmi2Error);
                    } else if o.m.fault == 4 {
                        assert_eq!(s, fmi2Fatal);
                        o.phase = Ph::Fatal;
                    } else {
                        assert_eq!(s, fmi2OK);
                        *o = Oracle::new();
                    }
                }
                5..=8 => {
                    let good_t = self.rng.random_bool(0.85);
                    let t = if good_t {
                        o.time
                    } else {
                        o.time + [0.5, -0.01, f64::NAN][self.rng.random_range(0..3)]
                    };
                    let h = [0.01, 0.1, 0.25, 0.0, -0.1, f64::NAN][self.rng.random_range(0..6)];
                    let s = crate::fmi2DoStep(c, t, h, 0);
                    let legal =
                        self.allowed("fmi2DoStep", o) && h > 0.0 && h.is_finite() && t.is_finite();
                    let on_time = (t - o.time).abs() <= 1e-9 * o.time.abs().max(1.0);
                    let before_stop = o
                        .stop
                        .is_none_or(|stop| t + h <= stop + 1e-9 * stop.abs().max(1.0));
                    let expected = if !(legal && on_time && before_stop) {
                        fmi2Error
                    } else {
                        match o.m.fault {
                            1 => {
                                o.phase = Ph::Failed;
                                o.last_ok = t;
                                fmi2Discard
                            }
                            2 | 3 => {
                                o.phase = Ph::Error;
                                fmi2Error
                            }
                            _ => {
                                let rate = sign(&o.m) * o.m.gain * o.m.rate;
                                if !o.m.frozen {
                                    o.m.angle += rate * h;
                                }
                                o.m.steps += 1;
                                o.time = t + h;
                                o.last_ok = o.time;
                                self.good_steps += 1;
                                if rate.abs() > RATE_WARNING {
                                    fmi2Warning
                                } else {
                                    fmi2OK
                                }
                            }
                        }
                    };
                    assert_eq!(s, expected, "DoStep(t={t}, h={h}) with {o:?}");
                }
                9 => {
                    let vrs = self.pick_vrs();
                    let mut out = vec![f64::NAN; vrs.len()];
                    let (pv, pout) = if null_arrays {
                        (ptr::null(), ptr::null_mut())
                    } else {
                        (vrs.as_ptr(), out.as_mut_ptr())
                    };
                    let s = crate::fmi2GetReal(c, pv, vrs.len(), pout);
                    let ok = self.allowed("fmi2GetReal", o)
                        && (vrs.is_empty() || !null_arrays)
                        && vrs.iter().all(|v| var(*v).is_some_and(|(t, _)| t == 'R'));
                    assert_eq!(s, if ok { fmi2OK } else { fmi2Error }, "GetReal {vrs:?}");
                    if ok {
                        for (v, x) in vrs.iter().zip(&out) {
                            assert_eq!(x.to_bits(), real_of(&o.m, *v).to_bits(), "vr {v}");
                        }
                    }
                }
                10 | 11 => {
                    let vrs = self.pick_vrs();
                    let vals: Vec<f64> = vrs
                        .iter()
                        .map(|_| {
                            [0.5, -2.0, 150.0, 1e3, f64::NAN, 99.0][self.rng.random_range(0..6)]
                        })
                        .collect();
                    let (pv, pval) = if null_arrays {
                        (ptr::null(), ptr::null())
                    } else {
                        (vrs.as_ptr(), vals.as_ptr())
                    };
                    let s = crate::fmi2SetReal(c, pv, vrs.len(), pval);
                    let ok = self.allowed("fmi2SetReal", o)
                        && (vrs.is_empty() || !null_arrays)
                        && vrs.iter().zip(&vals).all(|(v, x)| match var(*v) {
                            Some(('R', kind)) => {
                                settable(kind, o.phase)
                                    && !x.is_nan()
                                    && (*v != GAIN || (-100.0..=100.0).contains(x))
                            }
                            _ => false,
                        });
                    assert_eq!(
                        s,
                        if ok { fmi2OK } else { fmi2Error },
                        "SetReal {vrs:?} = {vals:?} in {o:?}"
                    );
                    if ok {
                        for (v, x) in vrs.iter().zip(&vals) {
                            match *v {
                                RATE => o.m.rate = *x,
                                GAIN => o.m.gain = *x,
                                _ => {
                                    o.m.angle0 = *x;
                                    o.m.angle = *x;
                                }
                            }
                        }
                    }
                }
                12 => {
                    let (vrs, vals): (Vec<u32>, Vec<i32>) = if self.rng.random_bool(0.6) {
                        (
                            vec![FAULT],
                            vec![[0, 0, 0, 0, 1, 2, 3, 4, 5][self.rng.random_range(0..9)]],
                        )
                    } else {
                        let vrs = self.pick_vrs();
                        let vals = vrs.iter().map(|_| self.rng.random_range(-1..6)).collect();
                        (vrs, vals)
                    };
                    let s = crate::fmi2SetInteger(c, vrs.as_ptr(), vrs.len(), vals.as_ptr());
                    let ok = self.allowed("fmi2SetInteger", o)
                        && vrs.iter().zip(&vals).all(|(v, x)| match var(*v) {
                            Some(('I', kind)) => {
                                settable(kind, o.phase)
                                    && match *v {
                                        FAULT => (0..=4).contains(x),
                                        _ => (1..=2).contains(x),
                                    }
                            }
                            _ => false,
                        });
                    assert_eq!(
                        s,
                        if ok { fmi2OK } else { fmi2Error },
                        "SetInteger {vrs:?} = {vals:?} in {o:?}"
                    );
                    if ok {
                        for (v, x) in vrs.iter().zip(&vals) {
                            if *v == FAULT {
                                o.m.fault = *x;
                            } else {
                                o.m.direction = *x;
                            }
                        }
                    }
                }
                13 => {
                    let vrs = self.pick_vrs();
                    let mut out = vec![-7; vrs.len()];
                    let s = crate::fmi2GetInteger(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr());
                    let ok = self.allowed("fmi2GetInteger", o)
                        && vrs.iter().all(|v| var(*v).is_some_and(|(t, _)| t == 'I'));
                    assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                    if ok {
                        for (v, x) in vrs.iter().zip(&out) {
                            let want = match *v {
                                FAULT => o.m.fault,
                                DIRECTION => o.m.direction,
                                _ => o.m.steps,
                            };
                            assert_eq!(*x, want, "vr {v}");
                        }
                    }
                }
                14 => {
                    let set = self.rng.random_bool(0.5);
                    let vr = if self.rng.random_bool(0.8) {
                        FROZEN
                    } else {
                        self.pick_vr()
                    };
                    let is_bool = var(vr).is_some_and(|(t, _)| t == 'B');
                    if set {
                        let b = self.rng.random_range(0..3);
                        let s = crate::fmi2SetBoolean(c, &vr, 1, &b);
                        let ok =
                            self.allowed("fmi2SetBoolean", o) && is_bool && settable('t', o.phase);
                        assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                        if ok {
                            o.m.frozen = b != 0;
                        }
                    } else {
                        let mut b = 9;
                        let s = crate::fmi2GetBoolean(c, &vr, 1, &mut b);
                        let ok = self.allowed("fmi2GetBoolean", o) && is_bool;
                        assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                        if ok {
                            assert_eq!(b, o.m.frozen as i32);
                        }
                    }
                }
                15 => {
                    let vr = if self.rng.random_bool(0.8) {
                        LABEL
                    } else {
                        self.pick_vr()
                    };
                    let is_string = var(vr).is_some_and(|(t, _)| t == 'S');
                    if self.rng.random_bool(0.5) {
                        let text = format!("label {}", self.rng.random_range(0..1000));
                        let cs = CString::new(text.clone()).unwrap();
                        let p = if self.rng.random_bool(0.1) {
                            ptr::null()
                        } else {
                            cs.as_ptr()
                        };
                        let s = crate::fmi2SetString(c, &vr, 1, &p);
                        let ok = self.allowed("fmi2SetString", o)
                            && is_string
                            && settable('t', o.phase)
                            && !p.is_null();
                        assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                        if ok {
                            o.m.label = text;
                        }
                    } else {
                        let mut p: fmi2String = ptr::null();
                        let s = crate::fmi2GetString(c, &vr, 1, &mut p);
                        let ok = self.allowed("fmi2GetString", o) && is_string;
                        assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                        if ok {
                            assert_eq!(std::ffi::CStr::from_ptr(p).to_str().unwrap(), o.m.label);
                        }
                    }
                }
                16 => {
                    let mut s = ptr::null_mut();
                    let st = crate::fmi2GetFMUstate(c, &mut s);
                    let ok = self.allowed("fmi2GetFMUstate", o);
                    assert_eq!(st, if ok { fmi2OK } else { fmi2Error });
                    if ok {
                        states.push((s, o.clone()));
                    }
                }
                17 => {
                    // SetFMUstate with one of ours, a freed one, or garbage.
                    let choice = self.rng.random_range(0..10);
                    let (p, snap) = if choice < 7 && !states.is_empty() {
                        let (p, s) = &states[self.rng.random_range(0..states.len())];
                        (*p, Some(s.clone()))
                    } else if choice < 9 && !freed.is_empty() {
                        (freed[self.rng.random_range(0..freed.len())], None)
                    } else {
                        (0xdead_0000usize as fmi2FMUstate, None)
                    };
                    // The allocator may have reused a freed address for a live state: then it is live.
                    let snap = snap
                        .or_else(|| states.iter().find(|(q, _)| *q == p).map(|(_, s)| s.clone()));
                    let st = crate::fmi2SetFMUstate(c, p);
                    let ok = self.allowed("fmi2SetFMUstate", o) && snap.is_some();
                    assert_eq!(st, if ok { fmi2OK } else { fmi2Error });
                    if ok {
                        let s = snap.unwrap();
                        *o = Oracle {
                            last_ok: s.time,
                            ..s
                        };
                    }
                }
                18 if !states.is_empty() => {
                    let i = self.rng.random_range(0..states.len());
                    if self.rng.random_bool(0.5) {
                        let mut p = states[i].0;
                        let st = crate::fmi2FreeFMUstate(c, &mut p);
                        let ok = self.allowed("fmi2FreeFMUstate", o);
                        assert_eq!(st, if ok { fmi2OK } else { fmi2Error });
                        if ok {
                            assert!(p.is_null());
                            freed.push(states.swap_remove(i).0);
                        }
                    } else {
                        // Serialize, deserialize into a new state: equal snapshot.
                        let ok = self.allowed("fmi2SerializeFMUstate", o);
                        match f.serialize(states[i].0) {
                            Ok(bytes) => {
                                assert!(ok);
                                let d = f.deserialize(&bytes).unwrap();
                                let snap = states[i].1.clone();
                                states.push((d, snap));
                            }
                            Err(st) => {
                                assert!(!ok);
                                assert_eq!(st, fmi2Error);
                            }
                        }
                    }
                }
                19 => {
                    let kind = fmi2StatusKind(self.rng.random_range(0..6));
                    let null = self.rng.random_bool(0.1);
                    let which = self.rng.random_range(0..5);
                    let mut r = 0.0;
                    let mut i = 0;
                    let mut b = 5;
                    let mut st = fmi2OK;
                    let mut sp: fmi2String = ptr::null();
                    let (name, s) = match which {
                        0 => (
                            "fmi2GetStatus",
                            crate::fmi2GetStatus(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut st },
                            ),
                        ),
                        1 => (
                            "fmi2GetRealStatus",
                            crate::fmi2GetRealStatus(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut r },
                            ),
                        ),
                        2 => (
                            "fmi2GetIntegerStatus",
                            crate::fmi2GetIntegerStatus(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut i },
                            ),
                        ),
                        3 => (
                            "fmi2GetBooleanStatus",
                            crate::fmi2GetBooleanStatus(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut b },
                            ),
                        ),
                        _ => (
                            "fmi2GetStringStatus",
                            crate::fmi2GetStringStatus(
                                c,
                                kind,
                                if null { ptr::null_mut() } else { &mut sp },
                            ),
                        ),
                    };
                    let expected = if !self.allowed(name, o) || kind.0 > 3 || null {
                        fmi2Error
                    } else if (which == 1 && kind == fmi2LastSuccessfulTime)
                        || (which == 3 && kind == fmi2Terminated)
                    {
                        fmi2OK
                    } else {
                        fmi2Discard
                    };
                    assert_eq!(s, expected, "{name}({}) in {o:?}", kind.0);
                    if expected == fmi2OK && which == 1 {
                        assert_eq!(r, o.last_ok);
                    }
                    if expected == fmi2OK && which == 3 {
                        assert_eq!(b, fmi2False);
                    }
                }
                20 => {
                    let names = [
                        "logAll",
                        "logCalls",
                        "logStatusError",
                        "logNope",
                        "logStatusWarning",
                    ];
                    let pick: Vec<&str> = (0..self.rng.random_range(0..3))
                        .map(|_| names[self.rng.random_range(0..5)])
                        .collect();
                    let s = f.debug_logging(self.rng.random_bool(0.5), &pick);
                    let ok = self.allowed("fmi2SetDebugLogging", o) && !pick.contains(&"logNope");
                    assert_eq!(s, if ok { fmi2OK } else { fmi2Error });
                }
                _ => {
                    // Unsupported functions, CancelStep and the NULL instance: always fmi2Error.
                    let mut v = 0.0;
                    let s = match self.rng.random_range(0..5) {
                        0 => crate::fmi2GetDirectionalDerivative(
                            c, &ANGLE, 1, &RATE, 1, &1.0, &mut v,
                        ),
                        1 => crate::fmi2SetRealInputDerivatives(c, &RATE, 1, &1, &1.0),
                        2 => crate::fmi2GetRealOutputDerivatives(c, &ANGLE, 1, &1, &mut v),
                        3 => crate::fmi2CancelStep(c),
                        _ => crate::fmi2DoStep(ptr::null_mut(), o.time, 0.1, 0),
                    };
                    assert_eq!(s, fmi2Error);
                }
            }
        }
    }
}

#[test]
fn thousands_of_random_sequences_match_the_oracle() {
    let table = support::standard_table();
    let allowed = table.iter().map(|(n, m)| (*n, *m)).collect();
    let mut run = Run {
        rng: StdRng::seed_from_u64(0x0a0f_0f2e),
        table,
        allowed,
        calls: 0,
        visited: [0; 7],
        good_steps: 0,
    };
    let mut rejected_instantiations = 0;
    for seq in 0..SEQUENCES {
        if run.rng.random_bool(0.05) {
            // A bad GUID: NULL, and nothing else to do.
            let log = support::Log::default();
            let cb = support::callbacks(&log);
            // SAFETY: valid strings and callbacks.
            let c = unsafe {
                crate::fmi2Instantiate(
                    c"bad".as_ptr(),
                    fmi2CoSimulation,
                    c"{x}".as_ptr(),
                    ptr::null(),
                    &cb,
                    0,
                    0,
                )
            };
            assert!(c.is_null());
            rejected_instantiations += 1;
            continue;
        }
        let f = Fmu::try_new(&format!("seq{seq}"), run.rng.random_bool(0.5)).unwrap();
        let mut o = Oracle::new();
        let mut states = Vec::new();
        let mut freed = Vec::new();
        for _ in 0..CALLS_PER_SEQUENCE {
            run.one_call(&f, &mut o, &mut states, &mut freed);
        }
        // Whatever happened, FreeInstance releases the instance and its unfreed states.
        f.free();
    }
    assert_eq!(run.table.len(), 31);
    println!(
        "random sequences: {SEQUENCES} ({rejected_instantiations} rejected at fmi2Instantiate), calls: {}",
        run.calls
    );
    println!(
        "calls per state {:?}, successful steps {}",
        run.visited, run.good_steps
    );
    assert!(run.calls > 100_000);
    assert!(
        run.visited.iter().all(|n| *n > 500),
        "every state is exercised: {:?}",
        run.visited
    );
    assert!(run.good_steps > 5_000);
}
