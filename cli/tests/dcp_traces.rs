//! Recorded DCP sessions with the Modelica Association's DCPLib (commit 39e16f03), replayed: the
//! fixtures in tests/fixtures/dcp/ (format and provenance in its README.md) are loopback captures
//! of (a) DCPLib's master driving `fmu-master serve target/fmu/AuvPlant.fmu --dcp` through a whole
//! NRT session, and (b) `fmu-master run` with a `[units.sine.dcp]` unit driving DCPLib's example
//! slave (built for NRT) to the end. Each test plays DCPLib's side of its trace against our engine
//! or master and checks our side byte for byte. CI cannot build DCPLib; these hold what it did.
//!
//! Fields that legitimately differ from the recording, each checked for what it must be instead:
//! - (a) the slave uuid in STC_register: the served FMU's (a hash of its interface), taken from the
//!   trace so that the session, not the FMU's identity, is under test;
//! - (b) the two UDP ports of the replay (both OS-assigned): the port in
//!   CFG_target_network_information (the master's socket, checked against the port its datagrams
//!   come from) and in CFG_source_network_information (the slave's data port: the peer's).
//!
//! (a) needs target/fmu/AuvPlant.fmu (`cargo run --release -p packaging`, as ./run-tests does).

use std::net::{SocketAddr, SocketAddrV4, UdpSocket};
use std::path::{Path, PathBuf};
use std::time::Duration;

use cosim::fmu::Fmu;
use cosim::kind::UnitKinds;
use cosim::recorder::MemoryRecorder;
use cosim::scenario::Overrides;
use cosim::simulation::{self, Simulation};
use dcp::pdu::PduType;
use dcp::slave::{Outputs, Slave};
use dcp_fmi::dcp_slave::{describe, slave_config, FmuModel};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/dcp")
        .join(name)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Direction {
    MasterToSlave,
    SlaveToMaster,
}

struct Trace {
    master: SocketAddrV4,
    slave: SocketAddrV4,
    datagrams: Vec<(Direction, Vec<u8>)>,
}

