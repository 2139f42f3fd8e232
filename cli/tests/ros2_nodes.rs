//! ROS 2 nodes over DDS (RustDDS on both sides), each test in a private network namespace
//! (tests/ros2/netns.sh: only `lo`, multicast on, so discovery works and nothing leaves the machine):
//! the paper loop with the plant or the controller a `serve --ros2` node gives the in-process bits
//! (lockstep, Float64 state topics); a node that goes away ends the run with the topic and the time,
//! keeping the rows; an odometry stamped off the grid is refused. The Cyclone DDS interop (a DDS we did
//! not write) is tests/ros2/test_interop.py.
//!
//! Needs the AUV FMUs (`cargo run --release -p packaging`, which ./run-tests runs first) and root (or
//! CAP_SYS_ADMIN) for the network namespace: without either, the tests fail and say so.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn fmu(name: &str) -> String {
    let path = root().join("target/fmu").join(format!("{name}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: run `cargo run --release -p packaging` first",
        path.display()
    );
    path.to_string_lossy().into_owned()
}

fn master() -> &'static str {
    env!("CARGO_BIN_EXE_fmu-master")
}

/// Runs `script` (sh) inside a fresh network namespace; `$M` is the fmu-master binary.
fn in_netns(script: &str) -> Output {
    let netns = root().join("tests/ros2/netns.sh");
    let output = Command::new("timeout")
        .arg("300")
        .arg(&netns)
        .args(["sh", "-c", script])
        .env("M", master())
        .current_dir(root())
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", netns.display()));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        !stderr.contains("unshare: unshare failed") && output.status.code() != Some(127),
        "the network namespace could not be made (root or CAP_SYS_ADMIN, and unshare/ip, are needed):\n{stderr}"
    );
    output
}

/// A results.csv as (columns, rows of cells as written).
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let columns = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (columns, rows)
}

/// The in-process run of scenarios/paper-abstsmc.toml to `stop` s.
fn in_process(dir: &Path, stop: f64) -> (Vec<String>, Vec<Vec<String>>) {
    let out = dir.join("in-process");
    let status = Command::new(master())
        .args(["run", "scenarios/paper-abstsmc.toml", "--stop-time"])
        .arg(stop.to_string())
        .arg("--out")
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    csv(&out.join("results.csv"))
}

/// Every column of `run` equals the in-process column of the same name, cell for cell (the CSV
/// writes the shortest text that reads back to the same f64, so equal text is equal bits).
fn assert_identical(
    reference: &(Vec<String>, Vec<Vec<String>>),
    run: &(Vec<String>, Vec<Vec<String>>),
) {
    assert_eq!(reference.1.len(), run.1.len(), "rows");
    for (j, name) in run.0.iter().enumerate() {
        let i = reference
            .0
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("the in-process run has no column {name}"));
        for (a, b) in reference.1.iter().zip(&run.1) {
            assert_eq!(a[i], b[j], "{name} at t = {}", a[0]);
        }
    }
}

const STOP: f64 = 30.0;

#[test]
fn the_paper_loop_with_the_plant_a_ros2_node_gives_the_in_process_bits() {
    let dir = tempfile::tempdir().unwrap();
    let reference = in_process(dir.path(), STOP);
    let out = dir.path().join("run");
    let output = in_netns(&format!(
        "$M serve {plant} --ros2 --scenario scenarios/paper-abstsmc.toml --unit plant --stop-time {STOP} & \
         $M run scenarios/ros2/paper-abstsmc-plant-node.toml --stop-time {STOP} --out {out}; r=$?; wait $! && exit $r",
        plant = fmu("AuvPlant"),
        out = out.display()
    ));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let run = csv(&out.join("results.csv"));
    assert_eq!(run.1.len(), 3001);
    assert_identical(&reference, &run);
    // The plant published the odometry, 12 state topics and /clock at every point; the unit read 12.
    assert!(
        stderr.contains("3001 communication points") && stderr.contains("42014 samples published"),
        "{stderr}"
    );
    assert!(
        stderr.contains("24008 samples published, 36012 received"),
        "{stderr}"
    );
}

