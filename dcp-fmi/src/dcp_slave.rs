//! `fmu-master serve FMU --dcp --bind ADDR`: any FMI 2.0 co-simulation FMU as a DCP 1.0 slave over
//! UDP/IPv4, and `fmu-master dcp-description FMU`: its DCP slave description.
//!
//! The description is generated from the modelDescription: every Real input and output (Float64),
//! every non-constant parameter (Real → Float64, Integer/Enumeration → Int32, Boolean → Uint8); the
//! DCP value reference of a variable is its 1-based index in ModelVariables (FMI value references
//! may alias, DCP's may not); an output's `Dependencies/Run` lists the inputs it depends on
//! (ModelStructure). Operating modes NRT and SRT; the resolution is free (`fixed="false"`, the
//! master sets it with CFG_time_res); DAT_input_output is received on the control port.
//!
//! The FMU sees the calls an in-process master makes: STC_configure instantiates it and sets the
//! parameters, STC_initialize calls fmi2SetupExperiment(start 0, no stop time),
//! fmi2EnterInitializationMode and sets the inputs, STC_run fmi2ExitInitializationMode; each NRT
//! STC_do_step sets the inputs and calls fmi2DoStep(k·h, h), and the outputs are read after it (the
//! spec's reading); `--dcp-outputs before-step` reads the outputs of a slave whose outputs depend
//! on its inputs between the two, for lockstep (see [`dcp::slave::Outputs`]).
//! STC_stop calls fmi2Terminate.

use std::io::ErrorKind;
use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use dcp::description::{Causality as DcpCausality, SlaveDescription, Variable};
use dcp::slave::{Model, Outputs, Slave, SlaveConfig, Value};
use dcp::time::Resolution;
use dcp::{DataType, OpMode};
use model_description::{Causality, ModelDescription, Variability, VariableKind};

use crate::fmu::{Fmu, Instance};
use crate::schedule::{reads, Reads};

/// How often the receive loop looks at the stop flag.
const POLL: Duration = Duration::from_millis(100);

/// The DCP uuid of an FMU: its GUID if that is a uuid, else the first 16 bytes of the GUID's
/// SHA-256 (stable, so a description written once keeps matching the served FMU).
pub fn uuid_of(model: &ModelDescription) -> [u8; 16] {
    if let Some(uuid) = dcp::description::parse_uuid(&model.guid) {
        return uuid;
    }
    use sha2::Digest;
    let digest = sha2::Sha256::digest(model.guid.as_bytes());
    let mut uuid = [0u8; 16];
    uuid.copy_from_slice(&digest[..16]);
    uuid
}

