//! The bridge between FMI and DCP 1.0 (the Modelica Association's Distributed Co-Simulation
//! Protocol, crate `dcp`): a DCP slave as a unit of the cosim master, declared by a
//! `[units.NAME.dcp]` table ([`dcp_unit`], the unit kind [`Dcp`]), and any FMI 2.0 co-simulation
//! FMU served as a DCP slave ([`dcp_slave`], `fmu-master serve --dcp`).
//!
//! A DCP unit's failures are [`hilp::RemoteError`]s, the error every remote unit of the master
//! reports in the same words (timeouts, a peer gone, a refusal).

mod kind;

pub mod dcp_slave;
pub mod dcp_unit;

// The cosim modules and shared items the bridge's files use, at the crate root (`crate::fmu`,
// `super::RemoteError`, …).
use cosim::interface::unit_model_description;
use cosim::{fmu, scenario, schedule};
use hilp::RemoteError;

pub use dcp_unit::{DcpFile, DcpSpec, DcpStats, DcpUnit};
pub use kind::Dcp;
