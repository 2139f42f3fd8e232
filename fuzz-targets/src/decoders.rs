//! The stateless readers: modelDescription.xml, DCP PDUs and slave descriptions, HILP datagrams.

use dcp::description::SlaveDescription;
use dcp::Pdu;
use hilp::protocol::{self, MessageType};
use model_description::ModelDescription;

/// modelDescription.xml bytes through the reader and, when they parse, the validator: an error names
/// its line and column, every violation has a message.
pub fn model_description(data: &[u8]) {
    match ModelDescription::from_xml_bytes(data) {
        Ok(md) => {
            if let Err(violations) = md.validate() {
                assert!(!violations.is_empty());
                assert!(violations.iter().all(|v| !v.message.is_empty()));
            }
        }
        Err(e) => {
            assert!(e.line >= 1 && e.column >= 1, "{e}");
            assert!(!e.message.is_empty());
        }
    }
}

/// One datagram through the DCP PDU decoder: a PDU it accepts encodes back to the same bytes.
pub fn dcp_pdu(data: &[u8]) {
    if let Ok(pdu) = Pdu::decode(data) {
        assert_eq!(pdu.to_bytes(), data, "{pdu:?}");
    }
}

/// DCP slave-description XML through its reader: what it accepts writes out and reads back the same.
pub fn dcp_slave_description(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match SlaveDescription::from_xml(text) {
        Ok(description) => {
            let again = SlaveDescription::from_xml(&description.to_xml())
                .unwrap_or_else(|e| panic!("the written description does not read back: {e}"));
            assert_eq!(again.to_xml(), description.to_xml());
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// One datagram through the HILP decoder, as both endpoints read it: the header, then per type the
/// values, the error text or the INIT block. A STEP or TERMINATE message it accepts encodes back to the
/// same bytes.
pub fn hilp_packet(data: &[u8]) {
    let Ok(header) = protocol::decode_header(data) else {
        return;
    };
    match header.kind {
        MessageType::Error => {
            let _ = protocol::error_text(data);
        }
        MessageType::Init => {
            if let Ok(init) = protocol::decode_init(data, header) {
                assert_eq!(init.parameters.len(), init.block.parameter_count as usize);
                assert_eq!(init.inputs.len(), init.block.input_count as usize);
            }
        }
        kind => {
            let mut values = vec![0.0; header.count as usize];
            protocol::read_values(data, &mut values);
            let mut again = Vec::new();
            protocol::encode(
                &mut again,
                kind,
                header.sequence,
                header.time,
                header.step,
                &values,
            );
            assert_eq!(again, data);
        }
    }
}
