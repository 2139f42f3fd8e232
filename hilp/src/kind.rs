//! HILP as a unit kind of the cosim master: `[units.NAME.udp]` declares a [`RemoteSpec`], connected
//! as a [`RemoteUnit`].

use cosim::kind::{DeclaredUnit, RunTimes, UnitKind};
use cosim::scenario::{Scenario, ScenarioError, UnitFile};
use cosim::unit::{ExternalUnit, UnitError};
use model_description::ModelDescription;

use crate::{Link, RemoteError, RemoteSpec, RemoteUnit};

/// The unit kind `[units.NAME.udp]`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Hilp;

impl UnitKind for Hilp {
    fn table(&self) -> &'static str {
        "udp"
    }

    fn what(&self) -> &'static str {
        "a HILP remote unit"
    }

    fn declare(
        &self,
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
    ) -> Result<Box<dyn DeclaredUnit>, ScenarioError> {
        Ok(Box::new(RemoteSpec::from_scenario(scenario, name, unit)?))
    }
}

impl DeclaredUnit for RemoteSpec {
    fn model_description(&self) -> &ModelDescription {
        RemoteSpec::model_description(self)
    }

    fn connect(&self, times: RunTimes) -> Result<Box<dyn ExternalUnit>, UnitError> {
        Ok(Box::new(RemoteUnit::connect(self.clone(), times.step)?))
    }
}

impl From<RemoteError> for UnitError {
    fn from(error: RemoteError) -> Self {
        UnitError::external(error)
    }
}

impl<L: Link + Send + 'static> ExternalUnit for RemoteUnit<L> {
    fn name(&self) -> &str {
        RemoteUnit::name(self)
    }

    fn link_report(&self) -> Option<String> {
        Some(format!(
            "link `{}` ({}): {}",
            self.name(),
            self.peer(),
            self.stats()
        ))
    }

    fn real_only(&self, what: &str) -> UnitError {
        UnitError::from(RemoteError::Usage {
            unit: self.name().to_owned(),
            peer: self.peer().clone(),
            message: format!("{what}: a remote unit carries Real values only"),
        })
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), UnitError> {
        RemoteUnit::setup_experiment(self, tolerance, start, stop);
        Ok(())
    }

    fn enter_initialization_mode(&mut self) -> Result<(), UnitError> {
        RemoteUnit::enter_initialization_mode(self);
        Ok(())
    }

    fn exit_initialization_mode(&mut self) -> Result<(), UnitError> {
        Ok(RemoteUnit::exit_initialization_mode(self)?)
    }

    #[inline]
    fn communication_point(&mut self, time: f64, step: f64) {
        RemoteUnit::communication_point(self, time, step);
    }

    #[inline]
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), UnitError> {
        Ok(RemoteUnit::get_real(self, vrs, values)?)
    }

    #[inline]
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
        Ok(RemoteUnit::set_real(self, vrs, values)?)
    }

    #[inline]
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), UnitError> {
        Ok(RemoteUnit::do_step(self, time, step)?)
    }

    fn terminate(&mut self) -> Result<(), UnitError> {
        Ok(RemoteUnit::terminate(self)?)
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
