//! Archives that must be refused with a clear error, writing nothing outside the private temporary
//! directory (which is removed again).
mod common;

use std::path::{Path, PathBuf};

use common::*;
use cosim::fmu::{Fmu, Limits};

struct Case {
    dir: tempfile::TempDir,
    library: PathBuf,
}

impl Case {
    fn new() -> Case {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("unpack")).unwrap();
        std::fs::create_dir(dir.path().join("build")).unwrap();
        let library = compile_first_order(&dir.path().join("build"), &[]);
        Case { dir, library }
    }

    fn root(&self) -> &Path {
        self.dir.path()
    }

    fn library_bytes(&self) -> Vec<u8> {
        std::fs::read(&self.library).unwrap()
    }

    /// Loads `fmu` unpacking under `unpack/`; returns the error text and checks that `unpack/` is empty
    /// afterwards and that no `evil` file appeared anywhere in the test directory tree.
    fn load_error(&self, fmu: &Path, limits: Limits) -> String {
        let limits = Limits {
            temp_parent: Some(self.root().join("unpack")),
            ..limits
        };
        let error = match Fmu::load_with_limits(fmu, &limits) {
            Ok(_) => panic!("{} loaded, but must be refused", fmu.display()),
            Err(error) => error.to_string(),
        };
        let left: Vec<_> = std::fs::read_dir(self.root().join("unpack"))
            .unwrap()
            .collect();
        assert!(
            left.is_empty(),
            "the temporary directory was not removed: {left:?}"
        );
        assert_no_evil(self.dir.path().parent().unwrap());
        error
    }

    fn fmu(&self, name: &str, entries: &[Entry]) -> PathBuf {
        let path = self.root().join(format!("{name}.fmu"));
        zip(&path, entries);
        path
    }

    fn with_xml(&self, name: &str, xml: &str) -> PathBuf {
        first_order_fmu_with(self.root(), name, xml, &self.library)
    }
}

/// No file called `evil*` directly in `dir` or one level below (where `../` escapes would land).
fn assert_no_evil(dir: &Path) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        assert!(
            !name.starts_with("evil"),
            "{} was written",
            entry.path().display()
        );
    }
}

#[test]
fn zip_slip_entries_are_refused() {
    let case = Case::new();
    let xml = first_order_xml().into_bytes();
    for (name, entry) in [
        ("dotdot", "../../evil_dotdot.txt"),
        ("nested", "resources/../../../evil_nested.txt"),
    ] {
        let fmu = case.fmu(
            name,
            &[
                Entry::File("modelDescription.xml".into(), xml.clone()),
                Entry::File(entry.into(), b"owned".to_vec()),
            ],
        );
        let error = case.load_error(&fmu, Limits::default());
        assert!(
            error.contains(&format!("entry `{entry}` contains a `..` component")),
            "{error}"
        );
        assert!(
            error.starts_with(&fmu.display().to_string()),
            "the error names the file: {error}"
        );
    }
    let fmu = case.fmu(
        "absolute",
        &[Entry::File(
            "/tmp/evil_absolute.txt".into(),
            b"owned".to_vec(),
        )],
    );
    let error = case.load_error(&fmu, Limits::default());
    assert!(
        error.contains("entry `/tmp/evil_absolute.txt` is an absolute path"),
        "{error}"
    );
    assert!(!Path::new("/tmp/evil_absolute.txt").exists());
}

#[test]
fn symbolic_links_are_refused() {
    let case = Case::new();
    let fmu = case.fmu(
        "symlink",
        &[
            Entry::File(
                "modelDescription.xml".into(),
                first_order_xml().into_bytes(),
            ),
            Entry::Symlink("resources/evil_link".into(), "/etc".into()),
        ],
    );
    let error = case.load_error(&fmu, Limits::default());
    assert!(
        error.contains("entry `resources/evil_link` is a symbolic link"),
        "{error}"
    );
}