#[test]
fn the_paper_loop_with_the_controller_a_ros2_node_gives_the_in_process_bits() {
    let dir = tempfile::tempdir().unwrap();
    let reference = in_process(dir.path(), STOP);
    let out = dir.path().join("run");
    let node = dir.path().join("node");
    let output = in_netns(&format!(
        "$M serve {controller} --ros2 --bridge ros2/bridges/controller-state.toml \
           --scenario scenarios/paper-abstsmc.toml --unit controller --stop-time {STOP} --out {node} & \
         $M run scenarios/ros2/paper-abstsmc-controller-node.toml --stop-time {STOP} --out {out}; r=$?; wait $! && exit $r",
        controller = fmu("AuvController"),
        out = out.display(),
        node = node.display()
    ));
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let run = csv(&out.join("results.csv"));
    assert_identical(&reference, &run);
    // The node's own record: what it read and what it answered, named as the FMU names them.
    let (columns, rows) = csv(&node.join("results.csv"));
    let renamed = (
        columns
            .iter()
            .map(|c| match c.as_str() {
                "time" => c.clone(),
                c if c.starts_with("thruster_cmd") => format!("controller.{c}"),
                c => format!("plant.{c}"),
            })
            .collect(),
        rows,
    );
    assert_identical(&reference, &renamed);
}

#[test]
fn a_node_that_goes_away_ends_the_run_naming_the_topic_and_time_and_the_rows_stay() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    // The node serves 2 s of a run the master wants 5 s of.
    let output = in_netns(&format!(
        "$M serve {controller} --ros2 --bridge ros2/bridges/controller-state.toml \
           --scenario scenarios/paper-abstsmc.toml --unit controller --stop-time 2 & \
         $M run scenarios/ros2/paper-abstsmc-controller-node.toml --stop-time 5 --out {out}; r=$?; wait $!; exit $r",
        controller = fmu("AuvController"),
        out = out.display()
    ));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("ROS 2 unit `controller` (node `auv_controller`): topic `/model/bluerov2_heavy/joint/thruster1_joint/cmd_thrust`: no sample for t = 2.0100000000000002 s within 1s"),
        "{stderr}"
    );
    assert!(
        stderr.contains("note: the rows up to the failure are kept"),
        "{stderr}"
    );
    // The failure is at t = 201·0.01 (the grid's f64, printed whole); t = 0 … 2.00 stay: 201 rows, the
    // last at the node's last point.
    let (_, rows) = csv(&out.join("results.csv"));
    assert_eq!(rows.len(), 201);
    assert_eq!(rows[200][0], "2.0");
}

/// The plant-node scenario reaching the plant through its odometry (an inline bridge), written to
/// `dir/odometry.toml` with the master's grid starting at `start_time`.
fn odometry_scenario(dir: &Path, start_time: &str) -> PathBuf {
    let scenario = std::fs::read_to_string(root().join("scenarios/ros2/paper-abstsmc-plant-node.toml"))
        .unwrap()
        .replace("\"../../target/", &format!("\"{}/target/", root().display()))
        .replace("start_time = 0.0\n", &format!("start_time = {start_time}\n"))
        .replace(
            "bridge = \"../../ros2/bridges/plant-state.toml\"",
            "node_name = \"auv_plant\"\n\
             publish = [{ topic = \"/auv/odom\", type = \"nav_msgs/msg/Odometry\", pose = \"eta\", twist = \"nu\" }]\n\
             subscribe = [{ topic = \"/model/bluerov2_heavy/joint/thruster{i}_joint/cmd_thrust\", type = \"std_msgs/msg/Float64\", variable = \"thruster_cmd[1..8]\" }]",
        );
    assert!(scenario.contains(&format!("start_time = {start_time}\n")));
    let path = dir.join("odometry.toml");
    std::fs::write(&path, scenario).unwrap();
    path
}

