//! `fmu-master`: an FMI 2.0 co-simulation master. It loads any FMI 2.0 co-simulation FMU ([`fmu`]),
//! wires units as a scenario file says ([`scenario`]), steps them in the dependency order of their
//! ModelStructure ([`schedule`], [`simulation`]), records to CSV ([`recorder`]), and scores the paper's
//! comparison ([`paper`]). A unit may also be remote — hardware, or an FMU served by another
//! process — reached over UDP ([`remote`], [`unit`]), and a run may be paced to the wall clock.

pub mod bench;
pub mod direct;
pub mod fmu;
pub mod info;
pub mod paper;
pub mod recorder;
pub mod remote;
pub mod scenario;
pub mod schedule;
pub mod simulation;
pub mod unit;
pub mod variables;
