//! The master's side of a `[units.NAME.serial]` unit against a scripted peer, over a pseudo-terminal
//! (the serial-device path: termios, `serialport`) and over TCP (the path QEMU's `-serial tcp:`
//! offers): lockstep values, and each fault of the stream ending the run with an error that names
//! the unit and the time. The peer answers by hilp's reference encoder (`hilp::protocol`) and frames
//! by `pil_frame`; its outputs are 2 × its inputs, so every expected value is known by hand.

use std::io::{Read, Write};
use std::net::TcpListener;
use std::os::fd::OwnedFd;
use std::path::Path;
use std::thread;

use cosim::scenario::Scenario;
use hilp::protocol::{self, MessageType};
use hilp::{RemoteError, RemoteUnit};
use pil::{SerialSpec, StreamLink};
use pil_frame::Decoder;

const UNIT: &str = "board";

/// What the peer does at the `at`-th STEP_REQUEST (1-based).
#[derive(Clone, Copy, PartialEq)]
enum Fault {
    None,
    /// Flips one bit of the reply's frame.
    CorruptReply {
        at: u32,
    },
    /// Sends a boot announcement instead of the reply (the board restarted).
    Reset {
        at: u32,
    },
    /// Stops answering.
    Silent {
        at: u32,
    },
    /// Answers ERROR.
    Error {
        at: u32,
    },
}

fn frame(payload: &[u8]) -> Vec<u8> {
    let mut out = vec![0; pil_frame::encoded_len(payload.len())];
    let n = pil_frame::encode(payload, &mut out).unwrap();
    out.truncate(n);
    out
}

/// Serves one session on `port`: a boot announcement and a partial frame first (what a master that
/// connects mid-stream sees), then INIT, STEP_REQUESTs and TERMINATE, outputs = 2 × inputs.
fn peer(mut port: impl Read + Write, fault: Fault) {
    let mut start = frame(b"BOOTscripted peer");
    start.splice(0..0, [0x37, 0x42, 0x00]); // the tail of a frame cut by connecting
    port.write_all(&start).unwrap();
    let mut decoder = Decoder::new();
    let mut byte = [0u8; 1];
    let mut steps = 0;
    let mut reply = Vec::new();
    loop {
        if port.read(&mut byte).unwrap_or(0) == 0 {
            return;
        }
        let Some(Ok(_)) = decoder.push(byte[0]) else {
            continue;
        };
        let message = decoder.payload().to_vec();
        let header = protocol::decode_header(&message).expect("a valid request");
        let mut values = vec![0.0; header.count as usize];
        match header.kind {
            MessageType::Init => {
                let init = protocol::decode_init(&message, header).unwrap();
                let doubled: Vec<f64> = init.inputs.iter().map(|u| 2.0 * u).collect();
                protocol::encode(
                    &mut reply,
                    MessageType::InitAck,
                    header.sequence,
                    header.time,
                    header.step,
                    &doubled,
                );
            }
            MessageType::StepRequest => {
                steps += 1;
                protocol::read_values(&message, &mut values);
                let doubled: Vec<f64> = values.iter().map(|u| 2.0 * u).collect();
                protocol::encode(
                    &mut reply,
                    MessageType::StepReply,
                    header.sequence,
                    header.time,
                    header.step,
                    &doubled,
                );
                match fault {
                    Fault::Silent { at } if steps >= at => continue,
                    Fault::Reset { at } if steps == at => {
                        port.write_all(&frame(b"BOOTscripted peer, again")).unwrap();
                        continue;
                    }
                    Fault::Error { at } if steps == at => {
                        protocol::encode_error(
                            &mut reply,
                            header.sequence,
                            header.time,
                            "parameter `k` cannot be held",
                        );
                    }
                    Fault::CorruptReply { at } if steps == at => {
                        let mut bad = frame(&reply);
                        bad[45] ^= 0x10;
                        port.write_all(&bad).unwrap();
                        continue;
                    }
                    _ => {}
                }
            }
            MessageType::Terminate => {
                protocol::encode(
                    &mut reply,
                    MessageType::TerminateAck,
                    header.sequence,
                    header.time,
                    0.0,
                    &[],
                );
                port.write_all(&frame(&reply)).unwrap();
                // Stay until the unit closes its end: closing a pseudo-terminal's master side at once
                // would hang up the line before the unit has read the reply.
                continue;
            }
            other => panic!("the master sent {other:?}"),
        }
        port.write_all(&frame(&reply)).unwrap();
    }
}