/// The plant node served from `node_start` and the master's run of `scenario` to 1 s: the exit code
/// and the master's and the node's standard error.
fn odometry_run(dir: &Path, scenario: &Path, node_start: &str) -> (Option<i32>, String) {
    let output = in_netns(&format!(
        "$M serve {plant} --ros2 --scenario scenarios/paper-abstsmc.toml --unit plant --start-time {node_start} --stop-time 1 --first-timeout 3000 & \
         $M run {path} --stop-time 1 --out {out}; r=$?; kill $! 2>/dev/null; wait $!; exit $r",
        plant = fmu("AuvPlant"),
        path = scenario.display(),
        out = dir.join("run").display()
    ));
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn an_odometry_stamped_off_the_grid_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // The plant node runs 5 ms ahead of the master's grid t_k = 0 + k·0.01.
    let scenario = odometry_scenario(dir.path(), "0.0");
    let (code, stderr) = odometry_run(dir.path(), &scenario, "0.005");
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains(
            "topic `/auv/odom`: a sample stamped 0.005 s where t = 0 s was due (lockstep)"
        ),
        "{stderr}"
    );
}

#[test]
fn an_odometry_stamped_for_the_previous_point_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // The master's grid is t_k = 0.01 + k·0.01, the node's one step behind (0 + k·0.01): at the
    // master's t_0 = 0.01 s the node's first odometry carries the stamp of t_{-1} = 0 s (sec 0,
    // nanosec 0), a stale sample.
    let scenario = odometry_scenario(dir.path(), "0.01");
    let (code, stderr) = odometry_run(dir.path(), &scenario, "0");
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains(
            "topic `/auv/odom`: a sample stamped 0 s where t = 0.01 s was due (lockstep)"
        ),
        "{stderr}"
    );
    // Refused at the first point: no row of the run's recorded after its header.
    let text = std::fs::read_to_string(dir.path().join("run/results.csv")).unwrap_or_default();
    assert!(text.lines().count() <= 1, "{text}");
}

