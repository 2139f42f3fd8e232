//! The unit kind `[units.NAME.serial]`: a [`SerialSpec`], connected as a HILP
//! [`RemoteUnit`] over a [`StreamLink`].

use std::net::TcpStream;
use std::sync::Arc;
use std::time::{Duration, Instant};

use cosim::kind::{DeclaredUnit, RunTimes, UnitKind};
use cosim::scenario::{Scenario, ScenarioError, UnitFile};
use cosim::unit::{ExternalUnit, UnitError};
use hilp::{RemoteError, RemoteUnit};
use model_description::ModelDescription;

use crate::link::{Port, StreamLink};
use crate::{Endpoint, SerialSpec};

/// The unit kind `[units.NAME.serial]`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Serial;

impl UnitKind for Serial {
    fn table(&self) -> &'static str {
        "serial"
    }

    fn what(&self) -> &'static str {
        "a unit over a serial line or TCP (processor in the loop)"
    }

    fn declare(
        &self,
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
    ) -> Result<Box<dyn DeclaredUnit>, ScenarioError> {
        Ok(Box::new(SerialSpec::from_scenario(scenario, name, unit)?))
    }
}

impl SerialSpec {
    /// Opens the endpoint: the device at its rate, or the TCP socket (retried until
    /// [`SerialSpec::connect_patience`], for an emulator that is still starting).
    pub fn open(&self) -> Result<Box<dyn Port>, RemoteError> {
        let io = |context: &'static str, e: std::io::Error| RemoteError::Io {
            unit: self.remote.unit.clone(),
            peer: self.remote.peer.clone(),
            context,
            source: Arc::new(e),
        };
        match &self.endpoint {
            Endpoint::Device { path, baud } => {
                let port = serialport::new(path, *baud)
                    .timeout(self.remote.timeout)
                    .open()
                    .map_err(|e| io("opening the serial device", e.into()))?;
                Ok(Box::new(port))
            }
            Endpoint::Tcp(address) => {
                let give_up = Instant::now() + self.connect_patience();
                loop {
                    match TcpStream::connect(address.as_str()) {
                        Ok(stream) => {
                            stream
                                .set_nodelay(true)
                                .map_err(|e| io("setting TCP_NODELAY", e))?;
                            return Ok(Box::new(stream));
                        }
                        Err(e) if Instant::now() < give_up => {
                            let _ = e;
                            std::thread::sleep(Duration::from_millis(50));
                        }
                        Err(e) => return Err(io("connecting to the TCP endpoint", e)),
                    }
                }
            }
        }
    }

    /// The unit, connected, for a run with communication step `step`.
    pub fn connect(&self, step: f64) -> Result<RemoteUnit<StreamLink>, RemoteError> {
        let label = format!("unit `{}` ({})", self.remote.unit, self.endpoint);
        let link = StreamLink::new(self.open()?, label);
        Ok(RemoteUnit::with_link(self.remote.clone(), step, link))
    }
}

impl DeclaredUnit for SerialSpec {
    fn model_description(&self) -> &ModelDescription {
        self.remote.model_description()
    }

    fn connect(&self, times: RunTimes) -> Result<Box<dyn ExternalUnit>, UnitError> {
        Ok(Box::new(SerialSpec::connect(self, times.step)?))
    }
}
