//! DCP as a unit kind of the cosim master: `[units.NAME.dcp]` declares a [`DcpSpec`], connected as a
//! [`DcpUnit`].

use cosim::kind::{DeclaredUnit, RunTimes, UnitKind};
use cosim::scenario::{Scenario, ScenarioError, UnitFile};
use cosim::unit::{ExternalUnit, UnitError};
use model_description::ModelDescription;

use crate::{DcpSpec, DcpUnit, RemoteError};

/// The unit kind `[units.NAME.dcp]`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Dcp;

impl UnitKind for Dcp {
    fn table(&self) -> &'static str {
        "dcp"
    }

    fn what(&self) -> &'static str {
        "a DCP slave"
    }

    fn declare(
        &self,
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
    ) -> Result<Box<dyn DeclaredUnit>, ScenarioError> {
        Ok(Box::new(DcpSpec::from_scenario(scenario, name, unit)?))
    }
}

impl DeclaredUnit for DcpSpec {
    fn model_description(&self) -> &ModelDescription {
        DcpSpec::model_description(self)
    }

    fn connect(&self, times: RunTimes) -> Result<Box<dyn ExternalUnit>, UnitError> {
        let unit = DcpUnit::connect(self.clone(), times.start_time, times.stop_time, times.step)
            .map_err(UnitError::external)?;
        Ok(Box::new(unit))
    }
}

/// `?` on the unit's calls.
fn external(result: Result<(), RemoteError>) -> Result<(), UnitError> {
    result.map_err(UnitError::external)
}

impl ExternalUnit for DcpUnit {
    fn name(&self) -> &str {
        DcpUnit::name(self)
    }

    fn link_report(&self) -> Option<String> {
        Some(format!(
            "link `{}` ({}): {}",
            self.name(),
            self.peer(),
            self.stats()
        ))
    }

    fn unpaced_warning(&self) -> Option<String> {
        (self.mode() == dcp::OpMode::Srt).then(|| {
            format!(
                "DCP unit `{}` runs in SRT (on its own clock) but this run is not paced: add --realtime",
                self.name()
            )
        })
    }

    fn real_only(&self, what: &str) -> UnitError {
        UnitError::external(RemoteError::Usage {
            unit: self.name().to_owned(),
            peer: self.peer().into(),
            message: format!("{what}: a remote unit carries Real values only"),
        })
    }

    fn setup_experiment(
        &mut self,
        _tolerance: Option<f64>,
        start: f64,
        _stop: Option<f64>,
    ) -> Result<(), UnitError> {
        external(DcpUnit::setup_experiment(self, start))
    }

    fn enter_initialization_mode(&mut self) -> Result<(), UnitError> {
        Ok(())
    }

    fn exit_initialization_mode(&mut self) -> Result<(), UnitError> {
        external(DcpUnit::exit_initialization_mode(self))
    }

    #[inline]
    fn communication_point(&mut self, time: f64, step: f64) {
        DcpUnit::communication_point(self, time, step);
    }

    #[inline]
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), UnitError> {
        external(DcpUnit::get_real(self, vrs, values))
    }

    #[inline]
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
        external(DcpUnit::set_real(self, vrs, values))
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
        external(DcpUnit::set_integer(self, vrs, values))
    }

    #[inline]
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), UnitError> {
        external(DcpUnit::do_step(self, time, step))
    }

    fn terminate(&mut self) -> Result<(), UnitError> {
        external(DcpUnit::terminate(self))
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