/// The DCP slave description of an FMU served at `address` (host and port written into it when
/// given).
pub fn describe(model: &ModelDescription, address: Option<SocketAddr>) -> SlaveDescription {
    let mut variables = Vec::new();
    let real_inputs: Vec<usize> = model
        .model_variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input && matches!(v.kind, VariableKind::Real(_)))
        .map(|(i, _)| i)
        .collect();
    for (index, v) in model.model_variables.iter().enumerate() {
        let vr = index as u64 + 1;
        let (causality, data_type, start) = match (&v.causality, &v.kind) {
            (Causality::Input, VariableKind::Real(r)) => (
                DcpCausality::Input,
                DataType::Float64,
                Some(format!("{:?}", r.start.unwrap_or(0.0))),
            ),
            (Causality::Output, VariableKind::Real(r)) => (
                DcpCausality::Output,
                DataType::Float64,
                r.start.map(|s| format!("{s:?}")),
            ),
            (Causality::Parameter, kind) if v.variability != Variability::Constant => match kind {
                VariableKind::Real(r) => (
                    DcpCausality::Parameter,
                    DataType::Float64,
                    Some(format!("{:?}", r.start.unwrap_or(0.0))),
                ),
                VariableKind::Integer(i) => (
                    DcpCausality::Parameter,
                    DataType::Int32,
                    Some(i.start.unwrap_or(0).to_string()),
                ),
                VariableKind::Enumeration(e) => (
                    DcpCausality::Parameter,
                    DataType::Int32,
                    Some(e.start.unwrap_or(1).to_string()),
                ),
                VariableKind::Boolean { start, .. } => (
                    DcpCausality::Parameter,
                    DataType::Uint8,
                    Some(u8::from(start.unwrap_or(false)).to_string()),
                ),
                VariableKind::String { .. } => continue,
            },
            _ => continue,
        };
        let depends_on = if causality == DcpCausality::Output {
            let list: Vec<usize> = match reads(model, index) {
                Reads::Nothing => Vec::new(),
                Reads::Inputs(list) => list,
                Reads::AllInputs => real_inputs.clone(),
            };
            list.into_iter()
                .filter(|i| real_inputs.contains(i))
                .map(|i| i as u64 + 1)
                .collect()
        } else {
            Vec::new()
        };
        variables.push(Variable {
            name: v.name.clone(),
            value_reference: vr,
            description: v.description.clone(),
            causality,
            data_type,
            start,
            depends_on,
        });
    }
    SlaveDescription {
        name: model.model_name.clone(),
        uuid: uuid_of(model),
        description: Some(format!(
            "the FMU {} served by fmu-master serve --dcp",
            model.model_name
        )),
        generation_tool: Some(format!("fmu-master {}", env!("CARGO_PKG_VERSION"))),
        op_modes: vec![OpMode::Srt, OpMode::Nrt],
        resolution: Resolution {
            numerator: 1,
            denominator: 1000,
        },
        resolution_fixed: false,
        control_host: address.map(|a| a.ip().to_string()),
        control_port: address.map(|a| a.port()),
        data_port: address.map(|a| a.port()),
        variables,
    }
}

/// The engine's fixed side for a description, served on `port`. `outputs` applies to a slave with
/// direct feedthrough; a slave without sends its outputs after the step either way.
pub fn slave_config(description: &SlaveDescription, port: u16, outputs: Outputs) -> SlaveConfig {
    let of = |c: DcpCausality| {
        description
            .variables
            .iter()
            .filter(move |v| v.causality == c)
    };
    let inputs: Vec<u64> = of(DcpCausality::Input).map(|v| v.value_reference).collect();
    let feedthrough = of(DcpCausality::Output).any(|v| !v.depends_on.is_empty());
    SlaveConfig {
        uuid: description.uuid,
        op_modes: description.op_modes.clone(),
        input_starts: of(DcpCausality::Input)
            .map(|v| {
                v.start
                    .as_deref()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(0.0)
            })
            .collect(),
        inputs,
        outputs: of(DcpCausality::Output)
            .map(|v| v.value_reference)
            .collect(),
        parameters: of(DcpCausality::Parameter)
            .map(|v| (v.value_reference, v.data_type))
            .collect(),
        outputs_after: if feedthrough {
            outputs
        } else {
            Outputs::AfterStep
        },
        default_resolution: description.resolution,
        data_port: port,
    }
}

/// An FMU instance behind the DCP engine.
pub struct FmuModel {
    fmu: Fmu,
    logging: bool,
    instance: Option<Instance>,
    input_vrs: Vec<u32>,
    output_vrs: Vec<u32>,
}

impl FmuModel {
    pub fn new(fmu: Fmu, description: &SlaveDescription, logging: bool) -> FmuModel {
        let model = fmu.model_description();
        let fmi_vr =
            |v: &Variable| model.model_variables[v.value_reference as usize - 1].value_reference;
        let of = |c: DcpCausality| {
            description
                .variables
                .iter()
                .filter(|v| v.causality == c)
                .map(fmi_vr)
                .collect::<Vec<_>>()
        };
        let input_vrs = of(DcpCausality::Input);
        let output_vrs = of(DcpCausality::Output);
        FmuModel {
            fmu,
            logging,
            instance: None,
            input_vrs,
            output_vrs,
        }
    }

