//! A unit of the co-simulation: an FMU instance in this process, or a remote unit reached over UDP
//! ([`crate::remote`]). The simulation loop drives both through the same handful of calls; for an FMU
//! each is a direct forward to [`Instance`], forced inline (`#[inline(always)]`: with plain `#[inline]`
//! the extra level kept LLVM from inlining `Instance`'s calls into the loop, measured at +25 %
//! instructions on a FirstOrder loop), so the in-process path costs what it did.

use crate::fmu::{CallError, Instance};
use crate::remote::{DcpUnit, LinkStats, RemoteError, RemoteUnit};

/// Why a call to a unit failed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum UnitError {
    #[error(transparent)]
    Call(#[from] CallError),
    #[error(transparent)]
    Remote(Box<RemoteError>),
}

impl From<RemoteError> for UnitError {
    fn from(error: RemoteError) -> Self {
        UnitError::Remote(Box::new(error))
    }
}

pub enum Unit {
    Fmu(Instance),
    Remote(RemoteUnit),
    /// A DCP 1.0 slave ([`crate::remote::dcp_unit`]).
    Dcp(DcpUnit),
}

/// A remote unit carries Real values only (a DCP unit also takes Integer parameters) (the declared interface has nothing else to set or get).
#[cold]
fn real_only(unit: &str, peer: std::net::SocketAddr, what: &str) -> UnitError {
    UnitError::from(RemoteError::Usage {
        unit: unit.to_owned(),
        peer,
        message: format!("{what}: a remote unit carries Real values only"),
    })
}

impl Unit {
    pub fn name(&self) -> &str {
        match self {
            Unit::Fmu(instance) => instance.name(),
            Unit::Remote(remote) => remote.name(),
            Unit::Dcp(dcp) => dcp.name(),
        }
    }

    /// One line on a remote unit's link for the end of a run: `link `NAME` (PEER): statistics`.
    pub fn link_report(&self) -> Option<String> {
        match self {
            Unit::Fmu(_) => None,
            Unit::Remote(r) => Some(format!("link `{}` ({}): {}", r.name(), r.peer(), r.stats())),
            Unit::Dcp(d) => Some(format!("link `{}` ({}): {}", d.name(), d.peer(), d.stats())),
        }
    }

    /// The link statistics of a remote unit.
    pub fn link(&self) -> Option<&RemoteUnit> {
        match self {
            Unit::Fmu(_) | Unit::Dcp(_) => None,
            Unit::Remote(remote) => Some(remote),
        }
    }

    pub fn link_stats(&self) -> Option<&LinkStats> {
        self.link().map(RemoteUnit::stats)
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.setup_experiment(tolerance, start, stop)?),
            Unit::Remote(remote) => {
                remote.setup_experiment(tolerance, start, stop);
                Ok(())
            }
            Unit::Dcp(dcp) => Ok(dcp.setup_experiment(start)?),
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.enter_initialization_mode()?),
            Unit::Remote(remote) => {
                remote.enter_initialization_mode();
                Ok(())
            }
            Unit::Dcp(_) => Ok(()),
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.exit_initialization_mode()?),
            Unit::Remote(remote) => Ok(remote.exit_initialization_mode()?),
            Unit::Dcp(dcp) => Ok(dcp.exit_initialization_mode()?),
        }
    }

    /// Announces communication point `time` and the step `step` that follows it (0 at the stop time).
    /// Nothing for an FMU; a feedthrough remote unit sends both with its inputs.
    #[inline(always)]
    pub fn communication_point(&mut self, time: f64, step: f64) {
        match self {
            Unit::Fmu(_) => {}
            Unit::Remote(remote) => remote.communication_point(time, step),
            Unit::Dcp(dcp) => dcp.communication_point(time, step),
        }
    }

    #[inline(always)]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.get_real(vrs, values)?),
            Unit::Remote(remote) => Ok(remote.get_real(vrs, values)?),
            Unit::Dcp(dcp) => Ok(dcp.get_real(vrs, values)?),
        }
    }

    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.set_real(vrs, values)?),
            Unit::Remote(remote) => Ok(remote.set_real(vrs, values)?),
            Unit::Dcp(dcp) => Ok(dcp.set_real(vrs, values)?),
        }
    }

    #[inline]
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.get_integer(vrs, values)?),
            Unit::Remote(remote) => Err(real_only(remote.name(), remote.peer(), "fmi2GetInteger")),
            Unit::Dcp(dcp) => Err(real_only(dcp.name(), dcp.peer(), "fmi2GetInteger")),
        }
    }

    #[inline]
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.set_integer(vrs, values)?),
            Unit::Remote(remote) => Err(real_only(remote.name(), remote.peer(), "fmi2SetInteger")),
            Unit::Dcp(dcp) => Ok(dcp.set_integer(vrs, values)?),
        }
    }

    #[inline]
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.get_boolean(vrs, values)?),
            Unit::Remote(remote) => Err(real_only(remote.name(), remote.peer(), "fmi2GetBoolean")),
            Unit::Dcp(dcp) => Err(real_only(dcp.name(), dcp.peer(), "fmi2GetBoolean")),
        }
    }

    #[inline]
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.set_boolean(vrs, values)?),
            Unit::Remote(remote) => Err(real_only(remote.name(), remote.peer(), "fmi2SetBoolean")),
            Unit::Dcp(dcp) => Err(real_only(dcp.name(), dcp.peer(), "fmi2SetBoolean")),
        }
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.set_string(vrs, values)?),
            Unit::Remote(remote) => Err(real_only(remote.name(), remote.peer(), "fmi2SetString")),
            Unit::Dcp(dcp) => Err(real_only(dcp.name(), dcp.peer(), "fmi2SetString")),
        }
    }

    #[inline(always)]
    pub fn do_step(&mut self, time: f64, step: f64) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.do_step(time, step)?),
            Unit::Remote(remote) => Ok(remote.do_step(time, step)?),
            Unit::Dcp(dcp) => Ok(dcp.do_step(time, step)?),
        }
    }

    pub fn terminate(&mut self) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.terminate()?),
            Unit::Remote(remote) => Ok(remote.terminate()?),
            Unit::Dcp(dcp) => Ok(dcp.terminate()?),
        }
    }
}
