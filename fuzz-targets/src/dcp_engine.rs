//! The DCP slave engine fed arbitrary PDU sequences, with the state machine's invariants asserted after
//! every datagram:
//! - every PDU the slave sends decodes, and is a response, notification or data PDU, never a request;
//! - a request gets at most one response, sent to its sender; a data PDU gets none;
//! - a datagram changes the state only if it is a request Table 63 lets the slave process in the state
//!   it was in (a refused or malformed one changes nothing);
//! - an RSP_nack leaves state and operating mode as they were;
//! - the model is stepped only with a finite positive step, and sees arrays of the configured sizes.

use std::net::SocketAddr;

use dcp::pdu::Family;
use dcp::slave::{Model, Outputs, Slave, SlaveConfig, Value};
use dcp::state::{reception, Reception};
use dcp::time::Resolution;
use dcp::{DataType, OpMode, Pdu, PduType, State};

use crate::bytes::Bytes;

pub const UUID: [u8; 16] = *b"fuzz-dcp-slave-1";
const INPUTS: [u64; 2] = [1, 2];
const OUTPUTS: [u64; 2] = [3, 4];

/// The slave the target drives: two Float64 inputs and outputs, a Float64 and an Int32 parameter.
pub fn config(feedthrough: bool) -> SlaveConfig {
    SlaveConfig {
        uuid: UUID,
        op_modes: vec![OpMode::Nrt, OpMode::Srt],
        inputs: INPUTS.to_vec(),
        input_starts: vec![0.5, -1.0],
        outputs: OUTPUTS.to_vec(),
        parameters: vec![(5, DataType::Float64), (6, DataType::Int32)],
        // The old `feedthrough` slave read its outputs before the step: Outputs::BeforeStep now.
        outputs_after: if feedthrough {
            Outputs::BeforeStep
        } else {
            Outputs::AfterStep
        },
        default_resolution: Resolution {
            numerator: 1,
            denominator: 100,
        },
        data_port: 40_001,
    }
}

/// A model that fails where the input says, and checks what the slave hands it.
struct Double {
    /// Bit i: call i (configure, initialize, set_inputs, get_outputs, run, do_step) fails.
    fail: u8,
    state: f64,
}

impl Double {
    fn result(&self, bit: u8) -> Result<(), String> {
        if self.fail & (1 << bit) != 0 {
            Err(format!("injected failure {bit}"))
        } else {
            Ok(())
        }
    }
}

impl Model for Double {
    fn configure(&mut self, parameters: &[(u64, Value)]) -> Result<(), String> {
        assert!(parameters.iter().all(|(vr, _)| *vr == 5 || *vr == 6));
        self.result(0)
    }
    fn initialize(&mut self, inputs: &[u64], values: &[f64]) -> Result<(), String> {
        assert_eq!(inputs.len(), values.len());
        self.result(1)
    }
    fn set_inputs(&mut self, inputs: &[u64], values: &[f64]) -> Result<(), String> {
        assert_eq!(inputs.len(), values.len());
        assert!(inputs.iter().all(|vr| INPUTS.contains(vr)));
        self.result(2)
    }
    fn get_outputs(&mut self, outputs: &[u64], values: &mut [f64]) -> Result<(), String> {
        assert_eq!(outputs.len(), values.len());
        assert!(outputs.iter().all(|vr| OUTPUTS.contains(vr)));
        values.fill(self.state);
        self.result(3)
    }
    fn run(&mut self) -> Result<(), String> {
        self.result(4)
    }
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        assert!(step.is_finite() && step > 0.0, "do_step({time}, {step})");
        assert!(time.is_finite() && time >= 0.0, "do_step({time}, {step})");
        self.state += step;
        self.result(5)
    }
    fn stop(&mut self) {}
}

/// The two peers datagrams come from: the master, and a stranger.
fn peer(which: u8) -> SocketAddr {
    if which & 1 == 0 {
        "127.0.0.1:40000".parse().unwrap()
    } else {
        "127.0.0.2:40000".parse().unwrap()
    }
}

