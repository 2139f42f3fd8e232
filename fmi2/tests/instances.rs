//! Instances are independent: side by side in one thread and on two threads at once.

mod support;
fmi2::export_fmu!(support::integrator::Integrator);

use fmi2::types::*;
use support::integrator::*;
use support::Fmu;

/// angle after n steps of size h with constant rate and gain, from the exact step formula
/// angle_{k+1} = angle_k + gain*rate*h, evaluated here in the same order.
fn expected(gain: f64, rate: f64, h: f64, n: usize) -> f64 {
    (0..n).fold(0.0, |a, _| a + gain * rate * h)
}

fn start(name: &str, gain: f64, rate: f64) -> Fmu {
    let f = Fmu::new(name);
    assert_eq!(f.set_real(GAIN, gain), fmi2OK);
    assert_eq!(f.set_real(RATE, rate), fmi2OK);
    f.initialize();
    f
}

#[test]
fn interleaved_instances_do_not_share_state() {
    let a = start("a", 2.0, 0.5);
    let b = start("b", -3.0, 0.25);
    let h = 0.001;
    for k in 0..1000 {
        assert_eq!(a.step(k as f64 * h, h), fmi2OK);
        if k % 2 == 0 {
            assert_eq!(b.step(k as f64 * h, 2.0 * h), fmi2OK);
        }
    }
    assert_eq!(a.real(ANGLE), expected(2.0, 0.5, h, 1000));
    assert_eq!(b.real(ANGLE), expected(-3.0, 0.25, 2.0 * h, 500));
    assert_eq!(
        (a.get_integer(STEPS), b.get_integer(STEPS)),
        (Ok(1000), Ok(500))
    );
}

#[test]
fn two_threads_run_independently() {
    let h = 1e-3;
    let n = 20_000;
    let handles: Vec<_> = [(1.5, 0.2), (-0.5, 4.0)]
        .into_iter()
        .enumerate()
        .map(|(i, (gain, rate))| {
            std::thread::spawn(move || {
                let f = start(&format!("thread{i}"), gain, rate);
                let mut t = 0.0;
                for _ in 0..n {
                    assert_eq!(f.step(t, h), fmi2OK);
                    t += h;
                }
                (f.real(ANGLE), f.get_integer(STEPS).unwrap())
            })
        })
        .collect();
    let results: Vec<(f64, i32)> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(results[0], (expected(1.5, 0.2, h, n), n as i32));
    assert_eq!(results[1], (expected(-0.5, 4.0, h, n), n as i32));
}