fn spec(endpoint: &str) -> SerialSpec {
    let text = format!(
        "stop_time = 1.0\nstep = 0.1\n[units.{UNIT}]\n[units.{UNIT}.parameters]\nk = 2.0\n\
         [units.{UNIT}.serial]\n{endpoint}\ninputs = [\"u\"]\noutputs = [\"y\"]\nfeedthrough = true\n\
         timeout = 1500\ninit_timeout = 5000\n"
    );
    let scenario = Scenario::parse(Path::new("serial.toml"), &text).expect("the scenario");
    SerialSpec::from_scenario(&scenario, UNIT, &scenario.file.units[UNIT]).expect("the unit")
}

/// Runs 10 feedthrough steps with u(t_k) = t_k + 1: the outputs read, then the error that ended the
/// run (if one did) and the unit.
fn run(unit: &mut RemoteUnit<StreamLink>) -> (Vec<f64>, Option<RemoteError>) {
    let (input, output) = (1, 2); // value references: parameter k, input u, output y
    unit.setup_experiment(None, 0.0, Some(1.0));
    unit.enter_initialization_mode();
    unit.set_real(&[input], &[1.0]).unwrap();
    let mut y = [0.0];
    let mut seen = Vec::new();
    if let Err(e) = unit.get_real(&[output], &mut y) {
        return (seen, Some(e));
    }
    seen.push(y[0]);
    unit.exit_initialization_mode().unwrap();
    for k in 0..10 {
        let t = k as f64 * 0.1;
        unit.communication_point(t, 0.1);
        unit.set_real(&[input], &[t + 1.0]).unwrap();
        if let Err(e) = unit.get_real(&[output], &mut y) {
            return (seen, Some(e));
        }
        seen.push(y[0]);
        unit.do_step(t, 0.1).unwrap();
    }
    (seen, unit.terminate().err())
}

fn expected(points: usize) -> Vec<f64> {
    let mut y = vec![2.0];
    y.extend((0..points).map(|k| 2.0 * (k as f64 * 0.1 + 1.0)));
    y
}

/// A pseudo-terminal: the peer on the master side, the unit opens the slave as its device.
fn over_pty(fault: Fault) -> (Vec<f64>, Option<RemoteError>, Option<String>) {
    let pty = nix::pty::openpty(None, None).expect("a pseudo-terminal");
    // Raw before the peer writes anything: a new pseudo-terminal is in canonical mode with echo, and
    // bytes that arrive before the unit has opened the device and made it raw would be echoed back to
    // the peer as requests (a race the loaded machine lost).
    let mut attributes = nix::sys::termios::tcgetattr(&pty.slave).expect("the slave's termios");
    nix::sys::termios::cfmakeraw(&mut attributes);
    nix::sys::termios::tcsetattr(&pty.slave, nix::sys::termios::SetArg::TCSANOW, &attributes)
        .expect("the slave in raw mode");
    let path = nix::unistd::ttyname(&pty.slave).expect("the slave's path");
    let master: OwnedFd = pty.master;
    let peer_side = thread::spawn(move || peer(std::fs::File::from(master), fault));
    let spec = spec(&format!("device = \"{}\"\nbaud = 115200", path.display()));
    let mut unit = spec.connect(0.1).expect("the device opens");
    drop(pty.slave);
    let (seen, error) = run(&mut unit);
    let boot = unit.link().boot_announcement().map(str::to_owned);
    drop(unit);
    if fault == Fault::None {
        peer_side.join().unwrap();
    }
    (seen, error, boot)
}

#[test]
fn lockstep_over_a_pseudo_terminal() {
    let (seen, error, boot) = over_pty(Fault::None);
    assert!(error.is_none(), "{error:?}");
    assert_eq!(seen, expected(10));
    // The announcement before the session is shown and kept, the cut frame before it skipped.
    assert_eq!(boot.as_deref(), Some("scripted peer"));
}

