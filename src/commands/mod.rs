//! One module per subcommand.

pub mod analyze;
pub mod build;
pub mod check;
pub mod demo;
pub mod demonstrate;
pub mod diff;
pub mod eval;
pub mod explain;
pub mod fmt;
pub mod lsp;
pub mod output;
pub mod placement;
pub mod plot;
pub mod record;
pub mod report;
pub mod run;
pub mod scene;
pub mod send;
pub mod sim;
pub mod sim_robot;

/// A control rate in Hz: below 1 Hz a watchdog of a few cycles takes
/// minutes to fire; above 10 kHz no loop here keeps up (runtime/README.md).
pub fn control_rate_hz(text: &str) -> Result<f64, String> {
    match positive_number(text)? {
        v if (1.0..=10_000.0).contains(&v) => Ok(v),
        v => Err(format!("must be between 1 and 10000 Hz, not {v}")),
    }
}

/// A length in mm for a workspace margin or a tool speed: finite, above
/// zero, below 10 m.
pub fn bounded_mm(text: &str) -> Result<f64, String> {
    match positive_number(text)? {
        v if v <= 10_000.0 => Ok(v),
        v => Err(format!("must be at most 10000, not {v}")),
    }
}

/// A clap value parser for a finite number above zero (rates, stiffnesses):
/// a bad flag is refused where it enters, naming the flag.
pub fn positive_number(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be a finite number above zero, not {v}")),
        Err(e) => Err(e.to_string()),
    }
}
