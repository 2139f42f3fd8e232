//! The peer side (`fmu-master serve`, here its library `Server` on a thread) validates packets like the
//! master, survives garbage, answers a retransmission from its cache without stepping twice, catches
//! up when requests were lost, and refuses what it cannot serve with an ERROR naming the problem.
//! The served FMU is FirstOrder: T dy/dt = k u − y, stepped exactly for u held, so its replies are
//! checked against y(t) = k u + (y0 − k u) exp(−t/T).
mod common;

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use cosim::fmu::Fmu;
use hilp::protocol::{self, MessageType, ReplyTiming};
use hilp::serve::{ServeStats, Server};

/// Sends `datagram` and returns the reply, or `None` if nothing comes within 300 ms.
fn exchange(client: &UdpSocket, server: SocketAddr, datagram: &[u8]) -> Option<Vec<u8>> {
    client.send_to(datagram, server).unwrap();
    let mut buffer = vec![0u8; 70_000];
    match client.recv_from(&mut buffer) {
        Ok((n, from)) => {
            assert_eq!(from, server);
            Some(buffer[..n].to_vec())
        }
        Err(_) => None,
    }
}

fn step(sequence: u32, time: f64, h: f64, u: f64) -> Vec<u8> {
    let mut out = Vec::new();
    protocol::encode(&mut out, MessageType::StepRequest, sequence, time, h, &[u]);
    out
}

fn values(reply: &[u8]) -> Vec<f64> {
    let header = protocol::decode_header(reply).unwrap();
    let mut out = vec![0.0; header.count as usize];
    protocol::read_values(reply, &mut out);
    out
}

fn kind(reply: &[u8]) -> MessageType {
    protocol::decode_header(reply).unwrap().kind
}

