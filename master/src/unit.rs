//! A unit of the co-simulation: an FMI 2.0 FMU instance in this process, or a unit behind an
//! [`ExternalUnit`]: one that lives elsewhere (a HILP peer, a DCP slave, a ROS 2 node), supplied by the
//! crate of its kind ([`crate::kind`]), or an FMI 3.0 instance ([`crate::fmu3::Fmi3Unit`]), which
//! maps these FMI 2.0-shaped calls onto whole FMI 3.0 variables. The simulation loop drives both through the same handful of calls; for an FMU
//! each is a direct forward to [`Instance`], forced inline (`#[inline(always)]`: with plain `#[inline]`
//! the extra level kept LLVM from inlining `Instance`'s calls into the loop, measured at +25 %
//! instructions on a FirstOrder loop), so the in-process path costs what it did.

// 30 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::sync::Arc;

use crate::fmu::{CallError, Instance};

/// The error of an external unit: its own type (a link timeout, a peer's refusal, …), kept whole.
pub type ExternalError = Arc<dyn std::error::Error + Send + Sync>;

/// Why a call to a unit failed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum UnitError {
    #[error(transparent)]
    Call(#[from] CallError),
    #[error(transparent)]
    Remote(ExternalError),
}

impl UnitError {
    /// An external unit's error.
    pub fn external(error: impl std::error::Error + Send + Sync + 'static) -> UnitError {
        UnitError::Remote(Arc::new(error))
    }
}

/// [`ExternalUnit::reset`] of a unit that cannot reset.
#[derive(Debug, thiserror::Error)]
#[error(
    "unit `{0}` cannot be reset: only an FMU instance can go back to its state after instantiation"
)]
struct CannotReset(String);

/// A unit outside this process, driven through the calls an FMU instance gets. Values cross as f64
/// (the declared interface is Real); a kind that carries other types overrides the Integer/Boolean/
/// String calls, which otherwise refuse with [`ExternalUnit::real_only`]. `Send`: a simulation may
/// run on a worker thread.
pub trait ExternalUnit: Send {
    fn name(&self) -> &str;
    /// One line on the unit's link for the end of a run: `link `NAME` (PEER): statistics`.
    fn link_report(&self) -> Option<String>;
    /// A warning for a run that is not paced to the wall clock, if the unit runs on its own clock.
    fn unpaced_warning(&self) -> Option<String> {
        None
    }
    /// The error for a call the unit cannot carry (`what` names it: `fmi2GetInteger`).
    fn real_only(&self, what: &str) -> UnitError;
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), UnitError>;
    fn enter_initialization_mode(&mut self) -> Result<(), UnitError>;
    fn exit_initialization_mode(&mut self) -> Result<(), UnitError>;
    /// Announces communication point `time` and the step `step` that follows it (0 at the stop time).
    fn communication_point(&mut self, time: f64, step: f64);
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), UnitError>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError>;
    fn get_integer(&mut self, _vrs: &[u32], _values: &mut [i32]) -> Result<(), UnitError> {
        Err(self.real_only("fmi2GetInteger"))
    }
    fn set_integer(&mut self, _vrs: &[u32], _values: &[i32]) -> Result<(), UnitError> {
        Err(self.real_only("fmi2SetInteger"))
    }
    fn get_boolean(&mut self, _vrs: &[u32], _values: &mut [i32]) -> Result<(), UnitError> {
        Err(self.real_only("fmi2GetBoolean"))
    }
    fn set_boolean(&mut self, _vrs: &[u32], _values: &[i32]) -> Result<(), UnitError> {
        Err(self.real_only("fmi2SetBoolean"))
    }
    fn set_string(&mut self, _vrs: &[u32], _values: &[&str]) -> Result<(), UnitError> {
        Err(self.real_only("fmi2SetString"))
    }
    fn get_string(&mut self, _vrs: &[u32]) -> Result<Vec<String>, UnitError> {
        Err(self.real_only("fmi2GetString"))
    }
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), UnitError>;
    /// The time at which the unit asked to end the run (FMI 3.0's `terminateSimulation` with its
    /// `lastSuccessfulTime`): the run records that point and terminates every unit.
    fn stopped_at(&self) -> Option<f64> {
        None
    }
    fn terminate(&mut self) -> Result<(), UnitError>;
    /// Whether [`ExternalUnit::reset`] can bring the unit back to its state after instantiation (an
    /// FMI 3.0 instance can; a remote peer cannot be told to).
    fn can_reset(&self) -> bool {
        false
    }
    /// Back to the state after instantiation, for another run (`fmi2Reset`'s counterpart); only
    /// called when [`ExternalUnit::can_reset`].
    fn reset(&mut self) -> Result<(), UnitError> {
        Err(UnitError::external(CannotReset(self.name().to_owned())))
    }
    /// The unit as its own type (for a kind's statistics, in tests and reports).
    fn as_any(&self) -> &dyn std::any::Any;
}

