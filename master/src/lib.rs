//! `cosim`: a generic FMI 2.0 co-simulation master. It loads any FMI 2.0 co-simulation FMU ([`fmu`]),
//! wires units as a scenario file says ([`scenario`]), steps them in the dependency order of their
//! ModelStructure ([`schedule`], [`simulation`]) and records to CSV ([`recorder`]). A unit may also be
//! of another kind — hardware or an FMU served by another process, reached over HILP, DCP or ROS 2 —
//! supplied by the kind's own crate ([`kind`], [`unit`], [`interface`]), and a run may be paced to the
//! wall clock ([`pacing`]). It knows nothing of AUVs, nor of any transport: the paper's study sits on top of it
//! (`auv-study`), and the `fmu-master` command (`cli/`) puts both behind one CLI.

pub mod fmu;
pub mod fmu3;
pub mod info;
pub mod interface;
pub mod kind;
pub mod pacing;
pub mod recorder;
pub mod scenario;
pub mod schedule;
pub mod simulation;
pub mod unit;
pub mod variables;
