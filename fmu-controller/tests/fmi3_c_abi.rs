//! AuvController through its FMI 3.0 C ABI: the same outputs as through its FMI 2.0 C ABI (tested against
//! direct `auv::control` calls in c_abi.rs) bit for bit, enumerations through the Int64 functions, and the
//! per-element dependencies of fmi3GetVariableDependencies against the FMI 2.0 modelDescription's
//! `<ModelStructure><Outputs>` (an independent statement of the same facts: the FMI 2.0 description lists
//! them per scalar by index).

use std::collections::BTreeSet;
use std::ptr;

use fmi3::types::*;
use fmu_controller::variables::*;

use fmi3::testing::Instance as Fmu;

fn new_fmu() -> Fmu {
    Fmu::new(
        fmi3::api3!(fmu_controller),
        "controller",
        fmi3::interface::<fmu_controller::AuvController>()
            .unwrap()
            .token(),
    )
}

/// A measured state at step k that moves the controller through its law.
fn measurement(k: usize) -> [f64; 12] {
    std::array::from_fn(|i| 0.3 * ((k as f64) * 0.05 + i as f64).sin())
}

#[test]
fn fmi3_and_fmi2_instances_of_one_binary_agree() {
    let f3 = new_fmu();
    let f2 = fmi2::testing::Instance::new(
        fmi2::api!(fmu_controller),
        "controller2",
        &fmu_controller::model_description().guid,
    );
    assert_eq!(f3.set_i64(&[CONTROLLER], &[i64::from(ABSTSMC)]), fmi3OK);
    assert_eq!(f2.set_int(CONTROLLER, ABSTSMC), fmi2::types::fmi2OK);
    f3.initialize();
    f2.initialize();
    let outs3 = [
        THRUSTER_CMD.first,
        ETA_D.first,
        TAU_CMD.first,
        SIGMA.first,
        ALPHA.first,
        BETA.first,
    ];
    let mut t = 0.0;
    for k in 0..300 {
        let m = measurement(k);
        assert_eq!(f3.set_f64(&[ETA.first, NU.first], &m), fmi3OK);
        f2.set_all(ETA.first, &m);
        let fmi3_values: Vec<u64> = f3.get_f64(&outs3, 38).iter().map(|x| x.to_bits()).collect();
        let fmi2_values: Vec<u64> = f2
            .get(THRUSTER_CMD.first, 38)
            .iter()
            .map(|x| x.to_bits())
            .collect();
        assert_eq!(fmi3_values, fmi2_values, "step {k}");
        assert_eq!(f3.step(t, 0.01).0, fmi3OK);
        assert_eq!(f2.step(t, 0.01), fmi2::types::fmi2OK);
        t += 0.01;
    }
}

#[test]
fn enumerations_are_int64_and_items_are_checked() {
    let f = new_fmu();
    let mut v = [0i64; 3];
    assert_eq!(
        f.set_i64(&[CONTROLLER, TRAJECTORY, SPIRAL_MAPPING], &[2, 2, 2]),
        fmi3OK
    );
    assert_eq!(f.set_i64(&[CONTROLLER], &[3]), fmi3Error);
    assert!(f.last_message().contains("value 3 for 'controller' (valueReference 200) is not an item of its enumeration (1, 2)"), "{}", f.last_message());
    assert_eq!(f.set_i64(&[TRAJECTORY], &[1 << 40]), fmi3Error);
    assert!(
        f.last_message()
            .contains("1099511627776 is not an item of the enumeration"),
        "{}",
        f.last_message()
    );
    assert_eq!(f.set_i32(&[CONTROLLER], &[1]), fmi3Error);
    assert!(
        f.last_message()
            .contains("is of type Enumeration, not Int32"),
        "{}",
        f.last_message()
    );
    f.initialize();
    // SAFETY: arrays valid for the counts given.
    let s = unsafe {
        fmu_controller::fmi3GetInt64(
            f.c,
            [CONTROLLER, TRAJECTORY, SPIRAL_MAPPING].as_ptr(),
            3,
            v.as_mut_ptr(),
            3,
        )
    };
    assert_eq!(s, fmi3OK);
    assert_eq!(v, [2, 2, 2], "the refused values were not stored");
    assert_eq!(
        f.set_i64(&[CONTROLLER], &[1]),
        fmi3Error,
        "a fixed parameter after initialization"
    );
}

