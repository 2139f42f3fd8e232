//! ModelStructure/InitialUnknowns of AuvPlant against what the plant computes at initialization (measured
//! through its C ABI by perturbing each input and parameter, `fmi2::testing::check_initial_unknowns`): the
//! outputs depend on parameters only — eta[i] on eta0[i], nu[i] on nu0[i], thrust and tau on nothing (zero
//! until the first step) — so no master sees an initialization loop through the plant.

use fmu_plant::model_description;
use model_description::Causality;

#[test]
fn initial_unknowns_declare_what_the_plant_computes_and_no_input() {
    let md = model_description();
    let measured = fmi2::testing::check_initial_unknowns(fmi2::api!(fmu_plant), &md, &[]);
    let name = |index: u32| md.model_variables[index as usize - 1].name.clone();
    for u in &md.model_structure.initial_unknowns {
        let declared = u.dependencies.as_ref().unwrap();
        assert!(
            declared
                .iter()
                .all(|k| md.model_variables[*k as usize - 1].causality != Causality::Input),
            "{} declares an input",
            name(u.index)
        );
        let unknown = name(u.index);
        let expected: Vec<String> = match unknown.split_once('[') {
            Some(("eta", i)) => vec![format!("eta0[{i}")],
            Some(("nu", i)) => vec![format!("nu0[{i}")],
            _ => vec![],
        };
        let measured: Vec<String> = measured[&u.index].iter().map(|k| name(*k)).collect();
        assert_eq!(measured, expected, "{unknown}: measured");
        let declared: Vec<String> = declared.iter().map(|k| name(*k)).collect();
        assert_eq!(declared, expected, "{unknown}: declared");
    }
}
