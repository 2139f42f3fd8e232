//! `fmu-master run` on FMI 3.0 co-simulation FMUs the project did not make: models written here
//! (tests/fmi3_models/*.py) exported by pythonfmu3 (PyPI, pinned in tests/requirements.txt), checked
//! against the closed forms in their doc strings and against fmpy running the same FMU.
//!
//! Needs a Python with pythonfmu3 and fmpy: `PYTHON`, else `$VIRTUAL_ENV/bin/python`, else `python3`.
//! Without one the tests fail and say so (a skipped import test would pass for nothing).
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::*;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_owned()
}

fn python() -> String {
    let mut candidates = Vec::new();
    if let Ok(p) = std::env::var("PYTHON") {
        candidates.push(p);
    }
    if let Ok(v) = std::env::var("VIRTUAL_ENV") {
        candidates.push(format!("{v}/bin/python"));
    }
    candidates.push("python3".into());
    for p in &candidates {
        let ok = Command::new(p)
            .args(["-c", "import pythonfmu3, fmpy"])
            .output()
            .is_ok_and(|o| o.status.success());
        if ok {
            return p.clone();
        }
    }
    panic!(
        "no Python with pythonfmu3 and fmpy among {candidates:?}: pip install -r tests/requirements.txt"
    );
}

/// Builds tests/fmi3_models/<model>.py into `dir`/<model>.fmu with pythonfmu3.
fn build(dir: &Path, model: &str) -> PathBuf {
    let script = workspace().join(format!("tests/fmi3_models/{model}.py"));
    let out = Command::new(python())
        .args(["-m", "pythonfmu3", "build", "-f"])
        .arg(&script)
        .arg("-d")
        .arg(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "pythonfmu3 build {model}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let fmu = dir.join(format!("{model}.fmu"));
    assert!(fmu.is_file(), "{} not made", fmu.display());
    fmu
}

/// The environment a pythonfmu3 FMU needs in a host that is not Python: on Linux its library leaves
/// the CPython symbols to the host process (PythonFMU issue #202, "undefined symbol:
/// _Py_NoneStruct" in every non-Python importer), so libpython is preloaded, and the embedded
/// interpreter gets the test Python's site-packages (numpy) on its path.
fn python_host_env() -> Vec<(String, String)> {
    let out = Command::new(python())
        .args([
            "-c",
            "import sysconfig, os, numpy; \
             print(os.path.join(sysconfig.get_config_var('LIBDIR'), sysconfig.get_config_var('LDLIBRARY'))); \
             print(os.path.dirname(os.path.dirname(numpy.__file__)))",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut lines = text.lines();
    let (Some(libpython), Some(site)) = (lines.next(), lines.next()) else {
        panic!(
            "{}: cannot locate libpython and site-packages: {text}{}",
            python(),
            String::from_utf8_lossy(&out.stderr)
        );
    };
    assert!(
        Path::new(libpython).is_file(),
        "no shared libpython at {libpython}"
    );
    vec![
        ("LD_PRELOAD".into(), libpython.into()),
        ("PYTHONPATH".into(), site.into()),
    ]
}

fn fmu_master_in_python_host(args: &[&str], cwd: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fmu-master"))
        .args(args)
        .current_dir(cwd)
        .envs(python_host_env())
        .output()
        .unwrap()
}

/// Whether the run succeeded. A pythonfmu3 library marks itself NODELETE (C++ unique symbols), so
/// it stays loaded after fmu-master closes it and its finaliser (`finalizePythonInterpreter`)
/// runs in the process's exit handlers, after libpython's own: glibc then aborts with "free():
/// corrupted unsorted chunks" (valgrind: a read of memory its own exit handlers freed). That abort
/// comes after fmu-master finished and wrote its summary; it is accepted only then, and only as
/// SIGABRT.
fn finished(output: &std::process::Output) -> bool {
    use std::os::unix::process::ExitStatusExt;
    let stderr = String::from_utf8_lossy(&output.stderr);
    output.status.success()
        || (output.status.signal() == Some(6)
            && stderr.contains("wrote out/results.csv")
            && stderr
                .trim_end()
                .ends_with("free(): corrupted unsorted chunks"))
}

fn run(dir: &Path, scenario: &str, extra: &[&str]) -> (String, Vec<String>, Vec<Vec<f64>>) {
    std::fs::write(dir.join("scenario.toml"), scenario).unwrap();
    let mut args = vec!["run", "scenario.toml", "--out", "out"];
    args.extend_from_slice(extra);
    let output = fmu_master_in_python_host(&args, dir);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(finished(&output), "run failed: {stderr}");
    let (header, rows) = read_csv(&dir.join("out/results.csv"));
    (stderr, header, rows)
}

const EVERYTHING: &str = r#"
stop_time = 0.5
step = 0.1
record = ["e.y", "e.v", "e.s", "e.m", "e.ms", "e.big_out", "e.count_out", "e.not_flag", "e.flags_out"]

[units.e]
fmu = "Everything.fmu"

[units.e.parameters]
gain = 3.0
offset = [1.0, 2.0, 3.0]

[units.e.start]
x = 0.5
u = [-1.0, 0.25, 8.0]
n = 41
ns = [5, -6]
big = -7
count = 12
flag = true
flags = [false, true]
label = "abc"
"#;

/// Every type and array pythonfmu3 offers, set from the scenario (whole arrays from TOML arrays),
/// read back and recorded by element: each value is the model's closed form.
#[test]
fn every_type_and_array_reaches_the_fmu_and_back() {
    let dir = tempfile::tempdir().unwrap();
    build(dir.path(), "Everything");
    let (_, header, rows) = run(dir.path(), EVERYTHING, &[]);
    let expected_header = [
        "time",
        "e.y",
        "e.v[1]",
        "e.v[2]",
        "e.v[3]",
        "e.s",
        "e.m",
        "e.ms[1]",
        "e.ms[2]",
        "e.big_out",
        "e.count_out",
        "e.not_flag",
        "e.flags_out[1]",
        "e.flags_out[2]",
    ];
    assert_eq!(header, expected_header);
    assert_eq!(rows.len(), 6);
    for (k, row) in rows.iter().enumerate() {
        let t = k as f64 * 0.1;
        let closed_form = [
            t,
            3.0 * 0.5,
            -3.0 + 1.0, // 3 * -1 + 1
            3.0 * 0.25 + 2.0,
            3.0 * 8.0 + 3.0,
            0.5 * t,
            42.0,
            10.0,
            -12.0,
            -8.0,
            13.0,
            0.0,
            1.0,
            0.0,
        ];
        for (j, (got, want)) in row.iter().zip(closed_form).enumerate() {
            // s is a sum of 0.5 * 0.1 terms: rounding only.
            assert!(
                (got - want).abs() <= 1e-12,
                "row {k} {}: {got} != {want}",
                header[j]
            );
        }
    }
}

/// fmpy simulates the same FMU with the same settings: every recorded value agrees exactly (the
/// model is algebraic plus a forward-Euler sum, no solver of the importer's).
#[test]
fn fmpy_gives_the_same_values() {
    let dir = tempfile::tempdir().unwrap();
    build(dir.path(), "Everything");
    let (_, header, rows) = run(dir.path(), EVERYTHING, &[]);
    let script = r#"
import sys
from fmpy import simulate_fmu
r = simulate_fmu('Everything.fmu', fmi_type='CoSimulation', stop_time=0.5, output_interval=0.1,
    start_values={'gain': 3.0, 'offset': [1.0, 2.0, 3.0], 'x': 0.5, 'u': [-1.0, 0.25, 8.0], 'n': 41,
                  'ns': [5, -6], 'big': -7, 'count': 12, 'flag': True, 'flags': [False, True],
                  'label': 'abc'},
    output=['y', 'v', 's', 'm', 'ms', 'big_out', 'count_out', 'not_flag', 'flags_out'])
for row in r:
    values = []
    for name in r.dtype.names:
        x = row[name]
        values.extend([float(v) for v in x] if getattr(x, 'shape', ()) else [float(x)])
    print(','.join(repr(v) for v in values))
"#;
    let out = Command::new(python())
        .args(["-c", script])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let fmpy: Vec<Vec<f64>> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(fmpy.len(), rows.len());
    for (k, (ours, theirs)) in rows.iter().zip(&fmpy).enumerate() {
        assert_eq!(ours, theirs, "row {k}: {header:?}");
    }
}

/// Arrays connect whole (`a.v -> b.u`) and by element (`a.ms[2] -> b.n`), and an FMI 2.0 unit
/// (FirstOrder, C against the FMI 2.0 headers) feeds an FMI 3.0 one in the same scenario.
#[test]
fn arrays_connect_whole_and_by_element_and_fmi2_mixes_with_fmi3() {
    let dir = tempfile::tempdir().unwrap();
    build(dir.path(), "Everything");
    first_order_fmu(dir.path());
    let scenario = r#"
stop_time = 0.3
step = 0.1
connections = ["a.v -> b.u", "a.ms[2] -> b.n", "plant.y -> a.x"]
record = ["b.v", "b.m", "a.y", "plant.y"]

[units.plant]
fmu = "first_order.fmu"
[units.plant.parameters]
k = 1.0
T = 0.5
y0 = 2.0
[units.plant.start]
u = 0.0

[units.a]
fmu = "Everything.fmu"
[units.a.start]
u = [1.0, 2.0, 3.0]
ns = [4, 9]

[units.b]
fmu = "Everything.fmu"
[units.b.parameters]
gain = 10.0
offset = [0.0, 0.0, 100.0]
"#;
    let (_, header, rows) = run(dir.path(), scenario, &[]);
    assert_eq!(
        header,
        ["time", "b.v[1]", "b.v[2]", "b.v[3]", "b.m", "a.y", "plant.y"]
    );
    for row in &rows {
        // a.v = 2 * [1, 2, 3] + [0.5, -1, 4] = [2.5, 3, 10]; b.v = 10 * a.v + [0, 0, 100].
        assert_eq!(&row[1..4], &[25.0, 30.0, 200.0]);
        // a.ms[2] = 9 * 2 = 18 -> b.n; b.m = 19.
        assert_eq!(row[4], 19.0);
        // a.y = 2 * plant.y (gain 2, x from the FMI 2.0 unit).
        assert_eq!(row[5], 2.0 * row[6]);
    }
    // FirstOrder with u = 0 decays from y0 = 2: y(t) = 2 exp(-t / 0.5).
    for row in &rows {
        let want = 2.0 * (-row[0] / 0.5).exp();
        assert!((row[6] - want).abs() < 1e-12, "{row:?}");
    }
}

/// Countdown asks to terminate after its 4th step (t = 0.4): the run ends there cleanly, the point
/// recorded, as fmpy also does.
#[test]
fn a_unit_that_terminates_ends_the_run_at_its_last_successful_time() {
    let dir = tempfile::tempdir().unwrap();
    build(dir.path(), "Countdown");
    let scenario = r#"
stop_time = 1.0
step = 0.1
record = ["c.k", "c.t_seen"]

[units.c]
fmu = "Countdown.fmu"
"#;
    let (_, header, rows) = run(dir.path(), scenario, &["--log-fmi-calls"]);
    assert_eq!(header, ["time", "c.k", "c.t_seen"]);
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times.len(), 5, "{rows:?}");
    assert!((times[4] - 0.4).abs() < 1e-12, "{times:?}");
    assert_eq!(rows[4][1], 4.0);
    let out = Command::new(python())
        .args([
            "-c",
            "from fmpy import simulate_fmu\n\
             r = simulate_fmu('Countdown.fmu', fmi_type='CoSimulation', stop_time=1.0, output_interval=0.1)\n\
             print(len(r), r['time'][-1], r['k'][-1])",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let fmpy = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        fmpy.trim(),
        "5 0.4 4",
        "fmpy: {fmpy}{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `--log-fmi-calls` prints the FMI 3.0 calls in the FMI 2.0 log's shape, with the out-arguments.
#[test]
fn the_call_log_shows_fmi3_calls_with_their_out_arguments() {
    let dir = tempfile::tempdir().unwrap();
    build(dir.path(), "Countdown");
    let scenario =
        "stop_time = 1.0\nstep = 0.1\nrecord = [\"c.k\"]\n[units.c]\nfmu = \"Countdown.fmu\"\n";
    let (stderr, _, _) = run(dir.path(), scenario, &["--log-fmi-calls"]);
    for line in [
        "[c] fmi3InstantiateCoSimulation(instanceName=\"c\"",
        "[c] fmi3EnterInitializationMode(toleranceDefined=fmi3False, tolerance=0, startTime=0, stopTimeDefined=fmi3True, stopTime=1) -> fmi3OK",
        "[c] fmi3ExitInitializationMode() -> fmi3OK",
        "[c] fmi3DoStep(currentCommunicationPoint=0, communicationStepSize=0.1, noSetFMUStatePriorToCurrentPoint=fmi3True, eventHandlingNeeded=fmi3False, terminateSimulation=fmi3False, earlyReturn=fmi3False, lastSuccessfulTime=",
        "terminateSimulation=fmi3True",
        "[c] fmi3GetInt32(vr=[2], nValueReferences=1, values=[4], nValues=1) -> fmi3OK",
        "[c] fmi3Terminate() -> fmi3OK",
        "[c] fmi3FreeInstance()",
    ] {
        assert!(stderr.contains(line), "missing `{line}` in:\n{stderr}");
    }
}

/// Rewrites the modelDescription.xml of `fmu` into `out` with `edit`.
fn edited(fmu: &Path, out: &Path, edit: impl Fn(String) -> String) {
    let file = std::fs::File::open(fmu).unwrap();
    let mut archive = zip::ZipArchive::new(file).unwrap();
    let mut entries = Vec::new();
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut entry, &mut bytes).unwrap();
        let name = entry.name().unwrap().into_owned();
        if name == "modelDescription.xml" {
            bytes = edit(String::from_utf8(bytes).unwrap()).into_bytes();
        }
        entries.push((name, bytes));
    }
    let file = std::fs::File::create(out).unwrap();
    let mut writer = zip::ZipWriter::new(file);
    for (name, bytes) in entries {
        writer
            .start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        std::io::Write::write_all(&mut writer, &bytes).unwrap();
    }
    writer.finish().unwrap();
}

/// What fmu-master refuses, and that it says why: no CoSimulation, a dimension that resolves to
/// nothing, a value reference used twice.
#[test]
fn refusals_name_the_fmu_and_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = build(dir.path(), "Everything");
    type Edit = Box<dyn Fn(String) -> String>;
    let cases: [(&str, Edit, &str); 3] = [
        (
            "me_only",
            Box::new(|x: String| x.replace("<CoSimulation ", "<ModelExchange ")),
            "no <CoSimulation> element (it offers ModelExchange); fmu-master runs FMI 3.0 co-simulation FMUs only",
        ),
        (
            "bad_dimension",
            Box::new(|x: String| x.replacen("<Dimension start=\"3\"/>", "<Dimension valueReference=\"99\"/>", 1)),
            "variable 'offset': <Dimension> #1 refers to value reference 99, which is not a UInt64 structural parameter",
        ),
        (
            "shared_vr",
            Box::new(|x: String| x.replace("name=\"gain\" valueReference=\"1\"", "name=\"gain\" valueReference=\"3\"")),
            "value reference 3 is also that of 'gain'",
        ),
    ];
    for (name, edit, message) in cases {
        edited(&fmu, &dir.path().join(format!("{name}.fmu")), edit);
        let scenario = format!("stop_time = 0.1\nstep = 0.1\n[units.e]\nfmu = \"{name}.fmu\"\n");
        std::fs::write(dir.path().join("scenario.toml"), scenario).unwrap();
        let output =
            fmu_master_in_python_host(&["run", "scenario.toml", "--out", "out"], dir.path());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            !output.status.success() && output.status.code() == Some(1),
            "{name}: {stderr}"
        );
        assert!(stderr.contains(&format!("{name}.fmu")), "{name}: {stderr}");
        assert!(stderr.contains(message), "{name}: {stderr}");
    }
}