    fn instance(&mut self) -> Result<&mut Instance, String> {
        self.instance
            .as_mut()
            .ok_or_else(|| "the FMU is not instantiated (STC_configure first)".to_owned())
    }
}

fn call(r: Result<(), crate::fmu::CallError>) -> Result<(), String> {
    r.map_err(|e| e.to_string())
}

impl Model for FmuModel {
    fn configure(&mut self, parameters: &[(u64, Value)]) -> Result<(), String> {
        self.instance = None;
        let model = self.fmu.model_description();
        let name = format!("dcp_{}", model.model_name);
        let mut reals = (Vec::new(), Vec::new());
        let mut integers = (Vec::new(), Vec::new());
        let mut booleans = (Vec::new(), Vec::new());
        for (vr, value) in parameters {
            let variable = model
                .model_variables
                .get((*vr as usize).wrapping_sub(1))
                .ok_or_else(|| format!("no variable with DCP value reference {vr}"))?;
            let fmi = variable.value_reference;
            match (&variable.kind, value) {
                (VariableKind::Real(_), Value::Real(v)) => {
                    reals.0.push(fmi);
                    reals.1.push(*v);
                }
                (VariableKind::Integer(_) | VariableKind::Enumeration(_), Value::Integer(v)) => {
                    integers.0.push(fmi);
                    integers.1.push(i32::try_from(*v).map_err(|_| {
                        format!("`{}` = {v} is not a 32-bit integer", variable.name)
                    })?);
                }
                (VariableKind::Boolean { .. }, Value::Integer(v)) => {
                    booleans.0.push(fmi);
                    booleans.1.push(i32::from(*v != 0));
                }
                _ => {
                    return Err(format!(
                        "`{}`: value {value:?} of the wrong type",
                        variable.name
                    ))
                }
            }
        }
        let mut instance = self
            .fmu
            .instantiate(&name, self.logging)
            .map_err(|e| e.to_string())?;
        if !reals.0.is_empty() {
            call(instance.set_real(&reals.0, &reals.1))?;
        }
        if !integers.0.is_empty() {
            call(instance.set_integer(&integers.0, &integers.1))?;
        }
        if !booleans.0.is_empty() {
            call(instance.set_boolean(&booleans.0, &booleans.1))?;
        }
        self.instance = Some(instance);
        Ok(())
    }

    fn initialize(&mut self, _inputs: &[u64], values: &[f64]) -> Result<(), String> {
        let vrs = self.input_vrs.clone();
        let instance = self.instance()?;
        call(instance.setup_experiment(None, 0.0, None))?;
        call(instance.enter_initialization_mode())?;
        if !vrs.is_empty() {
            call(instance.set_real(&vrs, values))?;
        }
        Ok(())
    }

    fn set_inputs(&mut self, _inputs: &[u64], values: &[f64]) -> Result<(), String> {
        if self.input_vrs.is_empty() {
            return Ok(());
        }
        let instance = self.instance.as_mut().ok_or("not instantiated")?;
        call(instance.set_real(&self.input_vrs, values))
    }

    fn get_outputs(&mut self, _outputs: &[u64], values: &mut [f64]) -> Result<(), String> {
        if self.output_vrs.is_empty() {
            return Ok(());
        }
        let instance = self.instance.as_mut().ok_or("not instantiated")?;
        call(instance.get_real(&self.output_vrs, values))
    }

    fn run(&mut self) -> Result<(), String> {
        call(self.instance()?.exit_initialization_mode())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        call(self.instance()?.do_step(time, step))
    }

    fn stop(&mut self) {
        if let Some(mut instance) = self.instance.take() {
            // Terminate, then free: a restarted session gets a fresh instance at STC_configure.
            let _ = instance.terminate();
        }
    }
}

