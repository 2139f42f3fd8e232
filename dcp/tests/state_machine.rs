//! The slave state machine against the specification's Table 63 (allowed PDUs per state),
//! transcribed here cell by cell, and the slave engine against it: in every state it can rest in,
//! every request PDU is either accepted or refused with the error code Table 107 orders first.

use std::net::SocketAddr;

use dcp::pdu::{NetworkInformation, Pdu, PduType};
use dcp::slave::{Model, Outputs, Slave, SlaveConfig, Value};
use dcp::state::{reception, Reception};
use dcp::time::Resolution;
use dcp::{DataType, ErrorCode, OpMode, State};

/// Table 63, rows in the spec's order, columns ALIVE … ERRORRESOLVED (Table 13 order). Literals
/// (Table 64): R receive; 1 only in NRT; 2 only in SRT/HRT; 3, 5, 6, 7 data received and used;
/// 4 data received but not considered; S send only (not received); - empty.
const TABLE_63: &[(&str, [&str; 19])] = &[
    (
        "STC_register",
        [
            "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "STC_deregister",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "R",
            "-", "R",
        ],
    ),
    (
        "STC_prepare",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "STC_configure",
        [
            "-", "-", "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "STC_initialize",
        [
            "-", "-", "-", "-", "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "STC_run",
        [
            "-", "-", "-", "-", "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "STC_do_step",
        [
            "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "1", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "STC_send_outputs",
        [
            "-", "-", "-", "-", "-", "-", "-", "R", "-", "-", "-", "-", "-", "1", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "STC_stop",
        [
            "-", "-", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "-", "-",
            "-", "-",
        ],
    ),
    (
        "STC_reset",
        [
            "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "R",
            "-", "R",
        ],
    ),
    ("RSP_ack", ["S"; 19]),
    ("RSP_nack", ["S"; 19]),
    ("RSP_state_ack", ["S"; 19]),
    (
        "RSP_error_ack",
        [
            "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "S", "S",
        ],
    ),
    (
        "RSP_log_ack",
        [
            "-", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S",
            "S", "S",
        ],
    ),
    ("NTF_state_changed", ["S"; 19]),
    (
        "NTF_log",
        [
            "-", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S", "S",
            "S", "S",
        ],
    ),
    ("INF_state", ["R"; 19]),
    (
        "INF_error",
        [
            "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "R", "R",
        ],
    ),
    (
        "INF_log",
        [
            "-", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R", "R",
            "R", "R",
        ],
    ),
    (
        "CFG_steps",
        [
            "-", "2", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_time_res",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_input",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_output",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_clear",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_target_network_information",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_source_network_information",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_tunable_parameter",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_parameter",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_param_network_information",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_logging",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "CFG_scope",
        [
            "-", "R", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-", "-",
            "-", "-",
        ],
    ),
    (
        "DAT_input_output",
        [
            "-", "-", "-", "-", "-", "R", "3", "R", "6", "6", "6", "6", "6", "6", "7", "4", "4",
            "4", "4",
        ],
    ),
    (
        "DAT_parameter",
        [
            "-", "-", "-", "-", "-", "R", "R", "R", "5", "5", "5", "5", "5", "5", "5", "4", "4",
            "4", "4",
        ],
    ),
];

/// Where the spec speaks twice, the engine follows the state transition tables and the PDU texts
/// (as DCPLib does) over Table 63: these cells, each with the text it comes from.
const AMENDMENTS: &[(&str, State, &str, &str)] = &[
    (
        "STC_run",
        State::Synchronized,
        "R",
        "§3.3.7.6: SYNCHRONIZING → RUNNING, \"the actual simulation experiment must start\"",
    ),
    (
        "STC_do_step",
        State::Synchronizing,
        "1",
        "Table 47: SYNCHRONIZING → COMPUTING",
    ),
    (
        "STC_do_step",
        State::Synchronized,
        "1",
        "Table 47: SYNCHRONIZED → COMPUTING",
    ),
    (
        "CFG_steps",
        State::Configuration,
        "R",
        "Table 105: INCOMPLETE_CONFIG_STEPS for every output data_id, in every mode",
    ),
];

/// The cell of Table 63 for `name` in `state`, amended.
fn cell(name: &str, state: State) -> &'static str {
    if let Some((.., c, _)) = AMENDMENTS
        .iter()
        .find(|(n, s, ..)| *n == name && *s == state)
    {
        return c;
    }
    TABLE_63
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, cells)| cells[state as usize])
        .unwrap_or_else(|| panic!("no row {name}"))
}

fn kind(name: &str) -> PduType {
    PduType::ALL
        .iter()
        .copied()
        .find(|k| k.name() == name)
        .unwrap_or_else(|| panic!("no PDU type {name}"))
}

/// What a cell means for a receiving slave in `mode`.
fn expected(cell: &str, mode: OpMode) -> Reception {
    match cell {
        "R" | "3" | "5" | "6" | "7" => Reception::Process,
        "1" if mode == OpMode::Nrt => Reception::Process,
        "2" if mode != OpMode::Nrt => Reception::Process,
        "4" => Reception::Ignore,
        _ => Reception::NotAllowed,
    }
}

#[test]
fn reception_is_table_63_for_every_state_and_pdu() {
    assert_eq!(
        TABLE_63.len(),
        PduType::ALL.len(),
        "every PDU type has a row"
    );
    for mode in [OpMode::Nrt, OpMode::Srt] {
        for (name, _) in TABLE_63 {
            for state in State::ALL {
                assert_eq!(
                    reception(kind(name), state, mode),
                    expected(cell(name, state), mode),
                    "{name} in {state} ({})",
                    mode.name()
                );
            }
        }
    }
}

/// A model that records calls and can be told to fail its steps.
#[derive(Default)]
struct Recorder {
    calls: Vec<String>,
    fail_steps: bool,
    input: f64,
}

impl Model for Recorder {
    fn configure(&mut self, parameters: &[(u64, Value)]) -> Result<(), String> {
        self.calls.push(format!("configure {parameters:?}"));
        Ok(())
    }
    fn initialize(&mut self, _inputs: &[u64], values: &[f64]) -> Result<(), String> {
        self.calls.push(format!("initialize {values:?}"));
        self.input = values[0];
        Ok(())
    }
    fn set_inputs(&mut self, _inputs: &[u64], values: &[f64]) -> Result<(), String> {
        self.input = values[0];
        Ok(())
    }
    fn get_outputs(&mut self, _outputs: &[u64], values: &mut [f64]) -> Result<(), String> {
        values[0] = 2.0 * self.input;
        Ok(())
    }
    fn run(&mut self) -> Result<(), String> {
        self.calls.push("run".into());
        Ok(())
    }
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        self.calls.push(format!("do_step {time} {step}"));
        if self.fail_steps {
            Err("the model diverged".into())
        } else {
            Ok(())
        }
    }
    fn stop(&mut self) {
        self.calls.push("stop".into());
    }
}

const UUID: [u8; 16] = [7; 16];
const PORT: u16 = 40000;
const IN_VR: u64 = 10;
const OUT_VR: u64 = 20;
const PARAM_VR: u64 = 30;

fn master() -> SocketAddr {
    "127.0.0.1:50000".parse().unwrap()
}

fn config() -> SlaveConfig {
    SlaveConfig {
        uuid: UUID,
        op_modes: vec![OpMode::Nrt, OpMode::Srt],
        inputs: vec![IN_VR],
        input_starts: vec![0.5],
        outputs: vec![OUT_VR],
        parameters: vec![(PARAM_VR, DataType::Int32)],
        outputs_after: Outputs::AfterStep,
        default_resolution: Resolution {
            numerator: 1,
            denominator: 100,
        },
        data_port: PORT,
    }
}

/// A slave, its model, and the master's next sequence number.
struct Rig {
    slave: Slave,
    model: Recorder,
    seq: u16,
}

impl Rig {
    fn new() -> Rig {
        Rig {
            slave: Slave::new(config()),
            model: Recorder::default(),
            seq: 0,
        }
    }

    /// Sends `pdu` (its sequence replaced by the next one unless `keep_seq`) and returns the replies.
    fn send_raw(&mut self, bytes: &[u8]) -> Vec<Pdu> {
        self.slave
            .handle(bytes, master(), &mut self.model)
            .into_iter()
            .map(|o| Pdu::decode(&o.bytes).unwrap())
            .collect()
    }

    fn next(&mut self) -> u16 {
        let s = self.seq;
        self.seq = self.seq.wrapping_add(1);
        s
    }

    fn stc(&mut self, kind: PduType) -> Vec<Pdu> {
        let seq = self.next();
        let state_id = self.slave.state() as u8;
        let bytes = request(kind, seq, state_id);
        self.send_raw(&bytes)
    }

    fn expect_ack(&mut self, kind: PduType) {
        let replies = self.stc(kind);
        assert!(
            matches!(replies.first(), Some(Pdu::RspAck { .. })),
            "{kind} in {}: {replies:?}",
            self.slave.state()
        );
    }

    /// Brings a fresh slave (NRT) to `state` by the protocol.
    fn at(state: State) -> Rig {
        let mut rig = Rig::new();
        let path: &[PduType] = match state {
            State::Alive => &[],
            State::Configuration => &[PduType::StcRegister],
            State::Prepared => &[PduType::StcRegister, PduType::CfgClear, PduType::StcPrepare],
            State::Configured => &[
                PduType::StcRegister,
                PduType::CfgClear,
                PduType::StcPrepare,
                PduType::StcConfigure,
            ],
            State::Initialized => &[
                PduType::StcRegister,
                PduType::CfgClear,
                PduType::StcPrepare,
                PduType::StcConfigure,
                PduType::StcInitialize,
            ],
            State::Synchronized => &[
                PduType::StcRegister,
                PduType::CfgClear,
                PduType::StcPrepare,
                PduType::StcConfigure,
                PduType::StcInitialize,
                PduType::StcSendOutputs,
                PduType::StcRun,
            ],
            State::Running | State::Computed | State::Stopped | State::ErrorResolved => &[
                PduType::StcRegister,
                PduType::CfgClear,
                PduType::StcPrepare,
                PduType::StcConfigure,
                PduType::StcInitialize,
                PduType::StcSendOutputs,
                PduType::StcRun,
                PduType::StcRun,
            ],
            other => panic!("{other} is transient in this slave"),
        };
        for &kind in path {
            if kind == PduType::CfgClear {
                rig.configure_data();
            } else {
                rig.expect_ack(kind);
            }
        }
        match state {
            State::Computed => rig.expect_ack(PduType::StcDoStep),
            State::Stopped => rig.expect_ack(PduType::StcStop),
            State::ErrorResolved => {
                rig.model.fail_steps = true;
                rig.expect_ack(PduType::StcDoStep);
                rig.model.fail_steps = false;
            }
            _ => {}
        }
        assert_eq!(rig.slave.state(), state);
        rig
    }

    /// The configuration of one input (data_id 1) and one output (data_id 2).
    fn configure_data(&mut self) {
        for kind in [
            PduType::CfgTimeRes,
            PduType::CfgInput,
            PduType::CfgOutput,
            PduType::CfgScope,
            PduType::CfgSourceNetworkInformation,
            PduType::CfgTargetNetworkInformation,
            PduType::CfgParameter,
        ] {
            self.expect_ack(kind);
        }
        let seq = self.next();
        let scope = Pdu::CfgScope {
            seq,
            receiver: 1,
            data_id: 2,
            scope: 0,
        };
        let replies = self.send_raw(&scope.to_bytes());
        assert!(matches!(replies[0], Pdu::RspAck { .. }));
    }
}

/// A well-formed request of `kind` with valid fields for this slave.
fn request(kind: PduType, seq: u16, state_id: u8) -> Vec<u8> {
    let receiver = 1;
    let pdu = match kind {
        PduType::StcRegister => Pdu::StcRegister {
            seq,
            receiver,
            state_id,
            slave_uuid: UUID,
            op_mode: OpMode::Nrt as u8,
            major_version: 1,
            minor_version: 0,
        },
        PduType::StcRun => Pdu::StcRun {
            seq,
            receiver,
            state_id,
            time: 0,
        },
        PduType::StcDoStep => Pdu::StcDoStep {
            seq,
            receiver,
            state_id,
            steps: 1,
        },
        PduType::StcDeregister
        | PduType::StcPrepare
        | PduType::StcConfigure
        | PduType::StcInitialize
        | PduType::StcSendOutputs
        | PduType::StcStop
        | PduType::StcReset => Pdu::Stc {
            kind,
            seq,
            receiver,
            state_id,
        },
        PduType::InfState | PduType::InfError | PduType::CfgClear => Pdu::Short {
            kind,
            seq,
            receiver,
        },
        PduType::InfLog => Pdu::InfLog {
            seq,
            receiver,
            log_category: 0,
            log_max_num: 1,
        },
        PduType::CfgTimeRes => Pdu::CfgTimeRes {
            seq,
            receiver,
            numerator: 1,
            denominator: 100,
        },
        PduType::CfgSteps => Pdu::CfgSteps {
            seq,
            receiver,
            steps: 1,
            data_id: 2,
        },
        PduType::CfgInput => Pdu::CfgInput {
            seq,
            receiver,
            data_id: 1,
            pos: 0,
            target_vr: IN_VR,
            source_data_type: DataType::Float64 as u8,
        },
        PduType::CfgOutput => Pdu::CfgOutput {
            seq,
            receiver,
            data_id: 2,
            pos: 0,
            source_vr: OUT_VR,
        },
        PduType::CfgSourceNetworkInformation
        | PduType::CfgTargetNetworkInformation
        | PduType::CfgParamNetworkInformation => Pdu::CfgNetworkInformation {
            kind,
            seq,
            receiver,
            id: if kind == PduType::CfgSourceNetworkInformation {
                1
            } else {
                2
            },
            network: NetworkInformation::UdpIpv4 {
                port: if kind == PduType::CfgSourceNetworkInformation {
                    PORT
                } else {
                    50000
                },
                ip: "127.0.0.1".parse().unwrap(),
            },
        },
        PduType::CfgParameter => Pdu::CfgParameter {
            seq,
            receiver,
            parameter_vr: PARAM_VR,
            source_data_type: DataType::Int32 as u8,
            payload: 3i32.to_le_bytes().to_vec(),
        },
        PduType::CfgTunableParameter => Pdu::CfgTunableParameter {
            seq,
            receiver,
            param_id: 1,
            pos: 0,
            parameter_vr: PARAM_VR,
            source_data_type: DataType::Int32 as u8,
        },
        PduType::CfgLogging => Pdu::CfgLogging {
            seq,
            receiver,
            log_category: 0,
            log_level: 3,
            log_mode: 1,
        },
        PduType::CfgScope => Pdu::CfgScope {
            seq,
            receiver,
            data_id: 1,
            scope: 0,
        },
        other => panic!("{other} is not a request"),
    };
    pdu.to_bytes()
}

/// The states this synchronous slave rests in between PDUs (the others are passed through within
/// the handling of one PDU, each reported by NTF_state_changed).
const RESTING: [State; 10] = [
    State::Alive,
    State::Configuration,
    State::Prepared,
    State::Configured,
    State::Initialized,
    State::Synchronized,
    State::Running,
    State::Computed,
    State::Stopped,
    State::ErrorResolved,
];

const UNSUPPORTED: [PduType; 4] = [
    PduType::CfgTunableParameter,
    PduType::CfgParamNetworkInformation,
    PduType::CfgLogging,
    PduType::InfLog,
];

#[test]
fn every_request_in_every_resting_state_is_answered_as_table_63_and_107_say() {
    for state in RESTING {
        for (name, _) in TABLE_63 {
            let kind = kind(name);
            if kind.family() != dcp::pdu::Family::Request {
                continue;
            }
            let mut rig = Rig::at(state);
            let replies = rig.stc(kind);
            let allowed = expected(cell(name, state), OpMode::Nrt) == Reception::Process;
            let first = replies.first().cloned();
            let code = match first {
                Some(Pdu::RspNack { error_code, .. }) => Some(error_code),
                _ => None,
            };
            if UNSUPPORTED.contains(&kind) {
                assert_eq!(
                    code,
                    Some(ErrorCode::NotSupportedPdu as u16),
                    "{name} in {state}"
                );
            } else if allowed {
                assert_ne!(
                    code,
                    Some(ErrorCode::ProtocolErrorPduNotAllowedInThisState as u16),
                    "{name} in {state}: {replies:?}"
                );
                assert!(first.is_some(), "{name} in {state}: no answer");
            } else {
                assert_eq!(
                    code,
                    Some(ErrorCode::ProtocolErrorPduNotAllowedInThisState as u16),
                    "{name} in {state}: {replies:?}"
                );
                assert_eq!(rig.slave.state(), state, "a refused PDU changes nothing");
            }
        }
    }
}

#[test]
fn a_lockstep_session_reports_every_state_and_steps_by_the_resolution() {
    let mut rig = Rig::at(State::Running);
    let replies = rig.stc(PduType::StcDoStep);
    let states: Vec<u8> = replies
        .iter()
        .filter_map(|p| match p {
            Pdu::NtfStateChanged { state_id, .. } => Some(*state_id),
            _ => None,
        })
        .collect();
    assert_eq!(states, [State::Computing as u8, State::Computed as u8]);
    // SENDING_D, the outputs (2 × the input start value 0.5), then RUNNING.
    let replies = rig.stc(PduType::StcSendOutputs);
    assert!(matches!(replies[0], Pdu::RspAck { .. }));
    assert_eq!(
        replies[1],
        Pdu::NtfStateChanged {
            sender: 1,
            state_id: State::SendingD as u8
        }
    );
    assert_eq!(
        replies[2],
        Pdu::Dat {
            kind: PduType::DatInputOutput,
            seq: 1,
            id: 2,
            payload: 1.0f64.to_le_bytes().to_vec()
        }
    );
    assert_eq!(
        replies[3],
        Pdu::NtfStateChanged {
            sender: 1,
            state_id: State::Running as u8
        }
    );
    rig.expect_ack(PduType::StcDoStep);
    // Two steps of one resolution interval (1/100 s) each; the parameter reached configure.
    assert!(rig
        .model
        .calls
        .contains(&"configure [(30, Integer(3))]".to_owned()));
    assert!(rig.model.calls.contains(&"do_step 0 0.01".to_owned()));
    assert!(rig.model.calls.contains(&"do_step 0.01 0.01".to_owned()));
}

#[test]
fn out_of_sequence_and_repeated_requests_get_invalid_sequence_id() {
    let mut rig = Rig::at(State::Configuration);
    // A skipped number.
    let replies = rig.send_raw(&request(PduType::InfState, 5, 0));
    assert_eq!(
        replies,
        [Pdu::RspNack {
            seq: 5,
            sender: 1,
            exp_seq_id: 1,
            error_code: ErrorCode::InvalidSequenceId as u16
        }]
    );
    // The register (sequence 0) again: a duplicate; exp_seq_id tells the master it was executed.
    let replies = rig.send_raw(&request(PduType::StcRegister, 0, 0));
    assert!(matches!(
        replies[0],
        Pdu::RspNack { seq: 0, exp_seq_id: 1, error_code, .. } if error_code == ErrorCode::InvalidSequenceId as u16
    ));
    assert_eq!(rig.slave.state(), State::Configuration);
    // The right number is still accepted.
    let replies = rig.send_raw(&request(PduType::InfState, 1, 0));
    assert_eq!(
        replies,
        [Pdu::RspStateAck {
            seq: 1,
            sender: 1,
            state_id: State::Configuration as u8
        }]
    );
    assert_eq!(rig.slave.counters.nacks_total(), 2);
}

#[test]
fn truncated_malformed_and_misaddressed_pdus() {
    let mut rig = Rig::at(State::Configuration);
    // Fewer than 4 bytes, an unknown type, a response, a notification: dropped without an answer.
    for bytes in [
        vec![0x09, 0x01],
        vec![0x55, 0x01, 0x00, 0x01, 0x00],
        vec![0xB0, 0x01, 0x00, 0x01],
        vec![0xE0, 0x01, 0x01],
        vec![],
    ] {
        assert!(rig.send_raw(&bytes).is_empty(), "{bytes:02X?}");
    }
    assert_eq!(rig.slave.counters.dropped, 5);
    // A wrong receiver: dropped (Table 107 order 1).
    let mut other = request(PduType::InfState, 1, 0);
    other[3] = 9;
    assert!(rig.send_raw(&other).is_empty());
    // From another address than the master's: dropped.
    let stranger: SocketAddr = "127.0.0.1:50001".parse().unwrap();
    assert!(rig
        .slave
        .handle(&request(PduType::InfState, 1, 0), stranger, &mut rig.model)
        .is_empty());
    // A truncated CFG_time_res (11 of 12 bytes; sequence right): INVALID_LENGTH.
    let mut truncated = request(PduType::CfgTimeRes, 1, 0);
    truncated.pop();
    let replies = rig.send_raw(&truncated);
    assert!(matches!(
        replies[0],
        Pdu::RspNack { error_code, exp_seq_id: 2, .. } if error_code == ErrorCode::InvalidLength as u16
    ));
    // Semantics: a time resolution of 0, a wrong state_id, an unknown value reference.
    rig.seq = 2;
    let seq = rig.next();
    let zero = Pdu::CfgTimeRes {
        seq,
        receiver: 1,
        numerator: 0,
        denominator: 100,
    };
    assert!(matches!(
        rig.send_raw(&zero.to_bytes())[0],
        Pdu::RspNack { error_code, .. } if error_code == ErrorCode::InvalidTimeResolution as u16
    ));
    let seq = rig.next();
    assert!(matches!(
        rig.send_raw(&request(PduType::StcPrepare, seq, State::Running as u8))[0],
        Pdu::RspNack { error_code, .. } if error_code == ErrorCode::InvalidStateId as u16
    ));
    let seq = rig.next();
    let unknown = Pdu::CfgOutput {
        seq,
        receiver: 1,
        data_id: 2,
        pos: 0,
        source_vr: 999,
    };
    assert!(matches!(
        rig.send_raw(&unknown.to_bytes())[0],
        Pdu::RspNack { error_code, .. } if error_code == ErrorCode::InvalidValueReference as u16
    ));
    // STC_prepare without a complete configuration: the first missing item of Table 112.
    let seq = rig.next();
    let input = request(PduType::CfgInput, seq, 0);
    assert!(matches!(rig.send_raw(&input)[0], Pdu::RspAck { .. }));
    let seq = rig.next();
    assert!(matches!(
        rig.send_raw(&request(PduType::StcPrepare, seq, State::Configuration as u8))[0],
        Pdu::RspNack { error_code, .. } if error_code == ErrorCode::IncompleteConfigNwInfoInput as u16
    ));
    assert_eq!(rig.slave.state(), State::Configuration);
}

#[test]
fn register_checks_uuid_mode_and_version_in_the_order_of_table_110() {
    let register = |uuid: [u8; 16], op_mode: u8, major: u8, minor: u8, state_id: u8| {
        Pdu::StcRegister {
            seq: 0,
            receiver: 1,
            state_id,
            slave_uuid: uuid,
            op_mode,
            major_version: major,
            minor_version: minor,
        }
        .to_bytes()
    };
    for (bytes, code) in [
        (register([0; 16], 9, 2, 1, 3), ErrorCode::InvalidStateId),
        (register([0; 16], 9, 2, 1, 0), ErrorCode::InvalidUuid),
        (
            register(UUID, OpMode::Hrt as u8, 2, 1, 0),
            ErrorCode::InvalidOpMode,
        ),
        (register(UUID, 2, 2, 1, 0), ErrorCode::InvalidMajorVersion),
        (register(UUID, 2, 1, 1, 0), ErrorCode::InvalidMinorVersion),
    ] {
        let mut rig = Rig::new();
        let replies = rig.send_raw(&bytes);
        assert!(
            matches!(replies[0], Pdu::RspNack { error_code, .. } if error_code == code as u16),
            "{code}: {replies:?}"
        );
        assert_eq!(rig.slave.state(), State::Alive);
    }
    // Receiver 0 is the master's id: dropped.
    let mut rig = Rig::new();
    let mut zero = register(UUID, 2, 1, 0, 0);
    zero[3] = 0;
    assert!(rig.send_raw(&zero).is_empty());
}

#[test]
fn data_pdus_are_checked_and_duplicates_dropped() {
    let mut rig = Rig::at(State::Running);
    let dat = |seq: u16, id: u16, value: f64| {
        Pdu::Dat {
            kind: PduType::DatInputOutput,
            seq,
            id,
            payload: value.to_le_bytes().to_vec(),
        }
        .to_bytes()
    };
    assert!(rig.send_raw(&dat(0, 1, 4.0)).is_empty());
    // The same sequence again, an older one, an unknown data_id, a short payload: dropped.
    assert!(rig.send_raw(&dat(0, 1, 5.0)).is_empty());
    assert!(rig.send_raw(&dat(0xFFFF, 1, 6.0)).is_empty());
    assert!(rig.send_raw(&dat(1, 7, 7.0)).is_empty());
    assert!(rig.send_raw(&dat(1, 1, 8.0)[..9]).is_empty());
    assert_eq!(rig.slave.counters.data_received, 1);
    assert_eq!(rig.slave.counters.data_dropped, 4);
    // The step uses 4.0: the output is 8.0.
    rig.expect_ack(PduType::StcDoStep);
    let replies = rig.stc(PduType::StcSendOutputs);
    assert_eq!(
        replies[2],
        Pdu::Dat {
            kind: PduType::DatInputOutput,
            seq: 1,
            id: 2,
            payload: 8.0f64.to_le_bytes().to_vec()
        }
    );
}

#[test]
fn a_failing_model_goes_through_the_error_superstate() {
    let mut rig = Rig::at(State::Running);
    rig.model.fail_steps = true;
    let replies = rig.stc(PduType::StcDoStep);
    let states: Vec<u8> = replies
        .iter()
        .filter_map(|p| match p {
            Pdu::NtfStateChanged { state_id, .. } => Some(*state_id),
            _ => None,
        })
        .collect();
    assert_eq!(
        states,
        [
            State::Computing as u8,
            State::ErrorHandling as u8,
            State::ErrorResolved as u8
        ]
    );
    assert_eq!(rig.slave.last_error.as_deref(), Some("the model diverged"));
    let seq = rig.next();
    assert_eq!(
        rig.send_raw(&request(PduType::InfError, seq, 0)),
        [Pdu::RspErrorAck {
            seq,
            sender: 1,
            error_code: ErrorCode::ProtocolErrorGeneric as u16
        }]
    );
    // STC_reset back to CONFIGURATION, or STC_deregister to ALIVE.
    rig.expect_ack(PduType::StcDeregister);
    assert_eq!(rig.slave.state(), State::Alive);
    assert_eq!(rig.model.calls.last().map(String::as_str), Some("stop"));
}

/// The byte-level example of one NRT step in the manual (docs/src/dcp.md, "One NRT step, byte by
/// byte"), read from the page and replayed against the engine: the master's datagrams in, the slave's
/// out, in the page's order, byte for byte. The page cannot drift from what the slave does.
#[test]
fn the_book_step_example_is_what_the_slave_does() {
    let page = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/src/dcp.md"))
        .expect("docs/src/dcp.md");
    let table = page
        .split("One NRT step, byte by byte")
        .nth(1)
        .and_then(|rest| rest.split("```text\n").nth(1))
        .and_then(|block| block.split("```").next())
        .expect("the page's NRT step table");
    // Each line: a direction, then the datagram's bytes in hex, then what they are.
    let datagrams: Vec<(bool, Vec<u8>)> = table
        .lines()
        .filter(|line| !line.trim().is_empty())
        .map(|line| {
            let from_master = line.starts_with("master → slave");
            assert!(from_master || line.starts_with("slave → master"), "{line}");
            let bytes = line
                .split_whitespace()
                .skip(3)
                .take_while(|t| t.len() == 2 && t.chars().all(|c| c.is_ascii_hexdigit()))
                .map(|t| u8::from_str_radix(t, 16).unwrap())
                .collect();
            (from_master, bytes)
        })
        .collect();
    assert_eq!(datagrams.len(), 10, "the page's table has ten datagrams");
    let mut rig = Rig::at(State::Running);
    assert_eq!(rig.seq, 0x0F, "the page's pdu_seq_id");
    let mut expected: Vec<Vec<u8>> = Vec::new();
    let mut sent: Vec<Vec<u8>> = Vec::new();
    for (from_master, bytes) in datagrams {
        if from_master {
            assert_eq!(sent, expected, "the slave's answers before {bytes:02X?}");
            sent = rig
                .slave
                .handle(&bytes, master(), &mut rig.model)
                .into_iter()
                .map(|o| o.bytes)
                .collect();
            expected.clear();
        } else {
            expected.push(bytes);
        }
    }
    assert_eq!(sent, expected, "the slave's answers to the last request");
}

fn states(replies: &[Pdu]) -> Vec<State> {
    replies
        .iter()
        .filter_map(|p| match p {
            Pdu::NtfStateChanged { state_id, .. } => State::from_id(*state_id),
            _ => None,
        })
        .collect()
}

/// Table 52/53 and §3.3.7.6: STC_run in CONFIGURED goes through SYNCHRONIZING to SYNCHRONIZED (an
/// FMU has no transient to wait for); a step there returns to SYNCHRONIZED (the History of the Run
/// superstate); a second STC_run starts the experiment (RUNNING).
#[test]
fn stc_run_synchronizes_then_runs() {
    let mut rig = Rig::at(State::Configured);
    let replies = rig.stc(PduType::StcRun);
    assert!(matches!(replies[0], Pdu::RspAck { .. }));
    assert_eq!(
        states(&replies),
        [State::Synchronizing, State::Synchronized]
    );
    rig.expect_ack(PduType::StcDoStep);
    let replies = rig.stc(PduType::StcSendOutputs);
    assert_eq!(states(&replies), [State::SendingD, State::Synchronized]);
    let replies = rig.stc(PduType::StcRun);
    assert_eq!(states(&replies), [State::Running]);
    // The model left initialisation once, at the first STC_run.
    assert_eq!(rig.model.calls.iter().filter(|c| *c == "run").count(), 1);
    // STC_do_step carries the state the slave is in: the one it reported last.
    let seq = rig.next();
    let stale = request(PduType::StcDoStep, seq, State::Synchronized as u8);
    assert!(matches!(
        rig.send_raw(&stale)[0],
        Pdu::RspNack { error_code, .. } if error_code == ErrorCode::InvalidStateId as u16
    ));
}

/// CFG_steps in NRT (DCPLib's master sends it for every output data_id): accepted and checked,
/// steps = 0 refused with INVALID_STEPS (Table 122).
#[test]
fn cfg_steps_is_accepted_in_nrt_and_checked() {
    let mut rig = Rig::at(State::Configuration);
    assert_eq!(rig.slave.op_mode(), OpMode::Nrt);
    let seq = rig.next();
    let steps = |seq, steps| {
        Pdu::CfgSteps {
            seq,
            receiver: 1,
            steps,
            data_id: 2,
        }
        .to_bytes()
    };
    assert_eq!(
        rig.send_raw(&steps(seq, 1)),
        [Pdu::RspAck { seq, sender: 1 }]
    );
    let seq = rig.next();
    assert!(matches!(
        rig.send_raw(&steps(seq, 0))[0],
        Pdu::RspNack { error_code, .. } if error_code == ErrorCode::InvalidSteps as u16
    ));
}

/// x' = u, y = x + u: a model with direct feedthrough whose output tells when it was read.
#[derive(Default)]
struct Feedthrough {
    x: f64,
    u: f64,
}

impl Model for Feedthrough {
    fn configure(&mut self, _: &[(u64, Value)]) -> Result<(), String> {
        Ok(())
    }
    fn initialize(&mut self, _: &[u64], values: &[f64]) -> Result<(), String> {
        self.u = values[0];
        Ok(())
    }
    fn set_inputs(&mut self, _: &[u64], values: &[f64]) -> Result<(), String> {
        self.u = values[0];
        Ok(())
    }
    fn get_outputs(&mut self, _: &[u64], values: &mut [f64]) -> Result<(), String> {
        values[0] = self.x + self.u;
        Ok(())
    }
    fn run(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, step: f64) -> Result<(), String> {
        self.x += self.u * step;
        Ok(())
    }
    fn stop(&mut self) {}
}

/// After STC_do_step from t_0 = 0 with u = 0.5 (the input's start) and h = 1/100: the spec's reading
/// sends y(h) = x(h) + u = 0.005 + 0.5; before-step (lockstep) sends y(0) = 0 + 0.5.
#[test]
fn feedthrough_outputs_after_the_step_by_default_before_it_on_request() {
    for (outputs, y) in [
        (Outputs::AfterStep, 0.5 * 0.01 + 0.5),
        (Outputs::BeforeStep, 0.5),
    ] {
        let slave = &mut Slave::new(SlaveConfig {
            outputs_after: outputs,
            ..config()
        });
        let mut model = Feedthrough::default();
        let seq = std::cell::Cell::new(0u16);
        let next = || {
            let s = seq.get();
            seq.set(s + 1);
            s
        };
        let send_bytes = |slave: &mut Slave, model: &mut Feedthrough, bytes: Vec<u8>| {
            slave
                .handle(&bytes, master(), model)
                .into_iter()
                .map(|o| Pdu::decode(&o.bytes).unwrap())
                .collect::<Vec<_>>()
        };
        let send = |slave: &mut Slave, model: &mut Feedthrough, kind: PduType| {
            let bytes = request(kind, next(), slave.state() as u8);
            send_bytes(slave, model, bytes)
        };
        send(slave, &mut model, PduType::StcRegister);
        for kind in [
            PduType::CfgTimeRes,
            PduType::CfgInput,
            PduType::CfgOutput,
            PduType::CfgScope,
            PduType::CfgSourceNetworkInformation,
            PduType::CfgTargetNetworkInformation,
        ] {
            send(slave, &mut model, kind);
        }
        let scope = Pdu::CfgScope {
            seq: next(),
            receiver: 1,
            data_id: 2,
            scope: 0,
        };
        send_bytes(slave, &mut model, scope.to_bytes());
        for kind in [
            PduType::StcPrepare,
            PduType::StcConfigure,
            PduType::StcInitialize,
            PduType::StcSendOutputs,
            PduType::StcRun,
            PduType::StcRun,
            PduType::StcDoStep,
        ] {
            send(slave, &mut model, kind);
        }
        assert_eq!(slave.state(), State::Computed);
        let replies = send(slave, &mut model, PduType::StcSendOutputs);
        let sent = replies
            .iter()
            .find_map(|p| match p {
                Pdu::Dat { payload, .. } => {
                    Some(f64::from_le_bytes(payload[..8].try_into().unwrap()))
                }
                _ => None,
            })
            .unwrap();
        assert_eq!(sent, y, "{outputs:?}");
    }
}
