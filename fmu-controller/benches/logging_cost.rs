//! What debug logging costs a master that instantiates with `loggingOn = fmi2True` and never calls
//! fmi2SetDebugLogging (OMSimulator): 18,000 communication steps of the controller alone (the paper run),
//! side by side with logging off and with the per-call trace `logCalls` switched on by fmi2SetDebugLogging
//! (what loggingOn = fmi2True alone gave before issue 15). The logger reads every message and keeps none.
//! `cargo bench -p fmu-controller --bench logging_cost`.

use criterion::{criterion_group, criterion_main, Criterion};
use fmi2::testing::Instance;
use fmu_controller::variables::{ETA, THRUSTER_CMD};

const STEPS: usize = 18_000;

fn steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("AuvController 18000 steps");
    group.sample_size(10);
    for (label, logging_on, trace) in [
        ("loggingOn=false", false, false),
        ("loggingOn=true", true, false),
        ("loggingOn=true + logCalls", true, true),
    ] {
        group.bench_function(label, |b| {
            b.iter_custom(|iterations| {
                let mut total = std::time::Duration::ZERO;
                for _ in 0..iterations {
                    let f = Instance::with_logging(
                        fmi2::api!(fmu_controller),
                        "controller",
                        &fmu_controller::model_description().guid,
                        logging_on,
                        true,
                    );
                    if trace {
                        assert_eq!(f.debug_logging(true, &["logCalls"]), fmi2::types::fmi2OK);
                    }
                    f.initialize();
                    // eta then nu (ETA.first..ETA.first+12): the vehicle at rest 0.1 m off the spiral's start.
                    let inputs = [0.1, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
                    let start = std::time::Instant::now();
                    let out = f.run_steps(
                        (ETA.first, &inputs),
                        (THRUSTER_CMD.first, 8),
                        0.0,
                        0.01,
                        STEPS,
                    );
                    total += start.elapsed();
                    std::hint::black_box(out);
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