/// `fmu-master ARGS…` (no DDS involved: these fail before any node is made).
fn master_fails(args: &[&str]) -> String {
    let output = Command::new(master())
        .args(args)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(!output.status.success());
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn a_ros2_unit_is_checked_like_any_unit() {
    let dir = tempfile::tempdir().unwrap();
    let plant_node =
        std::fs::read_to_string(root().join("scenarios/ros2/paper-abstsmc-plant-node.toml"))
            .unwrap()
            .replace("\"../../", &format!("\"{}/", root().display()));
    // A plant node declared with direct feedthrough closes a loop with the controller FMU's.
    let looped = dir.path().join("looped.toml");
    std::fs::write(
        &looped,
        plant_node.replace("feedthrough = false", "feedthrough = true"),
    )
    .unwrap();
    let stderr = master_fails(&["run", looped.to_str().unwrap()]);
    assert!(
        stderr.contains("algebraic loop through direct feedthrough: plant.thruster_cmd[8] => plant.nu[6] -> controller.nu[6]"),
        "{stderr}"
    );
    // A connection to a variable the node's bridge does not carry.
    let unknown = dir.path().join("unknown.toml");
    std::fs::write(
        &unknown,
        plant_node.replace(
            "\"plant.nu -> controller.nu\"",
            "\"plant.r -> controller.nu\"",
        ),
    )
    .unwrap();
    let stderr = master_fails(&["run", unknown.to_str().unwrap()]);
    assert!(
        stderr.contains("connections[1]") && stderr.contains("`r`"),
        "{stderr}"
    );
}

#[test]
fn a_bridge_that_does_not_fit_the_fmu_is_refused_before_any_node_is_made() {
    let plant = fmu("AuvPlant");
    let stderr = master_fails(&[
        "serve",
        &plant,
        "--ros2",
        "--bridge",
        "ros2/bridges/controller.toml",
        "--stop-time",
        "1",
        "--step",
        "0.01",
    ]);
    assert!(
        stderr.contains("error: ROS 2 node `auv_controller`: the bridge does not fit the FMU `AuvPlant`: `eta[1]` is Output, the bridge maps it as Input"),
        "{stderr}"
    );
    assert!(!stderr.contains("communication points"), "{stderr}");
    let stderr = master_fails(&["serve", &plant, "--ros2"]);
    assert!(stderr.contains("needs the run's times"), "{stderr}");
    let stderr = master_fails(&[
        "serve",
        &plant,
        "--ros2",
        "--scenario",
        "scenarios/paper-abstsmc.toml",
        "--unit",
        "controller",
    ]);
    assert!(
        stderr.contains("unit `controller` is another FMU"),
        "{stderr}"
    );
}

/// The controller-node scenario with absolute paths and `edit` applied to its text.
fn controller_node_scenario(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text =
        std::fs::read_to_string(root().join("scenarios/ros2/paper-abstsmc-controller-node.toml"))
            .unwrap()
            .replace("\"../../", &format!("\"{}/", root().display()));
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

#[test]
fn a_node_that_is_not_there_ends_the_run_before_it_starts() {
    let dir = tempfile::tempdir().unwrap();
    let path = controller_node_scenario(dir.path(), "alone.toml", |t| {
        t.replace("first_timeout = 20000", "first_timeout = 1500")
    });
    let output = in_netns(&format!(
        "$M run {} --out {}",
        path.display(),
        dir.path().join("run").display()
    ));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("ROS 2 unit `controller` (node `auv_controller`): topic `/model/bluerov2_heavy/joint/thruster1_joint/cmd_thrust`: no writer matched within 1.5s"),
        "{stderr}"
    );
}

#[test]
fn in_real_time_both_sides_report_their_lateness_and_the_loop_tracks() {
    let dir = tempfile::tempdir().unwrap();
    let path = controller_node_scenario(dir.path(), "realtime.toml", |t| {
        t.replace(
            "feedthrough = true ",
            "mode = \"realtime\"\nfeedthrough = true ",
        )
    });
    let out = dir.path().join("run");
    let output = in_netns(&format!(
        "$M serve {controller} --ros2 --bridge ros2/bridges/controller-state.toml \
           --scenario scenarios/paper-abstsmc.toml --unit controller --stop-time 3 --realtime & \
         $M run {path} --stop-time 3 --realtime --out {out}; r=$?; wait $! && exit $r",
        controller = fmu("AuvController"),
        path = path.display(),
        out = out.display()
    ));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    // Both the served node and the master paced 301 points and say how late they were (the figures
    // are the machine's; no bound on them here).
    assert_eq!(
        stderr
            .matches("real time: 301 communication points, lateness mean ")
            .count(),
        2,
        "{stderr}"
    );
    assert!(
        stderr.contains(
            "link `controller` (ROS 2 node `auv_controller`, Realtime): 3612 samples published"
        ),
        "{stderr}"
    );
    // The vehicle follows the spiral's start: the desired path is the controller's own eta_d in the
    // in-process run (the reference does not depend on the vehicle), the bound that of the lockstep
    // runs' tracking (tests/ros2/test_interop.py derives 0.15 m from the paper's errors).
    let reference = in_process(dir.path(), 3.0);
    let run = csv(&out.join("results.csv"));
    let col = |t: &(Vec<String>, Vec<Vec<String>>), name: &str| {
        t.0.iter().position(|c| c == name).unwrap()
    };
    for (k, (a, b)) in reference.1.iter().zip(&run.1).enumerate().skip(200) {
        let error: f64 = (1..=3)
            .map(|i| {
                let p: f64 = b[col(&run, &format!("plant.eta[{i}]"))].parse().unwrap();
                let d: f64 = a[col(&reference, &format!("controller.eta_d[{i}]"))]
                    .parse()
                    .unwrap();
                (p - d).powi(2)
            })
            .sum::<f64>()
            .sqrt();
        assert!(error < 0.15, "position error {error} m at row {k}");
    }
}
