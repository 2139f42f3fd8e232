//! Every PDU against bytes written by hand from the DCP 1.0 specification's tables (§3.3.7, Tables
//! 65–99, 133–135; little-endian, §3.1.11), not from our encoder: each byte string is decoded to the
//! expected fields and the fields encode to the same bytes. Field values are chosen so that every
//! byte of a multi-byte field differs (a swapped or shifted field cannot pass).

use std::net::Ipv4Addr;

use dcp::pdu::{DecodeError, NetworkInformation, Pdu, PduType};

fn check(bytes: &[u8], pdu: Pdu) {
    assert_eq!(
        Pdu::decode(bytes).as_ref(),
        Ok(&pdu),
        "decoding {bytes:02X?}"
    );
    assert_eq!(pdu.to_bytes(), bytes, "encoding {pdu:?}");
    // One byte more or less is refused (exact-length PDUs) or, for PDUs with a payload, one less
    // than the fixed part is.
    // The length derived from the PDU's field list is the table's: these bytes are written from it.
    let fixed = match pdu.kind().length() {
        dcp::pdu::Length::Exact(n) => {
            assert_eq!(n, bytes.len(), "{} length", pdu.kind());
            let mut longer = bytes.to_vec();
            longer.push(0);
            assert!(
                matches!(Pdu::decode(&longer), Err(DecodeError::Length { .. })),
                "{} + 1 byte",
                pdu.kind()
            );
            n
        }
        dcp::pdu::Length::AtLeast(n) => {
            assert!(n <= bytes.len(), "{} fixed part", pdu.kind());
            n
        }
    };
    assert!(
        matches!(
            Pdu::decode(&bytes[..fixed - 1]),
            Err(DecodeError::Length { .. })
        ),
        "{} truncated",
        pdu.kind()
    );
}

#[test]
fn stc_register_table_65() {
    // type 0x01 | pdu_seq_id 0x1234 | receiver 7 | state_id ALIVE | uuid 00..0F | op_mode NRT (2) |
    // major 1 | minor 0
    let bytes = [
        0x01, 0x34, 0x12, 0x07, 0x00, //
        0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A, 0x0B, 0x0C, 0x0D, 0x0E,
        0x0F, //
        0x02, 0x01, 0x00,
    ];
    check(
        &bytes,
        Pdu::StcRegister {
            seq: 0x1234,
            receiver: 7,
            state_id: 0,
            slave_uuid: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15],
            op_mode: 2,
            major_version: 1,
            minor_version: 0,
        },
    );
}

#[test]
fn the_short_stc_pdus_tables_66_to_69_72_to_74() {
    for (id, kind) in [
        (0x02, PduType::StcDeregister),
        (0x03, PduType::StcPrepare),
        (0x04, PduType::StcConfigure),
        (0x05, PduType::StcInitialize),
        (0x08, PduType::StcSendOutputs),
        (0x09, PduType::StcStop),
        (0x0A, PduType::StcReset),
    ] {
        check(
            &[id, 0xCD, 0xAB, 0x01, 0x0B],
            Pdu::Stc {
                kind,
                seq: 0xABCD,
                receiver: 1,
                state_id: 0x0B,
            },
        );
    }
}

#[test]
fn stc_run_table_70() {
    // time 0x0102030405060708 (int64) at bytes 5..12.
    check(
        &[
            0x06, 0x02, 0x01, 0x03, 0x05, 0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,
        ],
        Pdu::StcRun {
            seq: 0x0102,
            receiver: 3,
            state_id: 5,
            time: 0x0102_0304_0506_0708,
        },
    );
    // A negative time is two's complement: -2 = FE FF … FF.
    check(
        &[
            0x06, 0, 0, 1, 5, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
        ],
        Pdu::StcRun {
            seq: 0,
            receiver: 1,
            state_id: 5,
            time: -2,
        },
    );
}

#[test]
fn stc_do_step_table_71() {
    check(
        &[0x07, 0x10, 0x00, 0x01, 0x0B, 0x04, 0x03, 0x02, 0x01],
        Pdu::StcDoStep {
            seq: 0x10,
            receiver: 1,
            state_id: 0x0B,
            steps: 0x0102_0304,
        },
    );
}

#[test]
fn inf_pdus_tables_75_to_77() {
    check(
        &[0x80, 0x05, 0x00, 0x01],
        Pdu::Short {
            kind: PduType::InfState,
            seq: 5,
            receiver: 1,
        },
    );
    check(
        &[0x81, 0x06, 0x00, 0x01],
        Pdu::Short {
            kind: PduType::InfError,
            seq: 6,
            receiver: 1,
        },
    );
    check(
        &[0x82, 0x07, 0x00, 0x01, 0x03, 0x10],
        Pdu::InfLog {
            seq: 7,
            receiver: 1,
            log_category: 3,
            log_max_num: 16,
        },
    );
}

