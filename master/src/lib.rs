//! `cosim`: a generic FMI 2.0 co-simulation master. It loads any FMI 2.0 co-simulation FMU ([`fmu`]),
//! wires units as a scenario file says ([`scenario`]), steps them in the dependency order of their
//! ModelStructure ([`schedule`], [`simulation`]) and records to CSV ([`recorder`]). A unit may also be
//! remote — hardware, or an FMU served by another process — reached over UDP ([`remote`], [`unit`]), and
//! a run may be paced to the wall clock. It knows nothing of AUVs: the paper's study sits on top of it
//! (`auv-study`), and the `fmu-master` command (`cli/`) puts both behind one CLI.

pub mod fmu;
pub mod info;
pub mod recorder;
pub mod remote;
pub mod scenario;
pub mod schedule;
pub mod simulation;
pub mod unit;
pub mod variables;
