//! FMU states written by the AuvPlant of main before the variable blocks were declared once (commit
//! 0efc2a6, `fmi2SerializeFMUstate` after [`run`]) still restore in this build, and this build writes the
//! same bytes: `fixtures/fmu_state_main.bin` is that blob, committed before the layout was derived from
//! the blocks. The restored instance must continue bit for bit like the instance that never left memory.

use fmi2::testing::Instance as Fmu;
use fmi2::types::*;
use fmu_plant::variables::*;

const MAIN_STATE: &[u8] = include_bytes!("fixtures/fmu_state_main.bin");

const BIAS: [f64; 6] = [0.5, -0.3, 0.2, 0.01, -0.02, 0.03];
const ETA0S: [f64; 6] = [0.5, -0.2, 1.0, 0.05, -0.03, 0.4];

fn new_fmu() -> Fmu {
    Fmu::new(
        fmi2::api!(fmu_plant),
        "plant",
        &fmu_plant::model_description().guid,
    )
}

fn command(k: usize) -> [f64; 8] {
    std::array::from_fn(|i| 20.0 * ((k as f64) * 0.11 + i as f64).cos())
}

fn outputs(f: &Fmu) -> Vec<u64> {
    [
        f.get(ETA.first, 6),
        f.get(NU.first, 6),
        f.get(THRUST.first, 8),
        f.get(TAU.first, 6),
    ]
    .concat()
    .iter()
    .map(|x| x.to_bits())
    .collect()
}

/// Parameters off their defaults in every kind of block (scalar, vector, matrix, Integer), then 25 steps
/// across the fault time; returns the instance and its time.
pub fn run() -> (Fmu, f64) {
    let f = new_fmu();
    assert_eq!(f.set(MASS.first, 11.9), fmi2OK);
    assert_eq!(f.set(R_G.first + 2, 0.03), fmi2OK);
    assert_eq!(f.set(THRUSTER_POSITION.first + 4, -0.21), fmi2OK);
    assert_eq!(f.set_int(FAULT_THRUSTER, 3), fmi2OK);
    assert_eq!(f.set(FAULT_TIME.first, 0.1), fmi2OK);
    assert_eq!(f.set(FAULT_EFFECTIVENESS.first, 0.25), fmi2OK);
    assert_eq!(f.set(CURRENT_SPEED.first, 0.2), fmi2OK);
    f.set_all(DISTURBANCE_BIAS.first, &BIAS);
    f.set_all(ETA0.first, &ETA0S);
    assert_eq!(f.set(MAX_STEP.first, 0.005), fmi2OK);
    f.initialize();
    let mut t = 0.0;
    for k in 0..25 {
        f.set_all(THRUSTER_CMD.first, &command(k));
        assert_eq!(f.step(t, 0.01), fmi2OK);
        t += 0.01;
    }
    (f, t)
}

#[test]
fn a_state_main_wrote_restores_and_continues_bit_for_bit() {
    let (live, mut t) = run();
    let g = new_fmu();
    let state = g.deserialize(MAIN_STATE);
    assert_eq!(g.set_state(state), fmi2OK, "{}", g.last_message());
    // The parameters as `run` set them, and the held input of its last step.
    assert_eq!(g.get(MASS.first, 1), [11.9]);
    assert_eq!(g.get(R_G.first + 2, 1), [0.03]);
    assert_eq!(g.get(THRUSTER_POSITION.first + 4, 1), [-0.21]);
    assert_eq!(g.get(FAULT_TIME.first, 1), [0.1]);
    assert_eq!(g.get(DISTURBANCE_BIAS.first, 6), BIAS);
    assert_eq!(g.get(ETA0.first, 6), ETA0S);
    assert_eq!(g.get(MAX_STEP.first, 1), [0.005]);
    assert_eq!(g.get(THRUSTER_CMD.first, 8), command(24));
    assert_eq!(outputs(&g), outputs(&live));
    for k in 25..60 {
        for f in [&live, &g] {
            f.set_all(THRUSTER_CMD.first, &command(k));
            assert_eq!(f.step(t, 0.01), fmi2OK);
        }
        t += 0.01;
        assert_eq!(outputs(&g), outputs(&live), "step {k}");
    }
}

#[test]
fn this_build_writes_the_state_main_wrote() {
    let (live, _) = run();
    let state = live.get_state();
    assert!(
        live.serialize(state) == MAIN_STATE,
        "serialized layout differs from main's"
    );
}
