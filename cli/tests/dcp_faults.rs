//! The DCP master against a faulty link: a slave (the `dcp` crate's engine with a small model, on
//! loopback) whose every datagram to the master is preceded by garbage — an unknown type, a truncated
//! RSP_ack, a response with another sequence, a notification from another sender, a DAT with another
//! data_id — and followed by a duplicate. The master discards and counts all of it and the run gives
//! the same rows as over a clean link; a slave whose model fails ends the run with its error code; a
//! slave that answers nothing ends it after the retries. Each test is bounded by short timeouts.

use std::net::{SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use cosim::kind::UnitKinds;
use cosim::recorder::MemoryRecorder;
use cosim::scenario::Overrides;
use cosim::simulation::{self, Simulation};
use dcp::description::{Causality, SlaveDescription, Variable};
use dcp::slave::{Model, Slave, Value};
use dcp::time::Resolution;
use dcp::{DataType, OpMode};

/// y(t_{k+1}) = y(t_k) + h · gain · u: an integrator; fails at step `fail_at` if set.
struct Integrator {
    y: f64,
    u: f64,
    gain: f64,
    steps: u64,
    fail_at: Option<u64>,
}

impl Model for Integrator {
    fn configure(&mut self, parameters: &[(u64, Value)]) -> Result<(), String> {
        for (_, value) in parameters {
            if let Value::Integer(g) = value {
                self.gain = *g as f64;
            }
        }
        Ok(())
    }
    fn initialize(&mut self, _: &[u64], values: &[f64]) -> Result<(), String> {
        self.u = values[0];
        self.y = 0.0;
        Ok(())
    }
    fn set_inputs(&mut self, _: &[u64], values: &[f64]) -> Result<(), String> {
        self.u = values[0];
        Ok(())
    }
    fn get_outputs(&mut self, _: &[u64], values: &mut [f64]) -> Result<(), String> {
        values[0] = self.y;
        Ok(())
    }
    fn run(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), String> {
        self.steps += 1;
        if Some(self.steps) == self.fail_at {
            return Err("the integrator overflowed".into());
        }
        self.y += step * self.gain * self.u;
        Ok(())
    }
    fn stop(&mut self) {}
}

fn description(port: u16) -> SlaveDescription {
    let variable = |name: &str, vr, causality, data_type, start: &str| Variable {
        name: name.into(),
        value_reference: vr,
        description: None,
        causality,
        data_type,
        start: Some(start.into()),
        depends_on: Vec::new(),
    };
    SlaveDescription {
        name: "integrator".into(),
        uuid: [0x42; 16],
        description: None,
        generation_tool: None,
        op_modes: vec![OpMode::Nrt],
        resolution: Resolution {
            numerator: 1,
            denominator: 1000,
        },
        resolution_fixed: false,
        control_host: Some("127.0.0.1".into()),
        control_port: Some(port),
        data_port: Some(port),
        variables: vec![
            variable("u", 1, Causality::Input, DataType::Float64, "0.0"),
            variable("y", 2, Causality::Output, DataType::Float64, "0.0"),
            variable("gain", 3, Causality::Parameter, DataType::Int32, "1"),
        ],
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Link {
    Clean,
    Noisy,
    /// Receives, never answers.
    Silent,
}

struct FakeSlave {
    address: SocketAddr,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<dcp::slave::Counters>>,
}

impl FakeSlave {
    fn start(link: Link, fail_at: Option<u64>) -> (FakeSlave, SlaveDescription) {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        socket
            .set_read_timeout(Some(Duration::from_millis(20)))
            .unwrap();
        let address = socket.local_addr().unwrap();
        let description = description(address.port());
        let config = dcp_fmi::dcp_slave::slave_config(
            &description,
            address.port(),
            dcp::slave::Outputs::AfterStep,
        );
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        let thread = std::thread::spawn(move || {
            let mut slave = Slave::new(config);
            let mut model = Integrator {
                y: 0.0,
                u: 0.0,
                gain: 1.0,
                steps: 0,
                fail_at,
            };
            let mut buffer = vec![0u8; 70_000];
            while !flag.load(Ordering::Relaxed) {
                let Ok((n, from)) = socket.recv_from(&mut buffer) else {
                    continue;
                };
                let out = slave.handle(&buffer[..n], from, &mut model);
                if link == Link::Silent {
                    continue;
                }
                for o in out {
                    if link == Link::Noisy {
                        for garbage in [
                            vec![0x55, 1, 2, 3],                            // unknown type
                            vec![0xB0, 1, 0],                               // truncated RSP_ack
                            vec![0xB0, 0xFF, 0x7F, 1], // RSP_ack of another request
                            vec![0xE0, 9, 0x0B],       // NTF from another sender
                            vec![0xF0, 0, 0, 9, 0, 0, 0, 0, 0, 0, 0, 0, 0], // DAT, another data_id
                            vec![0xF0, 0, 0, 2, 0, 1, 2, 3], // DAT, short payload
                        ] {
                            socket.send_to(&garbage, o.to).unwrap();
                        }
                    }
                    socket.send_to(&o.bytes, o.to).unwrap();
                    if link == Link::Noisy {
                        socket.send_to(&o.bytes, o.to).unwrap();
                    }
                }
            }
            slave.counters.clone()
        });
        (
            FakeSlave {
                address,
                stop,
                thread: Some(thread),
            },
            description,
        )
    }

    fn finish(mut self) -> dcp::slave::Counters {
        self.stop.store(true, Ordering::Relaxed);
        self.thread.take().unwrap().join().unwrap()
    }
}

impl Drop for FakeSlave {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

fn scenario(dir: &Path, slave: &FakeSlave, description: &SlaveDescription) -> PathBuf {
    let dcpx = dir.join("integrator.dcpx");
    std::fs::write(&dcpx, description.to_xml()).unwrap();
    let text = format!(
        r#"
start_time = 0.0
stop_time = 0.5
step = 0.001
record = ["rig.y"]

[units.rig.dcp]
peer = "{}"
description = "{}"
timeout = 200
retries = 1

[units.rig.parameters]
gain = 3

[units.rig.start]
u = 2.0
"#,
        slave.address,
        dcpx.display()
    );
    let path = dir.join("rig.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run(path: &Path) -> (Result<(), String>, MemoryRecorder, String) {
    let loaded = simulation::load_with(
        path,
        Overrides::default(),
        &UnitKinds::new().with(dcp_fmi::Dcp),
    )
    .unwrap();
    let mut simulation = match Simulation::new(loaded) {
        Ok(s) => s,
        Err(e) => {
            return (
                Err(e.to_string()),
                MemoryRecorder::with_capacity(0),
                String::new(),
            )
        }
    };
    let mut recorder = MemoryRecorder::with_capacity(501);
    let outcome = simulation
        .run(&mut recorder, None)
        .map(|_| ())
        .map_err(|e| e.to_string());
    let report = simulation.units()[0].link_report().unwrap();
    (outcome, recorder, report)
}

#[test]
fn garbage_and_duplicates_from_the_slave_are_discarded_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    let (clean, description) = FakeSlave::start(Link::Clean, None);
    let (outcome, reference, _) = run(&scenario(dir.path(), &clean, &description));
    outcome.unwrap();
    clean.finish();
    // y at t_k = k · h · gain · u = k · 0.001 · 3 · 2 (accumulated in f64 as the model does).
    let mut y = 0.0;
    for (k, value) in reference.values[0].iter().enumerate() {
        assert_eq!(value.to_bits(), f64::to_bits(y), "y at step {k}");
        y += 0.001 * 3.0 * 2.0;
    }
    assert_eq!(reference.time.len(), 501);

    let (noisy, description) = FakeSlave::start(Link::Noisy, None);
    let (outcome, rows, report) = run(&scenario(dir.path(), &noisy, &description));
    outcome.unwrap();
    assert_eq!(rows.values, reference.values);
    let counters = noisy.finish();
    assert_eq!(counters.steps, 500, "no step executed twice");
    // Every discarded PDU is counted: the report names both kinds.
    let count = |what: &str| -> u64 {
        let at = report
            .find(what)
            .unwrap_or_else(|| panic!("{what} in {report}"));
        report[..at]
            .trim_end()
            .rsplit(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!(count("stale/duplicate discarded") > 1000, "{report}");
    assert!(count("rejected") > 1000, "{report}");
}

#[test]
fn a_failing_slave_model_ends_the_run_with_the_error_code_and_keeps_the_rows() {
    let dir = tempfile::tempdir().unwrap();
    let (slave, description) = FakeSlave::start(Link::Clean, Some(100));
    let (outcome, rows, _) = run(&scenario(dir.path(), &slave, &description));
    let error = outcome.unwrap_err();
    assert!(
        error.contains("ERRORHANDLING") && error.contains("PROTOCOL_ERROR_GENERIC"),
        "{error}"
    );
    assert_eq!(
        rows.time.len(),
        100,
        "the rows before the failed step are kept"
    );
}

#[test]
fn a_silent_slave_fails_registration_after_the_retries() {
    let dir = tempfile::tempdir().unwrap();
    let (slave, description) = FakeSlave::start(Link::Silent, None);
    let started = std::time::Instant::now();
    let (outcome, _, _) = run(&scenario(dir.path(), &slave, &description));
    let error = outcome.unwrap_err();
    assert!(
        error.contains("no response to STC_register") && error.contains("2 attempts"),
        "{error}"
    );
    // 2 attempts × 200 ms: printed, not asserted (a benchmark figure, not a test).
    eprintln!("registration given up after {:?}", started.elapsed());
    let counters = slave.finish();
    // Exactly the two STC_register datagrams reached the slave, and nothing after them.
    assert_eq!(counters.datagrams, 2);
    // The resent register was recognised as a repeat (INVALID_SEQUENCE_ID, not executed twice).
    assert_eq!(counters.sessions, 1);
}
