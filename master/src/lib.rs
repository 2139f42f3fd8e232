//! `cosim`: a generic FMI 2.0 co-simulation master. It loads any FMI 2.0 co-simulation FMU ([`fmu`]),
//! wires units as a scenario file says ([`scenario`]), steps them in the dependency order of their
//! ModelStructure ([`schedule`], [`simulation`]) and records to CSV ([`recorder`]). A unit may also be
//! of another kind — hardware or an FMU served by another process, reached over HILP, DCP or ROS 2 —
//! supplied by the kind's own crate ([`kind`], [`mod@unit`], [`interface`]), and a run may be paced to the
//! wall clock ([`pacing`]). It knows nothing of AUVs, nor of any transport: the paper's study sits on top of it
//! (`auv-study`), and the `fmu-master` command (`cli/`) puts both behind one CLI.
//!
//! # Example: a scenario file, read and checked
//!
//! [`scenario::Scenario::parse`] reads a scenario (TOML) without touching its FMUs; every mistake is an
//! error naming the file and the key. [`simulation::load`] then loads the FMUs and checks the scenario
//! against their model descriptions, and [`simulation::Simulation`] runs it (as `fmu-master run` does).
//! ```
//! use std::path::Path;
//! use cosim::scenario::{Exchange, Scenario};
//!
//! let text = r#"
//! stop_time = 10.0
//! step = 0.01
//! exchange = "jacobi"
//! connections = ["plant.y -> controller.u", "controller.y -> plant.u"]
//! record = ["plant.y"]
//! [units.plant]
//! fmu = "plant.fmu"
//! [units.plant.parameters]
//! k = 2.5
//! [units.controller]
//! fmu = "controller.fmu"
//! "#;
//! let scenario = Scenario::parse(Path::new("loop.toml"), text).unwrap();
//! assert_eq!(scenario.file.stop_time, Some(10.0));
//! assert_eq!(scenario.file.exchange, Some(Exchange::Jacobi));
//! assert_eq!(scenario.file.units["plant"].parameters["k"].as_float(), Some(2.5));
//!
//! // A unit name with a dot is refused, naming the file and the key.
//! let error = Scenario::parse(Path::new("bad.toml"), "[units.\"a.b\"]\nfmu = \"x.fmu\"\n").unwrap_err();
//! assert!(error.to_string().starts_with("bad.toml: units.a.b: "), "{error}");
//! ```

// Every public item says what it is: these crates are built on by others (cargo doc --workspace).
#![warn(missing_docs)]

pub mod fmu;
pub mod fmu3;
pub mod info;
pub mod input;
pub mod interface;
pub mod kind;
pub mod pacing;
pub mod recorder;
pub mod scenario;
pub mod schedule;
pub mod simulation;
pub mod unit;
pub mod variables;