#[test]
fn lockstep_over_tcp() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let address = listener.local_addr().unwrap();
    let peer_side = thread::spawn(move || peer(listener.accept().unwrap().0, Fault::None));
    let mut unit = spec(&format!("tcp = \"{address}\"")).connect(0.1).unwrap();
    let (seen, error) = run(&mut unit);
    assert!(error.is_none(), "{error:?}");
    assert_eq!(seen, expected(10));
    let stats = unit.stats();
    assert_eq!(
        (stats.requests, stats.replies, stats.rejected_total()),
        (12, 12, 0)
    );
    drop(unit); // the peer serves until the unit closes its end
    peer_side.join().unwrap();
}

/// The error that ended the run, with the values read before it.
fn faulty(fault: Fault) -> (Vec<f64>, String, RemoteError) {
    let (seen, error, _) = over_pty(fault);
    let error = error.expect("the fault ends the run");
    (seen, error.to_string(), error)
}

#[test]
fn a_corrupt_frame_ends_the_run_naming_unit_and_time() {
    let (seen, text, error) = faulty(Fault::CorruptReply { at: 4 });
    assert_eq!(seen, expected(3), "the values before the fault are kept");
    assert!(
        matches!(error, RemoteError::Link { time, .. } if time == 0.30000000000000004 || time == 0.3),
        "{text}"
    );
    assert!(
        text.contains("unit `board`") && text.contains("at t = 0.3") && text.contains("CRC-32"),
        "{text}"
    );
}

#[test]
fn a_board_reset_mid_run_ends_it_naming_unit_and_time() {
    let (seen, text, error) = faulty(Fault::Reset { at: 2 });
    assert_eq!(seen, expected(1));
    assert!(matches!(error, RemoteError::Link { .. }), "{text}");
    assert!(
        text.contains("unit `board`")
            && text.contains("at t = 0.1 s")
            && text.contains("restarted")
            && text.contains("scripted peer, again"),
        "{text}"
    );
}

#[test]
fn a_silent_board_times_out_naming_unit_and_time() {
    let (seen, text, error) = faulty(Fault::Silent { at: 6 });
    assert_eq!(seen, expected(5));
    assert!(matches!(error, RemoteError::Timeout { .. }), "{text}");
    assert!(
        text.contains("unit `board`")
            && text.contains("at t = 0.5 s")
            && text.contains("within 1500 ms"),
        "{text}"
    );
}

#[test]
fn an_error_of_the_board_is_relayed() {
    let (seen, text, error) = faulty(Fault::Error { at: 1 });
    assert_eq!(seen, expected(0));
    assert!(matches!(error, RemoteError::Peer { .. }), "{text}");
    assert!(
        text.contains("unit `board`") && text.contains("parameter `k` cannot be held"),
        "{text}"
    );
}

#[test]
fn the_table_is_validated() {
    let bad = [
        ("", "exactly one of device"),
        (
            "device = \"/dev/ttyACM0\"\ntcp = \"127.0.0.1:5555\"",
            "exactly one of device",
        ),
        ("tcp = \"127.0.0.1\"", "is not host:port"),
        ("tcp = \"127.0.0.1:0\"", "is not host:port"),
        (
            "tcp = \"127.0.0.1:5555\"\nbaud = 9600",
            "is for a serial device",
        ),
        ("device = \"/dev/ttyACM0\"\nbaud = 0", "must be > 0"),
        ("device = \"/dev/ttyACM0\"\nparity = \"even\"", "parity"),
    ];
    for (table, message) in bad {
        let text = format!(
            "stop_time = 1.0\nstep = 0.1\n[units.{UNIT}]\n[units.{UNIT}.serial]\n{table}\ninputs = [\"u\"]\noutputs = [\"y\"]\n"
        );
        let scenario = Scenario::parse(Path::new("serial.toml"), &text).unwrap();
        let error = SerialSpec::from_scenario(&scenario, UNIT, &scenario.file.units[UNIT])
            .expect_err(table)
            .to_string();
        assert!(
            error.contains(message) && error.contains("serial.toml"),
            "{table}: {error}"
        );
    }
    let ok = spec("device = \"/dev/ttyACM0\"");
    assert_eq!(ok.remote.peer.to_string(), "/dev/ttyACM0 at 115200 Bd");
}