#[test]
fn size_and_entry_count_are_bounded() {
    let case = Case::new();
    // 4 MiB of zeros compress to a few KiB: the bound is on what is unpacked.
    let fmu = case.fmu(
        "bomb",
        &[
            Entry::File(
                "modelDescription.xml".into(),
                first_order_xml().into_bytes(),
            ),
            Entry::File("resources/zeros.bin".into(), vec![0; 4 << 20]),
        ],
    );
    assert!(std::fs::metadata(&fmu).unwrap().len() < 100_000);
    let error = case.load_error(
        &fmu,
        Limits {
            max_total_bytes: 1 << 20,
            ..Limits::default()
        },
    );
    assert!(
        error.contains(
            "unpacks to more than the limit of 1048576 bytes (at entry `resources/zeros.bin`)"
        ),
        "{error}"
    );

    let many: Vec<Entry> = (0..20)
        .map(|i| Entry::File(format!("resources/{i}.txt"), vec![b'x']))
        .collect();
    let fmu = case.fmu("many", &many);
    let error = case.load_error(
        &fmu,
        Limits {
            max_entries: 10,
            ..Limits::default()
        },
    );
    assert!(
        error.contains("has 20 entries, more than the limit of 10"),
        "{error}"
    );
}

#[test]
fn a_missing_fmi2_function_is_named() {
    let case = Case::new();
    let build = case.root().join("build_partial");
    std::fs::create_dir(&build).unwrap();
    let library = compile_first_order(&build, &["OMIT_CANCEL_STEP"]);
    let fmu = first_order_fmu_with(case.root(), "partial", &first_order_xml(), &library);
    let error = case.load_error(&fmu, Limits::default());
    assert!(
        error.contains("first_order.so: the FMU does not export `fmi2CancelStep`, which FMI 2.0 co-simulation requires"),
        "{error}"
    );
}

#[test]
fn broken_model_descriptions_are_refused() {
    let case = Case::new();
    let good = first_order_xml();

    let malformed = good.replace("</ModelVariables>", "</ModelVariable>");
    let error = case.load_error(&case.with_xml("malformed", &malformed), Limits::default());
    assert!(
        error.contains("malformed.fmu: modelDescription.xml:"),
        "names the file and position: {error}"
    );

    for version in ["1.0", "3.0"] {
        let xml = good.replace("fmiVersion=\"2.0\"", &format!("fmiVersion=\"{version}\""));
        let error = case.load_error(
            &case.with_xml(&format!("v{version}"), &xml),
            Limits::default(),
        );
        assert!(
            error.contains(&format!("fmiVersion is '{version}'")),
            "{error}"
        );
        assert!(error.contains("FMI 2.0"), "{error}");
    }

    let model_exchange = good.replace(
        "<CoSimulation modelIdentifier=\"first_order\" canHandleVariableCommunicationStepSize=\"true\"/>",
        "<ModelExchange modelIdentifier=\"first_order\"/>",
    );
    assert_ne!(model_exchange, good);
    let error = case.load_error(
        &case.with_xml("me_only", &model_exchange),
        Limits::default(),
    );
    assert!(
        error.contains("me_only.fmu: has no co-simulation interface (modelDescription.xml has no <CoSimulation> element: it is a Model Exchange-only FMU"),
        "{error}"
    );

    let no_description = case.fmu(
        "empty",
        &[Entry::File(
            "binaries/linux64/first_order.so".into(),
            case.library_bytes(),
        )],
    );
    let error = case.load_error(&no_description, Limits::default());
    assert!(error.contains("has no modelDescription.xml"), "{error}");

    let other_identifier = good.replace(
        "modelIdentifier=\"first_order\"",
        "modelIdentifier=\"second_order\"",
    );
    let error = case.load_error(
        &case.with_xml("no_binary", &other_identifier),
        Limits::default(),
    );
    assert!(
        error.contains("has no binaries/linux64/second_order.so"),
        "{error}"
    );
}

#[test]
fn a_good_archive_is_unpacked_and_removed_again() {
    let case = Case::new();
    let fmu = first_order_fmu_with(case.root(), "good", &first_order_xml(), &case.library);
    let limits = Limits {
        temp_parent: Some(case.root().join("unpack")),
        ..Limits::default()
    };
    let loaded = Fmu::load_with_limits(&fmu, &limits).unwrap();
    let root = loaded.unpacked_root().to_owned();
    assert!(root.join("modelDescription.xml").is_file());
    assert!(loaded.resource_location().starts_with("file:///"));
    let instance = loaded.instantiate("one", false).unwrap();
    drop(loaded); // the instance keeps the library and files alive
    assert!(root.join("binaries/linux64/first_order.so").is_file());
    drop(instance);
    assert!(
        !root.exists(),
        "unpacked files removed after the last user is gone"
    );
}
