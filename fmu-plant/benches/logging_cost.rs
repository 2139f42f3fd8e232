//! What debug logging costs a master that instantiates with `loggingOn = fmi2True` and never calls
//! fmi2SetDebugLogging (OMSimulator): 18,000 communication steps of the plant alone (the paper run),
//! side by side with logging off and with the per-call trace `logCalls` switched on by fmi2SetDebugLogging
//! (what loggingOn = fmi2True alone gave before issue 15). The logger reads every message and keeps none.
//! `cargo bench -p fmu-plant --bench logging_cost`.

use criterion::{criterion_group, criterion_main, Criterion};
use fmi2::testing::Instance;
use fmu_plant::variables::{ETA, THRUSTER_CMD};

const STEPS: usize = 18_000;

fn steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("AuvPlant 18000 steps");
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
                        fmi2::api!(fmu_plant),
                        "plant",
                        &fmu_plant::model_description().guid,
                        logging_on,
                        true,
                    );
                    if trace {
                        assert_eq!(f.debug_logging(true, &["logCalls"]), fmi2::types::fmi2OK);
                    }
                    f.initialize();
                    // thruster_cmd[1..8] held (a slow forward-and-down motion); read eta and nu (ETA.first..ETA+12).
                    let inputs = [5.0, 5.0, -5.0, -5.0, 2.0, 2.0, 2.0, 2.0];
                    let start = std::time::Instant::now();
                    let out = f.run_steps(
                        (THRUSTER_CMD.first, &inputs),
                        (ETA.first, 12),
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
