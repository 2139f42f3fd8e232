//! DCP 1.0 master ↔ slave on loopback: the paper's closed loop (scenarios/paper-abstsmc.toml) with
//! one unit served as a DCP slave (`serve --dcp`, here its library `DcpServer` on a thread, or the
//! binary as a child process) gives the in-process results bit for bit in NRT; SRT runs paced; a
//! slave killed mid-run and a refused registration end the run with a clear message and the rows so
//! far kept.
//!
//! These need the AUV FMUs: `cargo run --release -p packaging` (which ./run-tests runs before the
//! tests) writes target/fmu/AuvPlant.fmu and AuvController.fmu; without them the tests fail and say so.
use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use cosim::fmu::Fmu;
use cosim::kind::UnitKinds;
use cosim::recorder::{CsvRecorder, MemoryRecorder};
use cosim::scenario::Overrides;
use cosim::simulation::{self, Simulation};
use dcp::slave::Outputs;
use dcp_fmi::dcp_slave::DcpServer;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn fmu(name: &str) -> PathBuf {
    let path = root().join("target/fmu").join(format!("{name}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: run `cargo run --release -p packaging` first",
        path.display()
    );
    path
}

/// An FMU served as a DCP slave on 127.0.0.1:0 by the library, on its own thread; its slave
/// description written to `dir/NAME.dcpx`.
struct Served {
    address: SocketAddr,
    description: PathBuf,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<dcp::slave::Counters>>,
}

impl Served {
    fn start(dir: &Path, name: &str, outputs: Outputs) -> Served {
        let server = DcpServer::bind(
            Fmu::load(&fmu(name)).unwrap(),
            "127.0.0.1:0".parse().unwrap(),
            false,
            outputs,
        )
        .unwrap()
        .quiet();
        let address = server.local_addr().unwrap();
        let description = dir.join(format!("{name}.dcpx"));
        std::fs::write(&description, server.description().to_xml()).unwrap();
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        let thread = std::thread::spawn(move || {
            let mut server = server;
            server.run(&flag, true).unwrap();
            server.counters().clone()
        });
        Served {
            address,
            description,
            stop,
            thread: Some(thread),
        }
    }

    /// Waits for the slave to finish its session (it was deregistered).
    fn finish(mut self) -> dcp::slave::Counters {
        self.thread.take().unwrap().join().unwrap()
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// A unit turned into a DCP unit: its name, the slave's address, the description, extra keys.
type DcpUnit<'a> = (&'a str, SocketAddr, &'a Path, &'a [(&'a str, toml::Value)]);

/// The paper scenario with absolute FMU paths, and `dcp` (if any) turned into a DCP unit.
fn scenario(dir: &Path, dcp: Option<DcpUnit>) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/paper-abstsmc.toml")).unwrap();
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    let units = table["units"].as_table_mut().unwrap();
    for (unit, name) in [("plant", "AuvPlant"), ("controller", "AuvController")] {
        units[unit].as_table_mut().unwrap().insert(
            "fmu".into(),
            fmu(name).to_string_lossy().into_owned().into(),
        );
    }
    if let Some((unit, peer, description, extra)) = dcp {
        let mut t = toml::Table::new();
        t.insert("peer".into(), peer.to_string().into());
        t.insert(
            "description".into(),
            description.to_string_lossy().into_owned().into(),
        );
        for (k, v) in extra {
            t.insert((*k).into(), v.clone());
        }
        let entry = units[unit].as_table_mut().unwrap();
        entry.remove("fmu");
        entry.insert("dcp".into(), toml::Value::Table(t));
    }
    let path = dir.join(format!("{}.toml", dcp.map_or("local", |d| d.0)));
    std::fs::write(&path, toml::to_string(&table).unwrap()).unwrap();
    path
}

fn run(path: &Path) -> MemoryRecorder {
    let loaded = simulation::load_with(
        path,
        Overrides::default(),
        &UnitKinds::new().with(dcp_fmi::Dcp),
    )
    .unwrap();
    let mut simulation = Simulation::new(loaded).unwrap();
    let mut recorder = MemoryRecorder::with_capacity(18_001);
    simulation.run(&mut recorder, None).unwrap();
    recorder
}

fn assert_identical(local: &MemoryRecorder, remote: &MemoryRecorder) {
    assert_eq!(local.columns, remote.columns);
    assert_eq!(local.time.len(), 18_001);
    assert_eq!(local.time.len(), remote.time.len());
    for (c, name) in local.columns.iter().enumerate() {
        for (k, (a, b)) in local.values[c].iter().zip(&remote.values[c]).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "{name} at t = {}: in process {a}, over DCP {b}",
                local.time[k]
            );
        }
    }
}

#[test]
fn the_paper_loop_with_the_controller_as_a_dcp_slave_is_identical() {
    let dir = tempfile::tempdir().unwrap();
    let local = run(&scenario(dir.path(), None));
    let served = Served::start(dir.path(), "AuvController", Outputs::BeforeStep);
    let path = scenario(
        dir.path(),
        Some((
            "controller",
            served.address,
            &served.description.clone(),
            &[("outputs", "before-step".into())],
        )),
    );
    let remote = run(&path);
    assert_identical(&local, &remote);
    let counters = served.finish();
    // 18 000 steps plus the one that gives the outputs at the stop time (feedthrough).
    assert_eq!(counters.steps, 18_001);
    assert_eq!(
        counters.dropped + counters.nacks_total() + counters.data_dropped,
        0
    );
}

#[test]
fn the_paper_loop_with_the_plant_as_a_dcp_slave_is_identical() {
    let dir = tempfile::tempdir().unwrap();
    let local = run(&scenario(dir.path(), None));
    let served = Served::start(dir.path(), "AuvPlant", Outputs::AfterStep);
    let path = scenario(
        dir.path(),
        Some(("plant", served.address, &served.description.clone(), &[])),
    );
    let remote = run(&path);
    assert_identical(&local, &remote);
    assert_eq!(served.finish().steps, 18_000);
}

#[test]
fn an_srt_run_is_paced_and_exchanges_data_every_step() {
    let dir = tempfile::tempdir().unwrap();
    let served = Served::start(dir.path(), "AuvController", Outputs::AfterStep);
    let path = scenario(
        dir.path(),
        Some((
            "controller",
            served.address,
            &served.description.clone(),
            &[("mode", "SRT".into())],
        )),
    );
    let loaded = simulation::load_with(
        &path,
        Overrides {
            stop_time: Some(1.0),
            ..Default::default()
        },
        &UnitKinds::new().with(dcp_fmi::Dcp),
    )
    .unwrap();
    let mut simulation = Simulation::new(loaded).unwrap();
    simulation.set_realtime(std::time::Duration::from_micros(100));
    let mut recorder = MemoryRecorder::with_capacity(101);
    let started = std::time::Instant::now();
    simulation.run(&mut recorder, None).unwrap();
    // Paced: 1 s of simulated time takes about 1 s (printed: the pacer's release times are tested on a
    // simulated clock in cosim::pacing).
    eprintln!(
        "1 s of SRT run took {:.3} s",
        started.elapsed().as_secs_f64()
    );
    assert_eq!(recorder.time.len(), 101);
    let pacing = simulation.pacing().unwrap();
    assert!(pacing.to_string().contains("lateness"), "{pacing}");
    eprintln!("{pacing}");
    let report = simulation.units()[0]
        .link_report()
        .or_else(|| simulation.units()[1].link_report())
        .unwrap();
    assert!(report.contains("DAT received"), "{report}");
    drop(simulation);
    let counters = served.finish();
    // The slave steps on its own clock, about once per 10 ms: printed, not asserted (wall-clock).
    eprintln!("SRT slave: {counters:?}");
    // Counted, not timed: one DAT with the controller's inputs at each of the 101 points t = 0 … 1 s,
    // each one taken.
    assert_eq!(counters.data_received, 101);
    assert_eq!(counters.data_dropped, 0);
    // The controller's commands went to the plant: thruster commands are not all zero.
    let column = recorder
        .columns
        .iter()
        .position(|c| c == "controller.thruster_cmd[1]")
        .unwrap();
    assert!(recorder.values[column].iter().any(|v| *v != 0.0));
}

/// `fmu-master serve FMU --dcp --bind 127.0.0.1:0 --description FILE` as a child process.
fn spawn_slave(fmu_path: &Path, description: &Path) -> (Child, SocketAddr) {
    spawn_serve(fmu_path, description, Stdio::null())
}

/// As [`spawn_slave`], its stderr going to `stderr`.
fn spawn_serve(fmu_path: &Path, description: &Path, stderr: Stdio) -> (Child, SocketAddr) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_fmu-master"))
        .arg("serve")
        .arg(fmu_path)
        .args(["--dcp", "--bind", "127.0.0.1:0", "--description"])
        .arg(description)
        .stdout(Stdio::piped())
        .stderr(stderr)
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let address = line
        .trim()
        .strip_prefix("listening on ")
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
        .parse()
        .unwrap();
    (child, address)
}

#[test]
fn a_slave_killed_mid_run_ends_the_run_with_a_clear_message_and_the_csv_kept() {
    let dir = tempfile::tempdir().unwrap();
    let description = dir.path().join("controller.dcpx");
    let (mut child, address) = spawn_slave(&fmu("AuvController"), &description);
    let path = scenario(
        dir.path(),
        Some((
            "controller",
            address,
            &description,
            &[("timeout", 300.into()), ("retries", 1.into())],
        )),
    );
    let loaded = simulation::load_with(
        &path,
        Overrides::default(),
        &UnitKinds::new().with(dcp_fmi::Dcp),
    )
    .unwrap();
    let mut simulation = Simulation::new(loaded).unwrap();
    let csv = dir.path().join("results.csv");
    let mut recorder = CsvRecorder::new(std::fs::File::create(&csv).unwrap());
    let mut killed = false;
    let mut kill = |k: usize, _n: usize| {
        if k >= 4096 && !killed {
            child.kill().unwrap();
            child.wait().unwrap();
            killed = true;
        }
    };
    let error = simulation
        .run(&mut recorder, Some(&mut kill))
        .unwrap_err()
        .to_string();
    assert!(killed);
    assert!(
        error.contains("controller") && (error.contains("gone") || error.contains("no response")),
        "{error}"
    );
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
    assert!((4097..18_001).contains(&rows), "{rows} rows kept");
}

#[test]
fn a_slave_refusing_registration_names_the_error_code() {
    let dir = tempfile::tempdir().unwrap();
    let served = Served::start(dir.path(), "AuvPlant", Outputs::AfterStep);
    // The description of another slave: its uuid differs.
    let text = std::fs::read_to_string(&served.description).unwrap();
    let uuid = dcp::description::SlaveDescription::from_xml(&text)
        .unwrap()
        .uuid;
    let wrong = text.replace(
        &dcp::description::uuid_text(&uuid),
        "00000000-0000-0000-0000-000000000001",
    );
    let description = dir.path().join("other.dcpx");
    std::fs::write(&description, wrong).unwrap();
    let path = scenario(
        dir.path(),
        Some(("plant", served.address, &description, &[])),
    );
    let loaded = simulation::load_with(
        &path,
        Overrides::default(),
        &UnitKinds::new().with(dcp_fmi::Dcp),
    )
    .unwrap();
    let error = Simulation::new(loaded).err().unwrap().to_string();
    assert!(
        error.contains("STC_register") && error.contains("INVALID_UUID"),
        "{error}"
    );
}

#[test]
fn dcp_description_describes_the_fmu_interface() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c.dcpx");
    let status = Command::new(env!("CARGO_BIN_EXE_fmu-master"))
        .arg("dcp-description")
        .arg(fmu("AuvController"))
        .args(["--bind", "127.0.0.1:40000", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let d = dcp::description::SlaveDescription::from_xml(&std::fs::read_to_string(&out).unwrap())
        .unwrap();
    let model = Fmu::load(&fmu("AuvController")).unwrap();
    let model = model.model_description();
    use dcp::description::Causality as C;
    let count = |c: C| d.variables.iter().filter(|v| v.causality == c).count();
    let fmi_count = |c: model_description::Causality| {
        model
            .model_variables
            .iter()
            .filter(|v| v.causality == c)
            .count()
    };
    assert_eq!(
        count(C::Input),
        fmi_count(model_description::Causality::Input)
    );
    assert_eq!(
        count(C::Output),
        fmi_count(model_description::Causality::Output)
    );
    assert_eq!(d.control_port, Some(40000));
    // Value references are ModelVariables indices; the controller's outputs depend on eta and nu.
    let eta1 = d.variable("eta[1]").unwrap();
    assert_eq!(
        model.model_variables[eta1.value_reference as usize - 1].name,
        "eta[1]"
    );
    let cmd = d.variable("thruster_cmd[1]").unwrap();
    assert!(cmd.depends_on.contains(&eta1.value_reference));
    assert_eq!(
        d.variable("controller").unwrap().data_type,
        dcp::DataType::Int32
    );
}

/// `serve --dcp` stopped by SIGTERM or SIGINT (Ctrl-C) still prints its counters and exits cleanly.
#[test]
fn serve_dcp_prints_its_counters_on_sigterm_and_sigint() {
    let dir = tempfile::tempdir().unwrap();
    for signal in ["TERM", "INT"] {
        let (child, address) = spawn_serve(
            &fmu("AuvPlant"),
            &dir.path().join("plant.dcpx"),
            Stdio::piped(),
        );
        // A datagram that is no PDU (dropped), then a STC_register with a wrong uuid: its RSP_nack
        // says that both were handled, so the counters have something to say.
        let socket = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
        socket
            .set_read_timeout(Some(std::time::Duration::from_secs(10)))
            .unwrap();
        socket.send_to(&[0xFF], address).unwrap();
        let register = dcp::Pdu::StcRegister {
            seq: 0,
            receiver: 1,
            state_id: 0,
            slave_uuid: [0; 16],
            op_mode: dcp::OpMode::Nrt as u8,
            major_version: 1,
            minor_version: 0,
        };
        socket.send_to(&register.to_bytes(), address).unwrap();
        let mut buffer = [0u8; 64];
        let n = socket.recv(&mut buffer).unwrap();
        assert!(matches!(
            dcp::Pdu::decode(&buffer[..n]),
            Ok(dcp::Pdu::RspNack { error_code, .. }) if error_code == dcp::ErrorCode::InvalidUuid as u16
        ));
        let status = Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(status.success());
        let output = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            output.status.success(),
            "SIG{signal}: {:?} {stderr}",
            output.status
        );
        assert!(
            stderr.contains(
                "serve --dcp: 2 datagrams, 0 sessions, 0 steps, 1 dropped, 1 RSP_nack (1 INVALID_UUID), 0 DAT received"
            ),
            "SIG{signal}: {stderr}"
        );
    }
}
