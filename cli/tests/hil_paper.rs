//! The paper's closed loop (scenarios/paper-abstsmc.toml) with one unit served over loopback UDP in
//! lockstep gives the in-process results bit for bit: the controller (feedthrough, mode 1), then the
//! plant (no feedthrough, mode 0).
//!
//! These need the AUV FMUs: `cargo run --release -p packaging` (which ./run-tests runs before the tests)
//! writes target/fmu/AuvPlant.fmu and AuvController.fmu; without them the tests fail and say so.
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use cosim::fmu::Fmu;
use cosim::kind::UnitKinds;
use cosim::recorder::MemoryRecorder;
use cosim::scenario::Overrides;
use cosim::simulation::{self, Simulation};
use hilp::serve::Server;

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

/// An FMU served on 127.0.0.1:0 by the library's server, on its own thread.
struct Served {
    address: SocketAddr,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Served {
    fn start(path: &Path) -> Served {
        let server = Server::bind(
            Fmu::load(path).unwrap(),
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
            server.run(&flag, true).unwrap();
        });
        Served {
            address,
            stop,
            thread: Some(thread),
        }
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

fn signals(list: &[&str]) -> toml::Value {
    toml::Value::Array(list.iter().map(|s| toml::Value::from(*s)).collect())
}

/// The paper scenario with absolute FMU paths, and `remote` (if any) turned into a UDP unit.
fn scenario(dir: &Path, remote: Option<(&str, SocketAddr)>) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/paper-abstsmc.toml")).unwrap();
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    let units = table["units"].as_table_mut().unwrap();
    for (unit, name) in [("plant", "AuvPlant"), ("controller", "AuvController")] {
        units[unit].as_table_mut().unwrap().insert(
            "fmu".into(),
            fmu(name).to_string_lossy().into_owned().into(),
        );
    }
    if let Some((unit, address)) = remote {
        let mut udp = toml::Table::new();
        udp.insert("peer".into(), address.to_string().into());
        udp.insert("timeout".into(), 10_000.into());
        if unit == "controller" {
            udp.insert("inputs".into(), signals(&["eta[1..6]", "nu[1..6]"]));
            udp.insert(
                "outputs".into(),
                signals(&[
                    "thruster_cmd[1..8]",
                    "eta_d[1..6]",
                    "tau_cmd[1..6]",
                    "sigma[1..6]",
                    "alpha[1..6]",
                    "beta[1..6]",
                ]),
            );
            udp.insert("feedthrough".into(), true.into());
        } else {
            udp.insert("inputs".into(), signals(&["thruster_cmd[1..8]"]));
            udp.insert(
                "outputs".into(),
                signals(&["eta[1..6]", "nu[1..6]", "thrust[1..8]", "tau[1..6]"]),
            );
        }
        let entry = units[unit].as_table_mut().unwrap();
        entry.remove("fmu");
        entry.insert("udp".into(), toml::Value::Table(udp));
    }
    let path = dir.join(format!("{}.toml", remote.map_or("local", |r| r.0)));
    std::fs::write(&path, toml::to_string(&table).unwrap()).unwrap();
    path
}

fn run(path: &Path) -> MemoryRecorder {
    let loaded = simulation::load_with(
        path,
        Overrides::default(),
        &UnitKinds::new().with(hilp::Hilp),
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
                "{name} at t = {}: in process {a}, served {b}",
                local.time[k]
            );
        }
    }
}

#[test]
fn the_paper_loop_with_the_controller_served_is_identical() {
    let dir = tempfile::tempdir().unwrap();
    let local = run(&scenario(dir.path(), None));
    let served = Served::start(&fmu("AuvController"));
    let remote = run(&scenario(dir.path(), Some(("controller", served.address))));
    assert_identical(&local, &remote);
}

#[test]
fn the_paper_loop_with_the_plant_served_is_identical() {
    let dir = tempfile::tempdir().unwrap();
    let local = run(&scenario(dir.path(), None));
    let served = Served::start(&fmu("AuvPlant"));
    let remote = run(&scenario(dir.path(), Some(("plant", served.address))));
    assert_identical(&local, &remote);
}
