//! Faults on the HIL link, injected by a scripted fake peer speaking the protocol: dropped, duplicated,
//! late (reordered) and malformed replies, an ERROR, and a peer that disappears. Each policy's
//! behaviour is checked on the recorded values and the link's counters; no case may hang (every loop
//! here is bounded in count and time).
//!
//! The fake peer is a counting plant without feedthrough: its output `y` after STEP_REQUEST(t, h) is
//! the number of the step, round((t + h) / h), so row k of the results holds k unless a value was held.

mod common;

use std::collections::HashSet;
use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use cosim::kind::UnitKinds;
use cosim::recorder::MemoryRecorder;
use cosim::scenario::Overrides;
use cosim::simulation::{self, Simulation, SimulationError};
use hilp::protocol::{self, MessageType, Reject};
use hilp::{LinkStats, RemoteUnit};

const STEP: f64 = 0.1;
const STEPS: usize = 20;

/// What the fake peer does wrong.
#[derive(Default, Clone)]
struct Faults {
    /// Ignore the first copy of these STEP_REQUEST sequences (a retransmission is answered).
    drop_once: HashSet<u32>,
    /// Never answer these sequences.
    drop_always: HashSet<u32>,
    /// Send every reply twice.
    duplicate: bool,
    /// Before every reply, send one malformed datagram of each kind.
    garbage: bool,
    /// Hold back the reply to the first copy of this sequence until its retransmission arrives, then
    /// send it late, followed by the answer to the retransmission.
    late: Option<u32>,
    /// Before answering this sequence, send the previous reply again (an old datagram overtaken).
    reorder_at: Option<u32>,
    /// Answer this sequence with ERROR.
    error_at: Option<u32>,
    /// Close the socket after answering this sequence (the peer disappears).
    vanish_after: Option<u32>,
    /// Stop answering anything from this sequence on (the peer hangs).
    silent_from: Option<u32>,
}