/// Input: a flags byte (failures, feedthrough), then frames of `[control][length][bytes]`. Control bit
/// 0 picks the sender; with bit 1 the frame's `pdu_seq_id` (bytes 1–2) is replaced by the harness's
/// running counter, so that sequences reach the deep states.
pub fn dcp_slave_engine(data: &[u8]) {
    let mut input = Bytes::new(data);
    let flags = input.u8();
    let mut model = Double {
        fail: input.u8() & 0x3f,
        state: 0.0,
    };
    let mut slave = Slave::new(config(flags & 1 == 1));
    let mut seq: u16 = 0;
    let mut datagrams = 0;
    while !input.is_empty() {
        let control = input.u8();
        let mut bytes = input.frame().to_vec();
        if control & 2 != 0 && bytes.len() >= 3 {
            bytes[1..3].copy_from_slice(&seq.to_le_bytes());
            seq = seq.wrapping_add(1);
        }
        let from = peer(control);
        let (state, mode) = (slave.state(), slave.op_mode());
        let out = slave.handle(&bytes, from, &mut model);
        datagrams += 1;
        check(&bytes, from, state, mode, &slave, &out);
    }
    assert_eq!(slave.counters.datagrams, datagrams);
}

fn check(
    bytes: &[u8],
    from: SocketAddr,
    state: State,
    mode: OpMode,
    slave: &Slave,
    out: &[dcp::slave::Outgoing],
) {
    let kind = bytes.first().and_then(|&id| PduType::from_id(id));
    let mut responses = 0;
    let mut nacked = false;
    for o in out {
        let pdu = Pdu::decode(&o.bytes)
            .unwrap_or_else(|e| panic!("the slave sent a PDU that does not decode: {e}"));
        match pdu.kind().family() {
            Family::Request => panic!("the slave sent a request: {pdu:?}"),
            Family::Response => {
                responses += 1;
                assert_eq!(o.to, from, "a response to someone else: {pdu:?}");
                nacked |= matches!(pdu, Pdu::RspNack { .. });
            }
            Family::Notification | Family::Data => {}
        }
    }
    let request = kind.filter(|k| k.family() == Family::Request);
    assert!(
        responses <= usize::from(request.is_some()),
        "{responses} responses to {kind:?}"
    );
    if slave.state() != state {
        let k = request.unwrap_or_else(|| {
            panic!(
                "{kind:?} changed the state {state} → {} without being a request",
                slave.state()
            )
        });
        assert_eq!(
            reception(k, state, mode),
            Reception::Process,
            "{k} changed the state {state} → {} though Table 63 refuses it there",
            slave.state()
        );
    }
    if nacked {
        assert_eq!(slave.state(), state, "an RSP_nack changed the state");
        assert_eq!(
            slave.op_mode(),
            mode,
            "an RSP_nack changed the operating mode"
        );
    }
}

/// A seed for the engine: a whole NRT session from registration to a few steps and a stop, every frame
/// with the harness's sequence numbers (control bit 1).
pub fn session_seed() -> Vec<u8> {
    let receiver = 1;
    let stc = |kind, state: State| Pdu::Stc {
        kind,
        seq: 0,
        receiver,
        state_id: state as u8,
    };
    let pdus = vec![
        Pdu::StcRegister {
            seq: 0,
            receiver,
            state_id: State::Alive as u8,
            slave_uuid: UUID,
            op_mode: OpMode::Nrt as u8,
            major_version: 1,
            minor_version: 0,
        },
        Pdu::CfgTimeRes {
            seq: 0,
            receiver,
            numerator: 1,
            denominator: 100,
        },
        Pdu::CfgInput {
            seq: 0,
            receiver,
            data_id: 1,
            pos: 0,
            target_vr: INPUTS[0],
            source_data_type: DataType::Float64 as u8,
        },
        Pdu::CfgOutput {
            seq: 0,
            receiver,
            data_id: 2,
            pos: 0,
            source_vr: OUTPUTS[0],
        },
        Pdu::CfgSteps {
            seq: 0,
            receiver,
            steps: 1,
            data_id: 2,
        },
        Pdu::CfgParameter {
            seq: 0,
            receiver,
            parameter_vr: 5,
            source_data_type: DataType::Float64 as u8,
            payload: 2.5f64.to_le_bytes().to_vec(),
        },
        stc(PduType::StcPrepare, State::Configuration),
        stc(PduType::StcConfigure, State::Prepared),
        stc(PduType::StcInitialize, State::Configured),
        stc(PduType::StcSendOutputs, State::Initialized),
        Pdu::StcRun {
            seq: 0,
            receiver,
            state_id: State::Configured as u8,
            time: 0,
        },
        Pdu::StcDoStep {
            seq: 0,
            receiver,
            state_id: State::Running as u8,
            steps: 1,
        },
        stc(PduType::StcSendOutputs, State::Computed),
        stc(PduType::StcStop, State::Running),
        stc(PduType::StcDeregister, State::Stopped),
    ];
    let mut seed = vec![0, 0];
    for pdu in pdus {
        let bytes = pdu.to_bytes();
        seed.push(2);
        seed.push(bytes.len() as u8);
        seed.extend_from_slice(&bytes);
    }
    seed
}
