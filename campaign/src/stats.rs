//! Statistics of a campaign's rows.
pub struct Summary;