#[test]
fn cfg_time_res_and_steps_tables_78_79() {
    check(
        &[
            0x20, 0x01, 0x00, 0x01, 0x04, 0x03, 0x02, 0x01, 0x08, 0x07, 0x06, 0x05,
        ],
        Pdu::CfgTimeRes {
            seq: 1,
            receiver: 1,
            numerator: 0x0102_0304,
            denominator: 0x0506_0708,
        },
    );
    check(
        &[0x21, 0x02, 0x00, 0x01, 0x04, 0x03, 0x02, 0x01, 0x06, 0x05],
        Pdu::CfgSteps {
            seq: 2,
            receiver: 1,
            steps: 0x0102_0304,
            data_id: 0x0506,
        },
    );
}

#[test]
fn cfg_input_and_output_tables_80_81() {
    // CFG_input: data_id 0x0201, pos 0x0403, target_vr 0x0C0B0A0908070605, source_data_type float64.
    check(
        &[
            0x22, 0x03, 0x00, 0x01, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A,
            0x0B, 0x0C, 0x09,
        ],
        Pdu::CfgInput {
            seq: 3,
            receiver: 1,
            data_id: 0x0201,
            pos: 0x0403,
            target_vr: 0x0C0B_0A09_0807_0605,
            source_data_type: 9,
        },
    );
    check(
        &[
            0x23, 0x04, 0x00, 0x01, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A,
            0x0B, 0x0C,
        ],
        Pdu::CfgOutput {
            seq: 4,
            receiver: 1,
            data_id: 0x0201,
            pos: 0x0403,
            source_vr: 0x0C0B_0A09_0807_0605,
        },
    );
}

#[test]
fn cfg_clear_table_82() {
    // The table lists receiver at bytes 3–4 as uint8 (a typo): the PDU is 4 bytes like INF_state.
    check(
        &[0x24, 0x09, 0x00, 0x01],
        Pdu::Short {
            kind: PduType::CfgClear,
            seq: 9,
            receiver: 1,
        },
    );
}

#[test]
fn network_information_tables_83_84_87_with_ipv4_133_to_135() {
    // data_id 2, transport UDP/IPv4 (0), port 0x9C40 = 40000, ip 127.0.0.1 as uint32 0x7F000001
    // little-endian: 01 00 00 7F (DCPLib reads the field as a uint32, most significant = first octet).
    for (id, kind) in [
        (0x25, PduType::CfgTargetNetworkInformation),
        (0x26, PduType::CfgSourceNetworkInformation),
        (0x29, PduType::CfgParamNetworkInformation),
    ] {
        check(
            &[
                id, 0x0A, 0x00, 0x01, 0x02, 0x00, 0x00, 0x40, 0x9C, 0x01, 0x00, 0x00, 0x7F,
            ],
            Pdu::CfgNetworkInformation {
                kind,
                seq: 10,
                receiver: 1,
                id: 2,
                network: NetworkInformation::UdpIpv4 {
                    port: 40000,
                    ip: Ipv4Addr::new(127, 0, 0, 1),
                },
            },
        );
    }
    // Another transport protocol (CAN, 2): the rest is kept as bytes.
    assert_eq!(
        Pdu::decode(&[0x25, 0x0A, 0x00, 0x01, 0x02, 0x00, 0x02, 0xAA]),
        Ok(Pdu::CfgNetworkInformation {
            kind: PduType::CfgTargetNetworkInformation,
            seq: 10,
            receiver: 1,
            id: 2,
            network: NetworkInformation::Other {
                transport_protocol: 2,
                data: vec![0xAA],
            },
        })
    );
    // UDP/IPv4 with a short address is refused.
    assert!(Pdu::decode(&[0x25, 0x0A, 0x00, 0x01, 0x02, 0x00, 0x00, 0x40, 0x9C, 0x01]).is_err());
}

#[test]
fn cfg_parameter_table_85() {
    // parameter_vr 0x0807060504030201, source_data_type int32 (6), payload int32 -2 = FE FF FF FF.
    check(
        &[
            0x27, 0x0B, 0x00, 0x01, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x06, 0xFE,
            0xFF, 0xFF, 0xFF,
        ],
        Pdu::CfgParameter {
            seq: 11,
            receiver: 1,
            parameter_vr: 0x0807_0605_0403_0201,
            source_data_type: 6,
            payload: vec![0xFE, 0xFF, 0xFF, 0xFF],
        },
    );
}

