//! The numbers the paper publishes (Section IV), transcribed from its text as printed.
//!
//! Our copy of the paper (../shared/paper) has the bodies of Tables II, III and V only; Tables I, IV
//! and VI appear as titles without numbers. In Table V the row labels of thrusters 1, 4, 5 and 7 are
//! lost in our copy and that of thruster 2 is garbled; the rows are in thruster order 1–8, with
//! thruster 3 ("3 (Fault)") empty. The percentages are printed as the paper prints them.

/// One published row: label, BSTSMC, ABSTSMC, % relative to BSTSMC (as printed).
pub struct PublishedRow {
    pub label: &'static str,
    pub values: Option<(&'static str, &'static str, &'static str)>,
}

const fn row(
    label: &'static str,
    b: &'static str,
    a: &'static str,
    p: &'static str,
) -> PublishedRow {
    PublishedRow {
        label,
        values: Some((b, a, p)),
    }
}

/// Table II, tracking errors (MIAE) over [0, 165] s.
pub const TABLE_II: [PublishedRow; 6] = [
    row("x (m)", "0.0299", "0.0119", "-60.20"),
    row("y (m)", "0.0352", "0.0146", "-58.52"),
    row("z (m)", "0.0808", "0.0564", "-30.20"),
    row("phi (deg)", "5.2471", "3.7845", "-27.87"),
    row("theta (deg)", "0.9716", "1.4350", "47.69"),
    row("psi (deg)", "13.3509", "13.6151", "1.98"),
];

/// Table III, steady-state tracking errors (MaxAE) over [165, 180] s.
pub const TABLE_III: [PublishedRow; 6] = [
    row("x (m)", "0.0113", "0.0118", "4.42"),
    row("y (m)", "0.0249", "0.0053", "-78.71"),
    row("z (m)", "0.0270", "0.0279", "3.33"),
    row("phi (deg)", "1.3454", "1.9676", "46.25"),
    row("theta (deg)", "0.6180", "0.8425", "36.33"),
    row("psi (deg)", "3.2292", "4.5170", "39.88"),
];

/// Table V, max absolute value of thruster forces (N) over [0, 180] s.
pub const TABLE_V: [PublishedRow; 8] = [
    row("1", "19.2739", "24.5171", "27.2"),
    row("2", "14.9668", "18.7160", "25.05"),
    PublishedRow {
        label: "3 (Fault)",
        values: None,
    },
    row("4", "16.4010", "14.3324", "-12.61"),
    row("5", "11.8590", "12.9679", "9.35"),
    row("6", "11.4670", "13.2923", "15.92"),
    row("7", "12.7368", "13.8536", "8.77"),
    row("8", "18.7710", "19.1895", "2.23"),
];
