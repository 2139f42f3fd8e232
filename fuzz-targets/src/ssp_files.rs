//! The SSP readers (.ssd, .ssv, .ssm) and the import of a system structure into a scenario.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ssp::ssd::SystemStructureDescription;
use ssp::ssm::ParameterMapping;
use ssp::ssv::ParameterSet;
use ssp::SspError;

use crate::scenario::{resolve_against, Models};

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

fn assert_named(e: &SspError, file: &Path) {
    assert_eq!(e.file, file, "{e}");
    assert!(!e.message.is_empty(), "{e}");
}

/// SystemStructure.ssd text through its reader; what it reads writes out and reads back the same.
pub fn ssd(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new("fuzz/SystemStructure.ssd");
    match SystemStructureDescription::from_xml(file, text) {
        Ok(ssd) => {
            let again = SystemStructureDescription::from_xml(file, &ssd.to_xml())
                .unwrap_or_else(|e| panic!("the written .ssd does not read back: {e}"));
            assert_eq!(again.to_xml(), ssd.to_xml());
        }
        Err(e) => assert_named(&e, file),
    }
}

/// A parameter set (.ssv) through its reader, and back.
pub fn ssv(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new("fuzz/parameters.ssv");
    match ParameterSet::from_xml(file, text) {
        Ok(set) => {
            let again = ParameterSet::from_xml(file, &set.to_xml())
                .unwrap_or_else(|e| panic!("the written .ssv does not read back: {e}"));
            assert_eq!(again.to_xml(), set.to_xml());
        }
        Err(e) => assert_named(&e, file),
    }
}

/// A parameter mapping (.ssm) through its reader, and back.
pub fn ssm(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let file = Path::new("fuzz/mapping.ssm");
    match ParameterMapping::from_xml(file, text) {
        Ok(mapping) => {
            let again = ParameterMapping::from_xml(file, &mapping.to_xml())
                .unwrap_or_else(|e| panic!("the written .ssm does not read back: {e}"));
            assert_eq!(again.to_xml(), mapping.to_xml());
        }
        Err(e) => assert_named(&e, file),
    }
}

/// A directory laid out as an unpacked .ssp: `resources/<fmu>` for every model (an FMU that holds its
/// modelDescription.xml only: the import reads nothing else), made once per process.
fn system_dir(models: &Models) -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::Builder::new()
            .prefix("fuzz-ssp-")
            .tempdir()
            .unwrap()
            .keep();
        std::fs::create_dir(dir.join("resources")).unwrap();
        for (name, md) in models {
            let file = std::fs::File::create(dir.join("resources").join(name)).unwrap();
            let mut zip = zip::ZipWriter::new(file);
            zip.start_file(
                "modelDescription.xml",
                zip::write::SimpleFileOptions::default(),
            )
            .unwrap();
            zip.write_all(md.to_xml().as_bytes()).unwrap();
            zip.finish().unwrap();
        }
        dir
    })
}

/// SystemStructure.ssd text imported as a scenario (beside `resources/` with the FMUs of `models`),
/// and the scenario resolved as `fmu-master run` does.
pub fn ssp_import(data: &[u8], models: &Models) {
    let dir = system_dir(models);
    let ssd = dir.join("SystemStructure.ssd");
    std::fs::write(&ssd, data).unwrap();
    match ssp::import::import(&ssd, &ssp::import::Options::default()) {
        Ok(imported) => resolve_against(&imported.scenario, models),
        Err(e) => assert!(
            e.file.starts_with(dir) && !e.message.is_empty(),
            "the error names no file of the system: {e}"
        ),
    }
}