#[test]
fn the_server_validates_caches_catches_up_and_survives_garbage() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::first_order_fmu(dir.path());
    let server = Server::bind(
        Fmu::load(&path).unwrap(),
        "127.0.0.1:0".parse().unwrap(),
        false,
    )
    .unwrap()
    .quiet();
    let address = server.local_addr().unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let thread = std::thread::spawn(move || {
        let mut server = server;
        let outcome = server.run(&flag, true);
        (outcome.map_err(|e| e.to_string()), server.stats().clone())
    });
    let client = UdpSocket::bind("127.0.0.1:0").unwrap();
    client
        .set_read_timeout(Some(Duration::from_millis(300)))
        .unwrap();

    // Garbage: no reply, counted.
    let mut good = Vec::new();
    protocol::encode(&mut good, MessageType::StepRequest, 1, 0.0, 0.1, &[1.0]);
    let mut bad_magic = good.clone();
    bad_magic[0] = b'X';
    let mut bad_version = good.clone();
    bad_version[4] = 9;
    let mut reply_type = good.clone();
    reply_type[6] = MessageType::StepReply as u8;
    for garbage in [
        &good[..7],
        &bad_magic[..],
        &bad_version[..],
        &reply_type[..],
        &[0u8; 3][..],
    ] {
        assert_eq!(exchange(&client, address, garbage), None);
    }

    // A request before INIT.
    let reply = exchange(&client, address, &good).unwrap();
    assert_eq!(kind(&reply), MessageType::Error);
    assert!(protocol::error_text(&reply).contains("no session: send INIT first"));

    // INIT naming a variable the FMU does not have.
    let init = |names: &[&str], inputs: &[f64]| {
        let mut out = Vec::new();
        protocol::encode_init(
            &mut out,
            1,
            0.0,
            0.1,
            10.0,
            0.0,
            ReplyTiming::AfterStep,
            &[2.0, 0.5, 1.0],
            inputs,
            names.len() - 3 - inputs.len(),
            names,
        )
        .unwrap();
        out
    };
    let reply = exchange(
        &client,
        address,
        &init(&["k", "T", "y0", "u", "speed"], &[3.0]),
    )
    .unwrap();
    assert_eq!(kind(&reply), MessageType::Error);
    assert!(
        protocol::error_text(&reply).contains("has no variable `speed`"),
        "{}",
        protocol::error_text(&reply)
    );
    let reply = exchange(&client, address, &init(&["k", "T", "y", "u", "ku"], &[3.0])).unwrap();
    assert!(protocol::error_text(&reply).contains("`y` is not a parameter"));

    // A good INIT: k = 2, T = 0.5, y0 = 1, u = 3; outputs y and ku.
    let (k, t_const, y0, u) = (2.0, 0.5, 1.0, 3.0);
    let analytic = |t: f64| k * u + (y0 - k * u) * f64::exp(-t / t_const);
    let reply = exchange(
        &client,
        address,
        &init(&["k", "T", "y0", "u", "y", "ku"], &[u]),
    )
    .unwrap();
    assert_eq!(kind(&reply), MessageType::InitAck);
    assert_eq!(values(&reply), [y0, k * u]);

    // Step 0 → 0.1 (mode 0: the outputs after the step).
    let first = exchange(&client, address, &step(2, 0.0, 0.1, u)).unwrap();
    assert_eq!(kind(&first), MessageType::StepReply);
    assert!((values(&first)[0] - analytic(0.1)).abs() < 1e-12);
    // The retransmission gets the same bytes, and the instance did not step again (checked below).
    assert_eq!(
        exchange(&client, address, &step(2, 0.0, 0.1, u)).unwrap(),
        first
    );
    // An older sequence: discarded.
    assert_eq!(exchange(&client, address, &step(1, 0.0, 0.1, u)), None);
    // Requests for 0.1 and 0.2 were lost: the request for t = 0.3 is caught up with u held.
    let reply = exchange(&client, address, &step(5, 0.3, 0.1, u)).unwrap();
    assert!(
        (values(&reply)[0] - analytic(0.4)).abs() < 1e-12,
        "{} vs {}",
        values(&reply)[0],
        analytic(0.4)
    );
    // Wrong number of inputs, time going backwards: ERROR.
    let mut two = Vec::new();
    protocol::encode(&mut two, MessageType::StepRequest, 6, 0.4, 0.1, &[u, u]);
    let reply = exchange(&client, address, &two).unwrap();
    assert!(protocol::error_text(&reply).contains("carries 2 values; the session has 1 inputs"));
    let reply = exchange(&client, address, &step(7, 0.1, 0.1, u)).unwrap();
    assert!(protocol::error_text(&reply).contains("time goes backwards"));
    // Another address has no session: ignored.
    let other = UdpSocket::bind("127.0.0.1:0").unwrap();
    other
        .set_read_timeout(Some(Duration::from_millis(300)))
        .unwrap();
    assert_eq!(exchange(&other, address, &step(8, 0.4, 0.1, u)), None);

    // TERMINATE ends the session (and, with `once`, the server).
    let mut terminate = Vec::new();
    protocol::encode(&mut terminate, MessageType::Terminate, 9, 0.4, 0.0, &[]);
    let ack = exchange(&client, address, &terminate).unwrap();
    assert_eq!(kind(&ack), MessageType::TerminateAck);
    let (outcome, stats): (Result<(), String>, ServeStats) = thread.join().unwrap();
    outcome.unwrap();
    stop.store(true, Ordering::Relaxed);
    assert_eq!(stats.sessions, 1);
    assert_eq!(stats.steps, 2);
    assert_eq!(stats.catch_ups, 1);
    assert_eq!(stats.duplicates, 1);
    assert_eq!(stats.stale, 1);
    assert_eq!(stats.foreign, 2); // the request before INIT, and the other address
    assert_eq!(stats.rejected.iter().sum::<u64>(), 6); // five garbage datagrams, one bad count
    assert_eq!(stats.errors_sent, 5);
}