/// An FMU served as a DCP slave on a UDP socket.
pub struct DcpServer {
    socket: UdpSocket,
    slave: Slave,
    model: FmuModel,
    description: SlaveDescription,
    receive: Box<[u8]>,
    verbose: bool,
}

impl DcpServer {
    /// Binds `address` (IPv4; port 0: the OS picks one, see [`DcpServer::local_addr`]); `outputs`:
    /// when a feedthrough slave reads the outputs it sends after STC_do_step.
    pub fn bind(
        fmu: Fmu,
        address: SocketAddr,
        logging: bool,
        outputs: Outputs,
    ) -> std::io::Result<DcpServer> {
        if !address.is_ipv4() {
            return Err(std::io::Error::new(
                ErrorKind::InvalidInput,
                "DCP runs over UDP/IPv4: bind an IPv4 address",
            ));
        }
        let socket = UdpSocket::bind(address)?;
        let local = socket.local_addr()?;
        let description = describe(fmu.model_description(), Some(local));
        let slave = Slave::new(slave_config(&description, local.port(), outputs));
        let model = FmuModel::new(fmu, &description, logging);
        Ok(DcpServer {
            socket,
            slave,
            model,
            description,
            receive: vec![0u8; dcp::MAX_PDU_SIZE + 1].into_boxed_slice(),
            verbose: true,
        })
    }

    /// No notices on stderr (library use).
    pub fn quiet(mut self) -> Self {
        self.verbose = false;
        self
    }

    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// The slave description of the served FMU, with this server's address.
    pub fn description(&self) -> &SlaveDescription {
        &self.description
    }

    pub fn counters(&self) -> &dcp::slave::Counters {
        &self.slave.counters
    }

    /// Answers PDUs until `stop` is set, or (with `once`) until the first session deregisters.
    pub fn run(&mut self, stop: &AtomicBool, once: bool) -> std::io::Result<()> {
        let mut state = self.slave.state();
        while !stop.load(Ordering::Relaxed) {
            let now = Instant::now();
            let wait = match self.slave.next_due() {
                Some(due) if due <= now => None,
                Some(due) => Some((due - now).min(POLL)),
                None => Some(POLL),
            };
            if let Some(wait) = wait {
                self.socket
                    .set_read_timeout(Some(wait.max(Duration::from_micros(50))))?;
                match self.socket.recv_from(&mut self.receive) {
                    Ok((length, from)) => {
                        let out = self
                            .slave
                            .handle(&self.receive[..length], from, &mut self.model);
                        for o in out {
                            self.send(&o.bytes, o.to);
                        }
                    }
                    Err(e)
                        if matches!(
                            e.kind(),
                            ErrorKind::WouldBlock
                                | ErrorKind::TimedOut
                                | ErrorKind::Interrupted
                                | ErrorKind::ConnectionRefused
                        ) => {}
                    Err(e) => return Err(e),
                }
            }
            for o in self.slave.tick(Instant::now(), &mut self.model) {
                self.send(&o.bytes, o.to);
            }
            let now_state = self.slave.state();
            if now_state != state {
                if self.verbose {
                    if let Some(error) = self.slave.last_error.take() {
                        eprintln!("serve --dcp: the model failed: {error}");
                    }
                    if now_state == dcp::State::Configuration && state == dcp::State::Alive {
                        if let Some(master) = self.slave.master() {
                            eprintln!(
                                "serve --dcp: registered by {master} ({})",
                                self.slave.op_mode().name()
                            );
                        }
                    }
                }
                if now_state == dcp::State::Alive && once && self.slave.counters.sessions > 0 {
                    return Ok(());
                }
                state = now_state;
            }
        }
        Ok(())
    }

    fn send(&self, bytes: &[u8], to: SocketAddr) {
        // A master that went away: nothing to do but go on (the next STC_register starts over).
        let _ = self.socket.send_to(bytes, to);
    }
}
