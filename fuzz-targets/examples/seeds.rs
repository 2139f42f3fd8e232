//! Writes the fuzzers' starting inputs into `fuzz/seeds/<target>/` (not committed: `cargo fuzz cmin`
//! minimises what the campaign grows from them into `fuzz/corpus/`): the project's own files (scenarios,
//! campaigns, model descriptions, the packaged .fmu and .ssp when `target/` has them), and well-formed
//! protocol messages of every kind.
//!
//! `cargo run -p fuzz-targets --example seeds`

use std::io::Write;
use std::path::{Path, PathBuf};

use dcp::pdu::{NetworkInformation, Pdu, PduType};
use hilp::protocol::{self, MessageType, ReplyTiming};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn put(target: &str, name: &str, bytes: &[u8]) {
    let dir = root().join("fuzz/seeds").join(target);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(name), bytes).unwrap();
}

fn zip(entries: &[(&str, &[u8])]) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    {
        let mut w = zip::ZipWriter::new(&mut out);
        for (name, bytes) in entries {
            if name.ends_with('/') {
                w.add_directory(*name, zip::write::SimpleFileOptions::default())
                    .unwrap();
            } else {
                w.start_file(*name, zip::write::SimpleFileOptions::default())
                    .unwrap();
                w.write_all(bytes).unwrap();
            }
        }
        w.finish().unwrap();
    }
    out.into_inner()
}