struct FakePeer {
    address: SocketAddr,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl FakePeer {
    fn start(faults: Faults) -> FakePeer {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        socket
            .set_read_timeout(Some(Duration::from_millis(20)))
            .unwrap();
        let address = socket.local_addr().unwrap();
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        let thread = std::thread::spawn(move || serve_fake(socket, faults, &flag));
        FakePeer {
            address,
            stop,
            thread: Some(thread),
        }
    }
}

impl Drop for FakePeer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// The malformed datagrams sent with `garbage`, and the reason each must be rejected for.
fn garbage(reply: &[u8], sequence: u32) -> Vec<(Vec<u8>, Reject)> {
    let mut cases = Vec::new();
    let patch = |at: usize, bytes: &[u8]| {
        let mut bad = reply.to_vec();
        bad[at..at + bytes.len()].copy_from_slice(bytes);
        bad
    };
    cases.push((reply[..20].to_vec(), Reject::Size));
    cases.push((patch(0, b"XXXX"), Reject::Magic));
    cases.push((patch(4, &2u16.to_le_bytes()), Reject::Version));
    cases.push((patch(6, &99u16.to_le_bytes()), Reject::Type));
    // A request type sent back to the master.
    cases.push((
        patch(6, &(MessageType::StepRequest as u16).to_le_bytes()),
        Reject::Type,
    ));
    cases.push((patch(12, &1u32.to_le_bytes()), Reject::Reserved));
    cases.push((patch(8, &(sequence + 7).to_le_bytes()), Reject::Sequence));
    cases.push((patch(16, &1234.5f64.to_le_bytes()), Reject::Time));
    // One value more than declared (the length agrees with the count: a well-formed datagram).
    let mut more = reply.to_vec();
    let count = u32::from_le_bytes(reply[32..36].try_into().unwrap());
    more[32..36].copy_from_slice(&(count + 1).to_le_bytes());
    more.extend_from_slice(&0f64.to_le_bytes());
    cases.push((more, Reject::Count));
    let mut long = reply.to_vec();
    long.push(0);
    cases.push((long, Reject::Size));
    cases
}

fn serve_fake(socket: UdpSocket, faults: Faults, stop: &AtomicBool) {
    let mut buffer = vec![0u8; 70_000];
    let mut reply = Vec::new();
    let mut seen: HashSet<u32> = HashSet::new();
    let mut cache: Option<(u32, Vec<u8>)> = None;
    let started = Instant::now();
    while !stop.load(Ordering::Relaxed) && started.elapsed() < Duration::from_secs(30) {
        let Ok((length, from)) = socket.recv_from(&mut buffer) else {
            continue;
        };
        let Ok(header) = protocol::decode_header(&buffer[..length]) else {
            continue;
        };
        let sequence = header.sequence;
        if faults.silent_from.is_some_and(|s| sequence >= s) {
            continue;
        }
        if faults.drop_always.contains(&sequence) {
            continue;
        }
        if faults.drop_once.contains(&sequence) && seen.insert(sequence) {
            continue;
        }
        let late = faults.late == Some(sequence);
        if late && seen.insert(sequence) {
            continue;
        }
        match &cache {
            Some((s, bytes)) if *s == sequence => {
                socket.send_to(bytes, from).unwrap();
                continue;
            }
            _ => {}
        }
        match header.kind {
            MessageType::Init => {
                protocol::encode(
                    &mut reply,
                    MessageType::InitAck,
                    sequence,
                    header.time,
                    header.step,
                    &[0.0],
                );
            }
            MessageType::StepRequest if faults.error_at == Some(sequence) => {
                protocol::encode_error(
                    &mut reply,
                    sequence,
                    header.time,
                    "actuator fault: thruster 3 over current",
                );
            }
            MessageType::StepRequest => {
                let y = ((header.time + header.step) / header.step).round();
                protocol::encode(
                    &mut reply,
                    MessageType::StepReply,
                    sequence,
                    header.time,
                    header.step,
                    &[y],
                );
            }
            MessageType::Terminate => {
                protocol::encode(
                    &mut reply,
                    MessageType::TerminateAck,
                    sequence,
                    header.time,
                    header.step,
                    &[],
                );
            }
            _ => continue,
        }
        if faults.garbage {
            for (bad, _) in garbage(&reply, sequence) {
                socket.send_to(&bad, from).unwrap();
            }
        }
        if faults.reorder_at == Some(sequence) {
            if let Some((_, previous)) = &cache {
                socket.send_to(previous, from).unwrap();
            }
        }
        socket.send_to(&reply, from).unwrap();
        if faults.duplicate || late {
            socket.send_to(&reply, from).unwrap();
        }
        cache = Some((sequence, reply.clone()));
        if faults.vanish_after == Some(sequence) {
            return; // the socket closes: the kernel answers with ICMP port unreachable
        }
    }
}

/// Runs the one-unit scenario against `peer` with extra `[units.hw.udp]` keys; returns the outcome,
/// the recorded `hw.y` column, and the link's counters.
fn run(peer: SocketAddr, udp: &str) -> (Result<(), SimulationError>, Vec<f64>, LinkStats) {
    let text = format!(
        "stop_time = {}\nstep = {STEP}\nrecord = [\"hw.y\"]\n[units.hw]\n[units.hw.udp]\npeer = \"{peer}\"\ninputs = [\"u\"]\noutputs = [\"y\"]\n{udp}",
        STEPS as f64 * STEP
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("faults.toml");
    std::fs::write(&path, text).unwrap();
    let loaded = simulation::load_with(
        &path,
        Overrides::default(),
        &UnitKinds::new().with(hilp::Hilp),
    )
    .unwrap();
    let mut simulation = Simulation::new(loaded).unwrap();
    let mut recorder = MemoryRecorder::with_capacity(STEPS + 1);
    let outcome = simulation.run(&mut recorder, None).map(|_| ());
    let stats = simulation.units()[0]
        .external::<RemoteUnit>()
        .unwrap()
        .stats()
        .clone();
    let y = recorder
        .column("hw.y")
        .map(<[f64]>::to_vec)
        .unwrap_or_default();
    (outcome, y, stats)
}

fn counting(rows: usize) -> Vec<f64> {
    (0..rows).map(|k| k as f64).collect()
}

#[test]
fn a_clean_link_counts_every_step() {
    let peer = FakePeer::start(Faults::default());
    let (outcome, y, stats) = run(peer.address, "timeout = 2000\n");
    outcome.unwrap();
    assert_eq!(y, counting(STEPS + 1));
    assert_eq!(stats.requests, STEPS as u64 + 2); // INIT, steps, TERMINATE
    assert_eq!(stats.replies, stats.requests);
    assert_eq!(stats.rejected_total() + stats.stale + stats.lost, 0);
}

#[test]
fn a_lost_reply_fails_the_run_with_unit_time_and_sequence() {
    // Sequence 1 is INIT; STEP_REQUEST k (t = k h) has sequence k + 2.
    let peer = FakePeer::start(Faults {
        drop_always: HashSet::from([7]),
        ..Faults::default()
    });
    let (outcome, y, stats) = run(peer.address, "timeout = 250\nretries = 1\n");
    let error = outcome.unwrap_err().to_string();
    assert!(
        error.contains("unit `hw`")
            && error.contains("at t = 0.5 s")
            && error.contains("no reply to STEP_REQUEST sequence 7 within 250 ms (2 attempts)")
            && error.contains("on_timeout = \"fail\""),
        "{error}"
    );
    // Rows 0..=5 were recorded before the failing step (row 5 is recorded before its doStep).
    assert_eq!(y, counting(6));
    assert_eq!((stats.lost, stats.retransmissions), (1, 1));
}

#[test]
fn a_retransmission_recovers_a_dropped_reply_without_a_second_step() {
    let peer = FakePeer::start(Faults {
        drop_once: HashSet::from([4, 9]),
        ..Faults::default()
    });
    let (outcome, y, stats) = run(peer.address, "timeout = 250\nretries = 2\n");
    outcome.unwrap();
    assert_eq!(y, counting(STEPS + 1));
    assert_eq!((stats.retransmissions, stats.lost), (2, 0));
}

#[test]
fn hold_keeps_the_last_outputs_and_counts() {
    // Step k = 5 (sequence 7) never gets a reply: y at t = 0.6 keeps the value of t = 0.5; the peer
    // did not step either, and the next request (t = 0.6) brings it back on the count.
    let peer = FakePeer::start(Faults {
        drop_always: HashSet::from([7]),
        ..Faults::default()
    });
    let (outcome, y, stats) = run(peer.address, "timeout = 200\non_timeout = \"hold\"\n");
    outcome.unwrap();
    let mut expected = counting(STEPS + 1);
    expected[6] = 5.0;
    assert_eq!(y, expected);
    assert_eq!((stats.lost, stats.held), (1, 1));
}

#[test]
fn duplicated_replies_are_discarded_as_stale() {
    let peer = FakePeer::start(Faults {
        duplicate: true,
        ..Faults::default()
    });
    let (outcome, y, stats) = run(peer.address, "timeout = 2000\n");
    outcome.unwrap();
    assert_eq!(y, counting(STEPS + 1));
    // The copy of INIT_ACK and of every STEP_REPLY arrives while the next request waits (the copy of
    // TERMINATE_ACK is never read).
    assert_eq!(stats.stale, STEPS as u64 + 1);
    assert_eq!(stats.rejected_total(), 0);
}

#[test]
fn a_late_reply_is_used_once_and_its_retransmitted_twin_discarded() {
    // The reply to sequence 5 comes only after the timeout, when the master has resent the request:
    // the late reply (valid, same sequence) is taken; the answer to the retransmission arrives during
    // the next step and is stale.
    let peer = FakePeer::start(Faults {
        late: Some(5),
        ..Faults::default()
    });
    let (outcome, y, stats) = run(peer.address, "timeout = 250\nretries = 1\n");
    outcome.unwrap();
    assert_eq!(y, counting(STEPS + 1));
    assert_eq!((stats.retransmissions, stats.stale, stats.lost), (1, 1, 0));
}

#[test]
fn an_old_reply_overtaken_by_a_newer_request_is_discarded() {
    let peer = FakePeer::start(Faults {
        reorder_at: Some(12),
        ..Faults::default()
    });
    let (outcome, y, stats) = run(peer.address, "timeout = 2000\n");
    outcome.unwrap();
    assert_eq!(y, counting(STEPS + 1));
    assert_eq!((stats.stale, stats.retransmissions), (1, 0));
}

#[test]
fn malformed_datagrams_are_rejected_and_counted_by_kind() {
    let peer = FakePeer::start(Faults {
        garbage: true,
        ..Faults::default()
    });
    let (outcome, y, stats) = run(peer.address, "timeout = 2000\n");
    outcome.unwrap();
    assert_eq!(y, counting(STEPS + 1));
    // Before each of the STEPS + 2 replies: one datagram of every kind below.
    let sample = {
        let mut reply = Vec::new();
        protocol::encode(&mut reply, MessageType::StepReply, 3, 0.0, STEP, &[1.0]);
        garbage(&reply, 3)
    };
    let replies = STEPS as u64 + 2;
    for reason in Reject::ALL {
        let per_reply = sample.iter().filter(|(_, r)| *r == reason).count() as u64;
        assert_eq!(
            stats.rejected[reason.index()],
            per_reply * replies,
            "rejections for bad {}",
            reason.name()
        );
    }
    assert_eq!(stats.rejected_total(), sample.len() as u64 * replies);
    assert_eq!(stats.stale, 0);
}

#[test]
fn an_error_from_the_peer_stops_the_run_with_its_message() {
    let peer = FakePeer::start(Faults {
        error_at: Some(10),
        ..Faults::default()
    });
    let (outcome, y, _) = run(peer.address, "timeout = 2000\non_timeout = \"hold\"\n");
    let error = outcome.unwrap_err().to_string();
    assert!(
        error.contains("unit `hw`")
            && error.contains(
                "STEP_REQUEST sequence 10 with ERROR: actuator fault: thruster 3 over current"
            ),
        "{error}"
    );
    assert_eq!(y, counting(9));
}

#[test]
fn a_peer_that_disappears_ends_the_run_at_once() {
    let peer = FakePeer::start(Faults {
        vanish_after: Some(6),
        ..Faults::default()
    });
    // Even under "hold": ECONNREFUSED is not a lost reply, the run ends at once. The request that
    // follows the last reply can reach the peer's socket before the peer thread has closed it (then
    // it is dropped with the socket, and no ICMP comes back): a retransmission after a short timeout
    // then meets the closed port, whichever way that race went.
    let (outcome, y, _) = run(
        peer.address,
        "timeout = 200\nretries = 3\non_timeout = \"hold\"\n",
    );
    let error = outcome.unwrap_err().to_string();
    assert!(
        error.contains(
            "the peer is gone: nothing listens at the peer's port (ICMP port unreachable)"
        ),
        "{error}"
    );
    assert_eq!(y, counting(6));
}

#[test]
fn a_silent_peer_under_hold_ends_the_run_after_max_lost() {
    let peer = FakePeer::start(Faults {
        silent_from: Some(8),
        ..Faults::default()
    });
    let (outcome, y, stats) = run(
        peer.address,
        "timeout = 200\non_timeout = \"hold\"\nmax_lost = 3\n",
    );
    let error = outcome.unwrap_err().to_string();
    assert!(
        error.contains("no reply to 3 requests in a row (max_lost = 3)"),
        "{error}"
    );
    assert_eq!(stats.held, 2);
    // Rows 0..=6 counted; rows 7 and 8 held at 6; the third loss (at t = 0.8) ends the run.
    let mut expected = counting(9);
    expected[7] = 6.0;
    expected[8] = 6.0;
    assert_eq!(y, expected);
}

#[test]
fn nothing_listening_fails_init_at_once() {
    // A port with nothing bound: take one from the OS and close it.
    let address = UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap();
    let (outcome, y, _) = run(address, "init_timeout = 10000\n");
    let error = outcome.unwrap_err().to_string();
    assert!(error.contains("the peer is gone"), "{error}");
    assert!(y.is_empty());
}

/// `fmu-master run` against a peer that disappears: a clear error, and the CSV rows so far are kept.
#[test]
fn the_cli_keeps_the_csv_when_the_peer_disappears() {
    let peer = FakePeer::start(Faults {
        vanish_after: Some(6),
        ..Faults::default()
    });
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("vanish.toml"),
        format!(
            // retries: see a_peer_that_disappears_ends_the_run_at_once (the close races the next request).
            "stop_time = 2.0\nstep = {STEP}\nrecord = [\"hw.y\"]\n[units.hw]\n[units.hw.udp]\npeer = \"{}\"\ninputs = [\"u\"]\noutputs = [\"y\"]\ntimeout = 200\nretries = 3\n",
            peer.address
        ),
    )
    .unwrap();
    let output = common::fmu_master(&["run", "vanish.toml", "--out", "out"], dir.path());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains("the run stopped: unit `hw`")
            && stderr.contains("at t = 0.5 s: the peer is gone")
            && stderr.contains("the rows up to the failure are kept in out/results.csv"),
        "{stderr}"
    );
    // The link summary is printed also for a failed run.
    assert!(stderr.contains("link `hw`"), "{stderr}");
    let (header, rows) = common::read_csv(&dir.path().join("out/results.csv"));
    assert_eq!(header, ["time", "hw.y"]);
    assert_eq!(rows.iter().map(|r| r[1]).collect::<Vec<_>>(), counting(6));
}