/// Reads a trace; a malformed line names the file and line.
fn read_trace(name: &str) -> Trace {
    let path = fixture(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (mut master, mut slave, mut datagrams) = (None, None, Vec::new());
    for (n, line) in text.lines().enumerate() {
        let at = || format!("{}:{}", path.display(), n + 1);
        if let Some(comment) = line.strip_prefix('#') {
            let mut words = comment.split_whitespace();
            match (words.next(), words.next()) {
                (Some("master"), Some(a)) => {
                    master = Some(a.parse().unwrap_or_else(|e| panic!("{}: {e}", at())))
                }
                (Some("slave"), Some(a)) => {
                    slave = Some(a.parse().unwrap_or_else(|e| panic!("{}: {e}", at())))
                }
                _ => {}
            }
            continue;
        }
        let (direction, hex) = line
            .split_once(' ')
            .unwrap_or_else(|| panic!("{}: no bytes", at()));
        let direction = match direction {
            "M>S" => Direction::MasterToSlave,
            "S>M" => Direction::SlaveToMaster,
            other => panic!("{}: direction `{other}`", at()),
        };
        let bytes = hex
            .split_whitespace()
            .map(|b| u8::from_str_radix(b, 16).unwrap_or_else(|_| panic!("{}: `{b}`", at())))
            .collect();
        datagrams.push((direction, bytes));
    }
    Trace {
        master: master.expect("a `# master` line"),
        slave: slave.expect("a `# slave` line"),
        datagrams,
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn count(trace: &Trace, kind: PduType) -> usize {
    trace
        .datagrams
        .iter()
        .filter(|(d, b)| *d == Direction::MasterToSlave && b.first() == Some(&(kind as u8)))
        .count()
}

/// (a) DCPLib's master, its requests and inputs replayed into our slave engine with the plant FMU
/// behind it: every response, notification and output datagram is the recorded one.
#[test]
fn dcplib_master_driving_serve_dcp_replays_byte_for_byte() {
    let trace = read_trace("dcplib-master-serve-dcp-plant.trace");
    let fmu_path = root().join("target/fmu/AuvPlant.fmu");
    assert!(
        fmu_path.is_file(),
        "{} is missing: run `cargo run --release -p packaging` first",
        fmu_path.display()
    );
    let fmu = Fmu::load(&fmu_path).unwrap();
    let description = describe(fmu.model_description(), Some(SocketAddr::V4(trace.slave)));
    let mut config = slave_config(&description, trace.slave.port(), Outputs::AfterStep);
    let register = &trace.datagrams[0].1;
    assert_eq!(
        register[0],
        PduType::StcRegister as u8,
        "the session starts with STC_register"
    );
    config.uuid.copy_from_slice(&register[5..21]);
    let mut slave = Slave::new(config);
    let mut model = FmuModel::new(fmu, &description, false);
    let master = SocketAddr::V4(trace.master);
    let mut ours = Vec::new();
    for (direction, bytes) in &trace.datagrams {
        if *direction == Direction::MasterToSlave {
            for out in slave.handle(bytes, master, &mut model) {
                assert_eq!(out.to, master, "every datagram goes to DCPLib's master");
                ours.push(out.bytes);
            }
        }
    }
    let recorded: Vec<&Vec<u8>> = trace
        .datagrams
        .iter()
        .filter(|(d, _)| *d == Direction::SlaveToMaster)
        .map(|(_, b)| b)
        .collect();
    for (i, (a, b)) in ours.iter().zip(&recorded).enumerate() {
        assert_eq!(hex(a), hex(b), "slave datagram {i}: ours, then recorded");
    }
    assert_eq!(ours.len(), recorded.len(), "slave datagrams");
    // A whole session: registered, stepped, stopped, deregistered.
    let steps = count(&trace, PduType::StcDoStep);
    assert!(steps >= 100, "{steps} steps");
    assert_eq!(slave.counters.steps as usize, steps);
    assert_eq!(slave.state(), dcp::State::Alive);
    assert_eq!(slave.counters.nacks_total() + slave.counters.dropped, 0);
}

/// (b) DCPLib's slave replayed from its recording against `fmu-master run`: the master's every
/// request and input datagram is the recorded one (but for the two ports, see the module doc), and
/// the outputs it records are DCPLib's rule y = sin(k + a) for the step k that produced them.
#[test]
fn fmu_master_driving_dcplib_slave_replays_byte_for_byte() {
    let trace = read_trace("fmu-master-run-dcplib-slave.trace");
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    socket
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    let peer = socket.local_addr().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("sine.toml");
    let a = 0.25;
    std::fs::write(
        &scenario,
        format!(
            "stop_time = 2.0\nstep = 0.01\nrecord = [\"sine.y\", \"sine.a\"]\n\n[units.sine.dcp]\npeer = \"{peer}\"\ndescription = \"{}\"\n\n[units.sine.start]\na = {a:?}\n",
            fixture("dcplib-nrt-slave.dcpx").display()
        ),
    )
    .unwrap();
    let datagrams = trace.datagrams.clone();
    let replay = std::thread::spawn(move || {
        let mut master: Option<SocketAddr> = None;
        let mut buffer = [0u8; 2048];
        for (i, (direction, recorded)) in datagrams.iter().enumerate() {
            match direction {
                Direction::SlaveToMaster => {
                    socket
                        .send_to(recorded, master.expect("the master spoke first"))
                        .unwrap();
                }
                Direction::MasterToSlave => {
                    let (n, from) = socket
                        .recv_from(&mut buffer)
                        .unwrap_or_else(|e| panic!("datagram {i} ({}): {e}", hex(recorded)));
                    let from = *master.get_or_insert(from);
                    let mut ours = buffer[..n].to_vec();
                    let mut expected = recorded.clone();
                    if ours.len() == 13 && ours[0] == expected[0] {
                        // UDP/IPv4 network information (Tables 83, 84, 133): port at bytes 7–8.
                        let port = u16::from_le_bytes([ours[7], ours[8]]);
                        if ours[0] == PduType::CfgTargetNetworkInformation as u8 {
                            assert_eq!(port, from.port(), "the master's own port");
                        } else if ours[0] == PduType::CfgSourceNetworkInformation as u8 {
                            assert_eq!(port, peer.port(), "the slave's data port");
                        }
                        if ours[0] == PduType::CfgTargetNetworkInformation as u8
                            || ours[0] == PduType::CfgSourceNetworkInformation as u8
                        {
                            ours[7..9].fill(0);
                            expected[7..9].fill(0);
                        }
                    }
                    assert_eq!(
                        hex(&ours),
                        hex(&expected),
                        "master datagram {i}: ours, then recorded"
                    );
                }
            }
        }
    });
    let kinds = UnitKinds::new().with(dcp_fmi::Dcp);
    let loaded = simulation::load_with(&scenario, Overrides::default(), &kinds).unwrap();
    let mut simulation = Simulation::new(loaded).unwrap();
    let mut recorder = MemoryRecorder::with_capacity(201);
    simulation.run(&mut recorder, None).unwrap();
    drop(simulation);
    replay.join().expect("the replay saw the recorded session");
    // DCPLib's example slave: y = sin(currentStep + a), computed in each step before its step count
    // advances, and at initialisation with currentStep = 0. After the step from t_k its outputs are
    // those at t_(k+1) (the spec's reading), so row k + 1 holds sin(k + a) and row 0 sin(a).
    let y = recorder.columns.iter().position(|c| c == "sine.y").unwrap();
    assert_eq!(recorder.time.len(), 201);
    for (row, value) in recorder.values[y].iter().enumerate() {
        let k = row.saturating_sub(1) as f64;
        assert_eq!(
            value.to_bits(),
            (k + a).sin().to_bits(),
            "sine.y at row {row}"
        );
    }
    assert_eq!(count(&trace, PduType::StcDoStep), 200);
}