fn main() {
    let models = [
        ("AuvPlant", fmu_plant::model_description()),
        ("AuvController", fmu_controller::model_description()),
    ];
    let first_order = std::fs::read(root().join("cli/tests/fixtures/first_order.xml")).unwrap();
    put("model_description", "first_order.xml", &first_order);
    for (name, md) in &models {
        let xml = md.to_xml();
        put("model_description", &format!("{name}.xml"), xml.as_bytes());
        let so = format!("binaries/linux64/{name}.so");
        put(
            "fmu_archive",
            &format!("{name}.fmu"),
            &zip(&[
                ("modelDescription.xml", xml.as_bytes()),
                (&so, b"\x7fELF not really"),
                ("resources/readme.txt", b"resources"),
            ]),
        );
        put(
            "fmu_archive",
            &format!("{name}-escape.fmu"),
            &zip(&[("../evil", b"x")]),
        );
        put(
            "fmu_archive",
            &format!("{name}-absolute.fmu"),
            &zip(&[
                ("/tmp/evil", b"x"),
                ("modelDescription.xml", xml.as_bytes()),
            ]),
        );
    }
    put(
        "fmu_archive",
        "bomb.fmu",
        &zip(&[("big", &vec![0u8; 2 << 20])]),
    );

    // The packaged FMUs' model descriptions and the exported SSP, when packaging has run.
    let ssp = root().join("target/ssp/AuvClosedLoop.ssp");
    if let Ok(bytes) = std::fs::read(&ssp) {
        let mut archive = zip::ZipArchive::new(std::io::Cursor::new(&bytes)).unwrap();
        let mut small = Vec::new();
        for i in 0..archive.len() {
            let mut entry = archive.by_index(i).unwrap();
            let name = entry.name().unwrap().into_owned();
            let mut content = Vec::new();
            std::io::Read::read_to_end(&mut entry, &mut content).unwrap();
            let leaf = name.rsplit('/').next().unwrap().to_owned();
            let target = match Path::new(&leaf).extension().and_then(|e| e.to_str()) {
                Some("ssd") => Some("ssd"),
                Some("ssv") => Some("ssv"),
                Some("ssm") => Some("ssm"),
                _ => None,
            };
            if let Some(t) = target {
                put(t, &leaf, &content);
                if t == "ssd" {
                    put("ssp_import", &leaf, &content);
                }
                small.push((name, content));
            } else {
                small.push((name, b"stand-in for an FMU".to_vec()));
            }
        }
        let entries: Vec<(&str, &[u8])> = small
            .iter()
            .map(|(n, c)| (n.as_str(), c.as_slice()))
            .collect();
        put("ssp_archive", "AuvClosedLoop.ssp", &zip(&entries));
    } else {
        eprintln!(
            "no {} (run packaging first): SSP seeds are the readers' tests'",
            ssp.display()
        );
    }
    put(
        "ssp_archive",
        "no-ssd.ssp",
        &zip(&[("resources/x.ssv", b"<x/>")]),
    );

    // Scenarios and campaigns of the repository.
    for dir in ["scenarios", "scenarios/campaigns"] {
        for entry in std::fs::read_dir(root().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                let name = path.file_name().unwrap().to_string_lossy().into_owned();
                let target = if dir == "scenarios" {
                    "scenario_file"
                } else {
                    "campaign_file"
                };
                put(target, &name, &std::fs::read(&path).unwrap());
            }
        }
    }

    // DCP: one PDU of every kind the decoder knows, the slave's description, a session.
    let ipv4 = NetworkInformation::UdpIpv4 {
        port: 40_001,
        ip: std::net::Ipv4Addr::LOCALHOST,
    };
    let pdus = [
        Pdu::StcRegister {
            seq: 0,
            receiver: 1,
            state_id: 0,
            slave_uuid: fuzz_targets::dcp_engine::UUID,
            op_mode: 0,
            major_version: 1,
            minor_version: 0,
        },
        Pdu::Stc {
            kind: PduType::StcPrepare,
            seq: 1,
            receiver: 1,
            state_id: 1,
        },
        Pdu::StcRun {
            seq: 2,
            receiver: 1,
            state_id: 4,
            time: 0,
        },
        Pdu::StcDoStep {
            seq: 3,
            receiver: 1,
            state_id: 10,
            steps: 1,
        },
        Pdu::Short {
            kind: PduType::CfgClear,
            seq: 4,
            receiver: 1,
        },
        Pdu::InfLog {
            seq: 5,
            receiver: 1,
            log_category: 0,
            log_max_num: 1,
        },
        Pdu::CfgTimeRes {
            seq: 6,
            receiver: 1,
            numerator: 1,
            denominator: 100,
        },
        Pdu::CfgSteps {
            seq: 7,
            receiver: 1,
            steps: 1,
            data_id: 1,
        },
        Pdu::CfgInput {
            seq: 8,
            receiver: 1,
            data_id: 1,
            pos: 0,
            target_vr: 1,
            source_data_type: 11,
        },
        Pdu::CfgOutput {
            seq: 9,
            receiver: 1,
            data_id: 2,
            pos: 0,
            source_vr: 3,
        },
        Pdu::CfgNetworkInformation {
            kind: PduType::CfgSourceNetworkInformation,
            seq: 10,
            receiver: 1,
            id: 1,
            network: ipv4,
        },
        Pdu::CfgParameter {
            seq: 11,
            receiver: 1,
            parameter_vr: 5,
            source_data_type: 11,
            payload: 1.5f64.to_le_bytes().to_vec(),
        },
        Pdu::CfgScope {
            seq: 12,
            receiver: 1,
            data_id: 1,
            scope: 0,
        },
        Pdu::RspNack {
            seq: 1,
            sender: 1,
            exp_seq_id: 2,
            error_code: 3,
        },
        Pdu::RspLogAck {
            seq: 1,
            sender: 1,
            log_entries: vec![1, 2, 3],
        },
        Pdu::NtfLog {
            sender: 1,
            time: 5,
            log_template_id: 1,
            log_arg_val: vec![9],
        },
        Pdu::Dat {
            kind: PduType::DatInputOutput,
            seq: 1,
            id: 1,
            payload: 0.25f64.to_le_bytes().to_vec(),
        },
    ];
    for (i, pdu) in pdus.iter().enumerate() {
        put(
            "dcp_pdu",
            &format!("{i:02}-{}", pdu.kind().name()),
            &pdu.to_bytes(),
        );
    }
    put(
        "dcp_slave_engine",
        "session",
        &fuzz_targets::dcp_engine::session_seed(),
    );
    for (name, md) in &models {
        let description = dcp_fmi::dcp_slave::describe(md, None);
        put(
            "dcp_slave_description",
            &format!("{name}.dcpx"),
            description.to_xml().as_bytes(),
        );
    }

    // HILP: a message of every kind.
    let mut out = Vec::new();
    for (i, kind) in [
        MessageType::StepRequest,
        MessageType::StepReply,
        MessageType::InitAck,
        MessageType::Terminate,
    ]
    .into_iter()
    .enumerate()
    {
        protocol::encode(&mut out, kind, i as u32, 0.5, 0.01, &[1.0, -2.0, f64::NAN]);
        put("hilp_packet", kind.name(), &out);
    }
    protocol::encode_error(&mut out, 3, 1.0, "no session: send INIT first");
    put("hilp_packet", "ERROR", &out);
    protocol::encode_init(
        &mut out,
        1,
        0.0,
        0.01,
        10.0,
        0.0,
        ReplyTiming::AfterStep,
        &[1.0],
        &[0.0, 0.0],
        1,
        &["k", "u1", "u2", "y"],
    )
    .unwrap();
    put("hilp_packet", "INIT", &out);

    // The HILP endpoints, in their targets' frame formats (fuzz-targets/src/hilp_endpoints.rs). The
    // server: a session of AuvController (INIT with 3 inputs and 2 outputs, mode 1 or 0; a parameter
    // in the second), five steps at the running time, a retransmission, a stranger, TERMINATE.
    const INIT: u8 = 2 << 1 | 8;
    const STEP: u8 = 1 << 1 | 8 | 16;
    const TERMINATE: u8 = 3 << 1 | 8;
    for (name, init) in [
        (
            "session-mode1",
            vec![
                INIT,
                3 << 2 | 2 << 5,
                0,
                8,
                16,
                0,
                8,
                1,
                5,
                1,
                6,
                1,
                7,
                1,
                0,
            ],
        ),
        (
            "session-mode0-parameter",
            vec![
                INIT,
                1 | 3 << 2 | 2 << 5,
                0,
                0,
                8,
                16,
                0,
                8,
                1,
                10,
                1,
                5,
                1,
                6,
                1,
                7,
                0,
                0,
            ],
        ),
    ] {
        let mut seed = init;
        for k in 0..5 {
            seed.extend_from_slice(&[STEP, 3, 1, k, 1, 6, 1, 7]);
        }
        seed.extend_from_slice(&[STEP & !8 & !16, 6, 0, 0, 0, 1, 0, 1, 3, 0]); // the last step again: a retransmission
        seed.extend_from_slice(&[STEP | 1, 0]); // a stranger
        seed.extend_from_slice(&[0, 4, b'H', b'I', b'L', b'P']); // garbage
        seed.push(TERMINATE);
        seed.push(TERMINATE & !8); // a retransmitted TERMINATE needs its sequence: garbage here
        put("hilp_serve", name, &seed);
    }
    // The unit: shape (inputs, outputs, feedthrough), policy (retries, hold, max_lost), steps, then
    // what each receive finds: an answer (2, values), garbage (1, frame), a field off (4), an ERROR (5),
    // nothing (0).
    let answer2 = [2u8, 1, 3, 1, 4];
    for (name, head) in [
        ("feedthrough-hold", [2 | 1 << 2 | 16, 1 | 4 | 2 << 3, 6]),
        ("plant-fail", [1 | 1 << 2, 0, 6]),
    ] {
        let mut seed = head.to_vec();
        for k in 0..8u8 {
            match k % 4 {
                1 => seed.extend_from_slice(&[1, 3, b'a', b'b', b'c']),
                2 => seed.extend_from_slice(&[4, 1, 0]),
                3 => seed.push(0),
                _ => {}
            }
            seed.extend_from_slice(&answer2);
        }
        seed.extend_from_slice(&[5, 5, b'b', b'r', b'o', b'k', b'e']);
        put("hilp_unit", name, &seed);
    }

    // The C ABI: a short life (instantiate, set up, initialise, step, state round trip, free).
    for f in ["c_abi_plant", "c_abi_controller"] {
        put(
            f,
            "life",
            &[
                0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 5, 0, 0, 5, 0, 1, 16, 1, 19, 2, 0, 17, 2, 0,
            ],
        );
        put(f, "foreign-guid", &[6]);
        put(f, "bad-instantiate", &[7, 0x3f]);
    }

    // ROS 2: the shipped bridges and bad ones; the ROS 2 scenarios with their bridges by file name
    // (ros2_unit's scenario sits in ros2/bridges/), one inline, one missing; samples of each message.
    let bridges = root().join("ros2/bridges");
    for entry in std::fs::read_dir(&bridges).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        put("ros2_bridge", &name, &std::fs::read(&path).unwrap());
    }
    let float64 =
        "[[publish]]\ntopic = \"/y{i}\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"y[1..3]\"\n";
    for (name, text) in [
        ("bad-node", format!("node = \"9x\"\n{float64}")),
        ("namespace", format!("node = \"n\"\nnamespace = \"/lab/auv\"\nclock = true\n[parameters]\nk = 2\nfamily = [[1.0, 2.0], [3.0, 4.0]]\n{float64}")),
        ("twice", format!("node = \"n\"\n{float64}[[subscribe]]\ntopic = \"/y1\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"u\"\n")),
        ("input-from-two-topics", format!("node = \"n\"\n{float64}[[subscribe]]\ntopic = \"/u_a\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"u\"\n[[subscribe]]\ntopic = \"/u_b\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"u\"\n")),
        ("in-and-out", format!("node = \"n\"\n{float64}[[subscribe]]\ntopic = \"/u\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"y[2]\"\n")),
        ("odometry", "node = \"n\"\n[[subscribe]]\ntopic = \"odom\"\ntype = \"nav_msgs/msg/Odometry\"\npose = \"eta\"\ntwist = \"nu\"\nframe_id = \"map\"\n".to_owned()),
        ("no-topic", "node = \"n\"\n".to_owned()),
    ] {
        put("ros2_bridge", name, text.as_bytes());
    }
    for entry in std::fs::read_dir(root().join("scenarios/ros2")).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        put(
            "ros2_unit",
            &name,
            text.replace("../../ros2/bridges/", "").as_bytes(),
        );
        put(
            "ros2_unit",
            &format!("missing-{name}"),
            text.replace("../../ros2/bridges/", "not-").as_bytes(),
        );
    }
    put(
        "ros2_unit",
        "inline.toml",
        b"start_time = 0.0\nstop_time = 1.0\nstep = 0.1\n\n[units.node.ros2]\nnode_name = \"auv_controller\"\n\
          namespace = \"/lab\"\nmode = \"realtime\"\ntimeout = 5\nnode = \"me\"\ndurability = \"volatile\"\n\n\
          [[units.node.ros2.subscribe]]\ntopic = \"odom\"\ntype = \"nav_msgs/msg/Odometry\"\npose = \"eta\"\ntwist = \"nu\"\n\n\
          [[units.node.ros2.publish]]\ntopic = \"/cmd{i}\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"thruster_cmd[1..8]\"\n",
    );
    let odometry = ros2_bridge::msg::Odometry {
        header: ros2_bridge::msg::Header {
            stamp: ros2_bridge::msg::Time::from_seconds(12.34).unwrap(),
            frame_id: "odom".into(),
        },
        child_frame_id: "base_link".into(),
        pose: ros2_bridge::msg::PoseWithCovariance {
            pose: ros2_bridge::frames::pose_from_eta(&[1.0, -2.0, 3.0, 0.1, -0.2, 2.5]),
            ..Default::default()
        },
        twist: ros2_bridge::msg::TwistWithCovariance {
            twist: ros2_bridge::frames::twist_from_nu(&[0.5, 0.1, -0.1, 0.01, 0.02, -0.03]),
            ..Default::default()
        },
    };
    let gimbal = ros2_bridge::msg::Odometry {
        pose: ros2_bridge::msg::PoseWithCovariance {
            pose: ros2_bridge::frames::pose_from_eta(&[
                0.0,
                0.0,
                0.0,
                0.3,
                std::f64::consts::FRAC_PI_2,
                -1.0,
            ]),
            ..Default::default()
        },
        ..odometry.clone()
    };
    use ros2_client::dds::rustdds::{
        serialization::to_writer_with_rep_id, RepresentationIdentifier as Rep,
    };
    fn sample<T: serde::Serialize>(value: &T, rep: Rep) -> Vec<u8> {
        let id = rep.to_bytes();
        let mut out = vec![id[0], id[1], 0, 0];
        to_writer_with_rep_id(&mut out, value, rep).unwrap();
        out
    }
    for (rep, e) in [
        (Rep::CDR_LE, "le"),
        (Rep::CDR_BE, "be"),
        (Rep::PL_CDR_LE, "pl-le"),
    ] {
        put(
            "ros2_sample",
            &format!("odometry-{e}"),
            &sample(&odometry, rep),
        );
        put("ros2_sample", &format!("gimbal-{e}"), &sample(&gimbal, rep));
        put(
            "ros2_sample",
            &format!("float64-{e}"),
            &sample(&ros2_bridge::msg::Float64 { data: -1.5 }, rep),
        );
        let clock = ros2_bridge::msg::Clock {
            clock: ros2_bridge::msg::Time { sec: 7, nanosec: 5 },
        };
        put("ros2_sample", &format!("clock-{e}"), &sample(&clock, rep));
    }
}
