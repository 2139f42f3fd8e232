//! The metric providers a campaign file can name (`metrics = "…"`).

use std::sync::Arc;

use campaign::{Campaign, CampaignError, Metrics, Signals};

/// The provider the campaign names. Until the AUV study's provider lookup lands
/// (`auv_study::campaign::metrics_for`), only the generic `signals` provider is known here.
pub fn provider(campaign: &Campaign) -> Result<Arc<dyn Metrics>, CampaignError> {
    match campaign.metrics.as_str() {
        "signals" => Ok(Arc::new(Signals::new(campaign.signals.clone()))),
        other => Err(campaign.error(
            "metrics",
            format!("unknown metric provider `{other}` (known: signals)"),
        )),
    }
}