#[test]
fn cfg_tunable_logging_scope_tables_86_88_89() {
    check(
        &[
            0x28, 0x0C, 0x00, 0x01, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A,
            0x0B, 0x0C, 0x09,
        ],
        Pdu::CfgTunableParameter {
            seq: 12,
            receiver: 1,
            param_id: 0x0201,
            pos: 0x0403,
            parameter_vr: 0x0C0B_0A09_0807_0605,
            source_data_type: 9,
        },
    );
    check(
        &[0x2A, 0x0D, 0x00, 0x01, 0x02, 0x03, 0x01],
        Pdu::CfgLogging {
            seq: 13,
            receiver: 1,
            log_category: 2,
            log_level: 3,
            log_mode: 1,
        },
    );
    check(
        &[0x2B, 0x0E, 0x00, 0x01, 0x02, 0x01, 0x02],
        Pdu::CfgScope {
            seq: 14,
            receiver: 1,
            data_id: 0x0102,
            scope: 2,
        },
    );
}

#[test]
fn responses_tables_90_to_94() {
    check(
        &[0xB0, 0x34, 0x12, 0x01],
        Pdu::RspAck {
            seq: 0x1234,
            sender: 1,
        },
    );
    // RSP_nack: exp_seq_id 0x1235, error_code INVALID_SEQUENCE_ID 0x2013.
    check(
        &[0xB1, 0x34, 0x12, 0x01, 0x35, 0x12, 0x13, 0x20],
        Pdu::RspNack {
            seq: 0x1234,
            sender: 1,
            exp_seq_id: 0x1235,
            error_code: 0x2013,
        },
    );
    check(
        &[0xB2, 0x34, 0x12, 0x01, 0x0B],
        Pdu::RspStateAck {
            seq: 0x1234,
            sender: 1,
            state_id: 0x0B,
        },
    );
    check(
        &[0xB3, 0x34, 0x12, 0x01, 0x01, 0x10],
        Pdu::RspErrorAck {
            seq: 0x1234,
            sender: 1,
            error_code: 0x1001,
        },
    );
    check(
        &[0xB4, 0x34, 0x12, 0x01, 0xAA, 0xBB],
        Pdu::RspLogAck {
            seq: 0x1234,
            sender: 1,
            log_entries: vec![0xAA, 0xBB],
        },
    );
}

#[test]
fn notifications_tables_96_97() {
    check(
        &[0xE0, 0x01, 0x0D],
        Pdu::NtfStateChanged {
            sender: 1,
            state_id: 0x0D,
        },
    );
    check(
        &[
            0xE1, 0x01, 0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01, 0x05, 0xCC,
        ],
        Pdu::NtfLog {
            sender: 1,
            time: 0x0102_0304_0506_0708,
            log_template_id: 5,
            log_arg_val: vec![0xCC],
        },
    );
}

#[test]
fn data_pdus_tables_98_99_with_the_specs_float_examples() {
    // Appendix C, Table 186: 46.428292315077… as float64 is sent 23 31 57 48 D2 36 47 40.
    let value = f64::from_le_bytes([0x23, 0x31, 0x57, 0x48, 0xD2, 0x36, 0x47, 0x40]);
    assert_eq!(value, 46.428_292_315_077_01);
    check(
        &[
            0xF0, 0x01, 0x00, 0x02, 0x00, 0x23, 0x31, 0x57, 0x48, 0xD2, 0x36, 0x47, 0x40,
        ],
        Pdu::Dat {
            kind: PduType::DatInputOutput,
            seq: 1,
            id: 2,
            payload: value.to_le_bytes().to_vec(),
        },
    );
    // §3.1.12.2, Table 4: 7256.2568359375 as float32 is 0x45E2C20E, sent 0E C2 E2 45.
    let float32 = f32::from_le_bytes([0x0E, 0xC2, 0xE2, 0x45]);
    assert_eq!(f64::from(float32), 7_256.256_835_937_5);
    check(
        &[0xF1, 0x02, 0x00, 0x03, 0x00, 0x0E, 0xC2, 0xE2, 0x45],
        Pdu::Dat {
            kind: PduType::DatParameter,
            seq: 2,
            id: 3,
            payload: vec![0x0E, 0xC2, 0xE2, 0x45],
        },
    );
}

#[test]
fn garbage_is_not_a_pdu() {
    assert_eq!(Pdu::decode(&[]), Err(DecodeError::Empty));
    for id in [0x00, 0x0B, 0x1F, 0x2C, 0x7F, 0x83, 0xB5, 0xE2, 0xF2, 0xFF] {
        assert_eq!(
            Pdu::decode(&[id, 0, 0, 0, 0]),
            Err(DecodeError::UnknownType(id))
        );
    }
    // Every defined type id, and nothing else, is known (Table 62).
    let known: Vec<u8> = (0..=255u8)
        .filter(|&id| PduType::from_id(id).is_some())
        .collect();
    let mut expected: Vec<u8> = (0x01..=0x0A).collect();
    expected.extend(0x20..=0x2B);
    expected.extend([
        0x80, 0x81, 0x82, 0xB0, 0xB1, 0xB2, 0xB3, 0xB4, 0xE0, 0xE1, 0xF0, 0xF1,
    ]);
    assert_eq!(known, expected);
}