// The FMU variant stays inline: it is the hot path of the simulation loop (no indirection per call).
#[allow(clippy::large_enum_variant)]
pub enum Unit {
    Fmu(Instance),
    /// A unit of another kind ([`crate::kind`]).
    External(Box<dyn ExternalUnit>),
}

impl Unit {
    pub fn name(&self) -> &str {
        match self {
            Unit::Fmu(instance) => instance.name(),
            Unit::External(unit) => unit.name(),
        }
    }

    /// One line on an external unit's link for the end of a run: `link `NAME` (PEER): statistics`.
    pub fn link_report(&self) -> Option<String> {
        match self {
            Unit::Fmu(_) => None,
            Unit::External(unit) => unit.link_report(),
        }
    }

    /// The external unit as its own type `T`, if it is one.
    pub fn external<T: 'static>(&self) -> Option<&T> {
        match self {
            Unit::Fmu(_) => None,
            Unit::External(unit) => unit.as_any().downcast_ref::<T>(),
        }
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.setup_experiment(tolerance, start, stop)?),
            Unit::External(unit) => unit.setup_experiment(tolerance, start, stop),
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.enter_initialization_mode()?),
            Unit::External(unit) => unit.enter_initialization_mode(),
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.exit_initialization_mode()?),
            Unit::External(unit) => unit.exit_initialization_mode(),
        }
    }

    /// Announces communication point `time` and the step `step` that follows it (0 at the stop time).
    /// Nothing for an FMU; a feedthrough remote unit sends both with its inputs.
    #[inline(always)]
    pub fn communication_point(&mut self, time: f64, step: f64) {
        match self {
            Unit::Fmu(_) => {}
            Unit::External(unit) => unit.communication_point(time, step),
        }
    }

    #[inline(always)]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.get_real(vrs, values)?),
            Unit::External(unit) => unit.get_real(vrs, values),
        }
    }

    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.set_real(vrs, values)?),
            Unit::External(unit) => unit.set_real(vrs, values),
        }
    }

    #[inline]
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.get_integer(vrs, values)?),
            Unit::External(unit) => unit.get_integer(vrs, values),
        }
    }

    #[inline]
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.set_integer(vrs, values)?),
            Unit::External(unit) => unit.set_integer(vrs, values),
        }
    }

    #[inline]
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.get_boolean(vrs, values)?),
            Unit::External(unit) => unit.get_boolean(vrs, values),
        }
    }

    #[inline]
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.set_boolean(vrs, values)?),
            Unit::External(unit) => unit.set_boolean(vrs, values),
        }
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.set_string(vrs, values)?),
            Unit::External(unit) => unit.set_string(vrs, values),
        }
    }

    /// `fmi2GetString` (for recording: Strings are not connected).
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.get_string(vrs)?),
            Unit::External(unit) => unit.get_string(vrs),
        }
    }

    /// After a failed step: the time an FMU that ended the simulation itself reached (see
    /// [`Instance::ended_itself`]), if `error` is its fmi2Discard from fmi2DoStep and it did.
    pub fn ended_itself(&mut self, error: &UnitError) -> Option<f64> {
        match (self, error) {
            (Unit::Fmu(instance), UnitError::Call(call))
                if call.function == "fmi2DoStep"
                    && call.status == crate::fmu::ffi::Status::Discard =>
            {
                instance.ended_itself()
            }
            _ => None,
        }
    }

    #[inline(always)]
    pub fn do_step(&mut self, time: f64, step: f64) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.do_step(time, step)?),
            Unit::External(unit) => unit.do_step(time, step),
        }
    }

    /// See [`ExternalUnit::stopped_at`]; an FMI 2.0 instance never asks.
    #[inline]
    pub fn stopped_at(&self) -> Option<f64> {
        match self {
            Unit::Fmu(_) => None,
            Unit::External(unit) => unit.stopped_at(),
        }
    }

    pub fn terminate(&mut self) -> Result<(), UnitError> {
        match self {
            Unit::Fmu(instance) => Ok(instance.terminate()?),
            Unit::External(unit) => unit.terminate(),
        }
    }
}