/// (dependent element, independent array, independent element) from the FMI 2.0 description: each
/// `thruster_cmd[k]` output's dependency indices name scalars `eta[i]` / `nu[i]`.
fn dependencies_from_fmi2(output: &str) -> BTreeSet<(usize, String, usize)> {
    let md = fmu_controller::model_description();
    let parse = |name: &str| -> (String, usize) {
        let (base, rest) = name.split_once('[').unwrap();
        (base.to_owned(), rest.trim_end_matches(']').parse().unwrap())
    };
    let mut out = BTreeSet::new();
    for u in &md.model_structure.outputs {
        let v = &md.model_variables[u.index as usize - 1];
        let (base, k) = parse(&v.name);
        if base != output {
            continue;
        }
        for &d in u
            .dependencies
            .as_ref()
            .expect("the FMI 2.0 description lists them")
        {
            let (ib, i) = parse(&md.model_variables[d as usize - 1].name);
            out.insert((k, ib, i));
        }
    }
    out
}

#[test]
fn per_element_dependencies_match_the_fmi2_model_structure() {
    let f = new_fmu();
    let iface = fmi3::interface::<fmu_controller::AuvController>().unwrap();
    for (output, vr) in [
        ("thruster_cmd", THRUSTER_CMD.first),
        ("tau_cmd", TAU_CMD.first),
        ("eta_d", ETA_D.first),
    ] {
        let mut n = 0usize;
        // SAFETY: a live instance and a valid out-pointer.
        let s = unsafe { fmu_controller::fmi3GetNumberOfVariableDependencies(f.c, vr, &mut n) };
        assert_eq!(s, fmi3OK);
        let (mut dep, mut ind, mut ind_el, mut kinds) = (
            vec![0usize; n],
            vec![0u32; n],
            vec![0usize; n],
            vec![fmi3Independent; n],
        );
        // SAFETY: four arrays of n elements.
        let s = unsafe {
            fmu_controller::fmi3GetVariableDependencies(
                f.c,
                vr,
                dep.as_mut_ptr(),
                ind.as_mut_ptr(),
                ind_el.as_mut_ptr(),
                kinds.as_mut_ptr(),
                n,
            )
        };
        assert_eq!(s, fmi3OK, "{:?}", f.messages());
        let got: BTreeSet<(usize, String, usize)> = (0..n)
            .map(|i| {
                (
                    dep[i],
                    iface.variable(ind[i]).unwrap().name.clone(),
                    ind_el[i],
                )
            })
            .collect();
        assert_eq!(got.len(), n, "{output}: no duplicates");
        assert_eq!(got, dependencies_from_fmi2(output), "{output}");
        assert!(kinds.iter().all(|k| *k == fmi3Dependent));
        if output == "thruster_cmd" {
            assert_eq!(
                n,
                8 * 12,
                "every command element on every element of eta and nu"
            );
        }
        // A wrong count is refused.
        if n > 0 {
            // SAFETY: arrays of at least n - 1 elements.
            let s = unsafe {
                fmu_controller::fmi3GetVariableDependencies(
                    f.c,
                    vr,
                    dep.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    ind_el.as_mut_ptr(),
                    kinds.as_mut_ptr(),
                    n - 1,
                )
            };
            assert_eq!(s, fmi3Error);
            assert!(
                f.last_message()
                    .contains(&format!("but '{output}' (valueReference {vr}) has {n}")),
                "{}",
                f.last_message()
            );
        }
    }
    // SAFETY: a live instance; NULL out-pointer is what is checked.
    let s = unsafe {
        fmu_controller::fmi3GetNumberOfVariableDependencies(
            f.c,
            THRUSTER_CMD.first,
            ptr::null_mut(),
        )
    };
    assert_eq!(s, fmi3Error);
}
