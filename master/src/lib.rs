//! `fmu-master`: an FMI 2.0 co-simulation master. It loads any FMI 2.0 co-simulation FMU ([`fmu`]),
//! wires units as a scenario file says ([`scenario`]), steps them in the dependency order of their
//! ModelStructure ([`schedule`], [`simulation`]), records to CSV ([`recorder`]), and scores the paper's
//! comparison ([`paper`]).

pub mod bench;
pub mod direct;
pub mod fmu;
pub mod info;
pub mod paper;
pub mod recorder;
pub mod scenario;
pub mod schedule;
pub mod simulation;
pub mod variables;
