//! The modelDescription.xml of AuvPlant is pinned byte for byte: `fixtures/modelDescription.xml` is the file
//! main's packaging wrote (commit 0efc2a6, before the variable table was derived from the variable
//! blocks and before the FMI 2.0 rules moved to `model-description`), so refactoring the table cannot
//! change what importers read (names, value references, attributes, ModelStructure, GUID).

#[test]
fn model_description_is_the_one_main_packaged() {
    let golden = include_str!("fixtures/modelDescription.xml");
    let xml = fmu_plant::model_description().to_xml();
    if xml != golden {
        let line = xml
            .lines()
            .zip(golden.lines())
            .position(|(a, b)| a != b)
            .map_or(xml.lines().count().min(golden.lines().count()), |i| i);
        panic!(
            "modelDescription.xml differs from main's at line {}:\n  now:  {}\n  main: {}",
            line + 1,
            xml.lines().nth(line).unwrap_or("<end>"),
            golden.lines().nth(line).unwrap_or("<end>")
        );
    }
}
