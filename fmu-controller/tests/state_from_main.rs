//! FMU states written by the AuvController of main before the variable blocks were declared once (commit
//! 0efc2a6, `fmi2SerializeFMUstate` after [`run`]) still restore in this build, and this build writes the
//! same bytes: `fixtures/fmu_state_main.bin` is that blob, committed before the layout was derived from
//! the blocks. The restored instance must continue bit for bit like the instance that never left memory.

use fmi2::testing::Instance as Fmu;
use fmi2::types::*;
use fmu_controller::variables::*;

const MAIN_STATE: &[u8] = include_bytes!("fixtures/fmu_state_main.bin");

const K1S: [f64; 6] = [2.5, 2.0, 2.0, 5.0, 5.5, 4.0];
const ETA_D0S: [f64; 6] = [0.0, 0.1, 0.3, 0.0, 0.0, 0.2];

fn new_fmu() -> Fmu {
    Fmu::new(
        fmi2::api!(fmu_controller),
        "controller",
        &fmu_controller::model_description().guid,
    )
}

/// A measured pose and velocity that move with k.
fn inputs(f: &Fmu, k: usize) {
    let s = k as f64 * 0.01;
    f.set_all(
        ETA.first,
        &[0.1 * s, 0.02 + s, 0.2 + 0.05 * s, 0.01, -0.01, 0.3 * s],
    );
    f.set_all(NU.first, &[0.1, 0.05, 0.02, 0.0, 0.01, 0.3]);
}

fn outputs(f: &Fmu) -> Vec<u64> {
    f.get(
        THRUSTER_CMD.first,
        (LAST_OUTPUT - THRUSTER_CMD.first + 1) as usize,
    )
    .iter()
    .map(|x| x.to_bits())
    .collect()
}

/// Parameters off their defaults in every kind of block (enumerations, per-DOF vectors, scalars, the
/// nominal model's matrix), then 25 steps of the ABSTSMC; returns the instance and its time.
pub fn run() -> (Fmu, f64) {
    let f = new_fmu();
    assert_eq!(f.set_int(CONTROLLER, ABSTSMC), fmi2OK);
    assert_eq!(f.set_int(SPIRAL_MAPPING, ROTATE_X), fmi2OK);
    f.set_all(K1.first, &K1S);
    assert_eq!(f.set(BETA0.first + 1, 0.3), fmi2OK);
    assert_eq!(f.set(MU.first + 2, 0.01), fmi2OK);
    assert_eq!(f.set(ALPHA_MIN.first + 2, 0.2), fmi2OK);
    assert_eq!(f.set(U_D.first, 2.5), fmi2OK);
    f.set_all(ETA_D0.first, &ETA_D0S);
    assert_eq!(f.set(MASS.first, 12.0), fmi2OK);
    assert_eq!(f.set(THRUSTER_POSITION.first + 7, 0.05), fmi2OK);
    assert_eq!(f.set(CURRENT_SPEED.first, 0.1), fmi2OK);
    f.initialize();
    let mut t = 0.0;
    for k in 0..25 {
        inputs(&f, k);
        assert_eq!(f.step(t, 0.01), fmi2OK, "{}", f.last_message());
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
    // The parameters as `run` set them.
    assert_eq!(g.get(K1.first, 6), K1S);
    assert_eq!(g.get(BETA0.first + 1, 1), [0.3]);
    assert_eq!(g.get(MU.first + 2, 1), [0.01]);
    assert_eq!(g.get(ALPHA_MIN.first + 2, 1), [0.2]);
    assert_eq!(g.get(U_D.first, 1), [2.5]);
    assert_eq!(g.get(ETA_D0.first, 6), ETA_D0S);
    assert_eq!(g.get(MASS.first, 1), [12.0]);
    assert_eq!(g.get(THRUSTER_POSITION.first + 7, 1), [0.05]);
    assert_eq!(g.get(CURRENT_SPEED.first, 1), [0.1]);
    assert_eq!(outputs(&g), outputs(&live));
    for k in 25..60 {
        for f in [&live, &g] {
            inputs(f, k);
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
