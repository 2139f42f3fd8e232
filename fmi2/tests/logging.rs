//! Log categories: errors always reach the logger; everything else only with debug logging on
//! and the category enabled, as fmi2Instantiate(loggingOn) and fmi2SetDebugLogging select.

mod support;
fmi2::export_fmu!(support::integrator::Integrator);

use fmi2::types::*;
use support::integrator::*;
use support::Fmu;

fn categories(f: &Fmu) -> Vec<String> {
    f.log.take().into_iter().map(|e| e.category).collect()
}

/// One step that warns (|gain*rate| > 100), one illegal call.
fn exercise(f: &Fmu, t: f64) {
    assert_eq!(f.set_real(RATE, 200.0), fmi2OK);
    assert_eq!(
        f.step(t, 0.1),
        fmi2Warning,
        "a model warning makes the call return fmi2Warning"
    );
    assert_eq!(f.enter(), fmi2Error);
}

#[test]
fn logging_off_delivers_only_errors() {
    let f = Fmu::try_new("quiet", false).unwrap();
    f.initialize();
    f.log.take();
    exercise(&f, 0.0);
    let log = f.log.take();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(log[0].category, "logStatusError");
    assert_eq!(log[0].status, fmi2Error);
    assert!(log[0]
        .message
        .starts_with("fmi2EnterInitializationMode: illegal call in state stepComplete"));
}

#[test]
fn categories_are_honoured() {
    let f = Fmu::try_new("verbose", true).unwrap();
    f.initialize();
    // loggingOn at instantiation: the default categories, not the per-call trace.
    let cats = categories(&f);
    assert!(!cats.contains(&"logCalls".to_string()), "{cats:?}");
    assert!(
        cats.contains(&"logInfo".to_string()),
        "tolerance note: {cats:?}"
    );

    assert_eq!(f.debug_logging(true, &["logStatusWarning"]), fmi2OK);
    f.log.take();
    exercise(&f, 0.0);
    assert_eq!(categories(&f), vec!["logStatusWarning", "logStatusError"]);

    assert_eq!(f.debug_logging(true, &["logCalls"]), fmi2OK);
    f.log.take();
    exercise(&f, 0.1);
    let cats = categories(&f);
    assert_eq!(
        cats,
        vec!["logCalls", "logCalls", "logCalls", "logStatusError"],
        "{cats:?}"
    );

    assert_eq!(f.debug_logging(true, &["logAll"]), fmi2OK);
    f.log.take();
    exercise(&f, 0.2);
    let cats = categories(&f);
    assert!(
        cats.contains(&"logStatusWarning".into()) && cats.contains(&"logCalls".into()),
        "{cats:?}"
    );

    assert_eq!(f.debug_logging(false, &[]), fmi2OK);
    f.log.take();
    exercise(&f, 0.3);
    assert_eq!(categories(&f), vec!["logStatusError"]);

    // nCategories = 0 with logging on: all categories.
    assert_eq!(f.debug_logging(true, &[]), fmi2OK);
    f.log.take();
    exercise(&f, 0.4);
    let cats = categories(&f);
    assert!(
        cats.contains(&"logStatusWarning".into()) && cats.contains(&"logCalls".into()),
        "{cats:?}"
    );
}

#[test]
fn discard_is_logged_under_its_category() {
    let f = Fmu::try_new("discard", true).unwrap();
    f.initialize();
    assert_eq!(f.debug_logging(true, &["logStatusDiscard"]), fmi2OK);
    assert_eq!(f.set_integer(FAULT, 1), fmi2OK);
    f.log.take();
    assert_eq!(f.step(0.0, 0.1), fmi2Discard);
    let log = f.log.take();
    assert_eq!(log.len(), 1);
    assert_eq!(log[0].category, "logStatusDiscard");
    assert_eq!(log[0].status, fmi2Discard);
    assert_eq!(log[0].message, "fmi2DoStep: fault 1: step at t=0 discarded");
}

#[test]
fn percent_signs_are_not_format_directives() {
    let f = Fmu::new("pct");
    assert_eq!(f.debug_logging(true, &["logStatusError"]), fmi2OK);
    assert_eq!(f.set_string(LABEL, "%s%n%d"), fmi2OK);
    assert_eq!(f.debug_logging(true, &["%s%n"]), fmi2Error);
    assert!(f.errors().last().unwrap().contains("'%s%n'"));
}

/// OMSimulator's way: loggingOn = true at fmi2Instantiate and never fmi2SetDebugLogging. That must give the
/// useful categories (warnings, discards, errors, information) but not one message per call.
#[test]
fn logging_on_alone_enables_the_default_categories_without_the_call_trace() {
    let f = Fmu::try_new("omsimulator-like", true).unwrap();
    f.initialize();
    for k in 0..10 {
        assert_eq!(f.set_real(RATE, 1.0), fmi2OK);
        assert_eq!(f.step(0.1 * k as f64, 0.1), fmi2OK);
        f.real(ANGLE);
    }
    let log = f.log.take();
    assert!(
        log.iter().all(|e| e.category != "logCalls"),
        "per-call trace without fmi2SetDebugLogging: {:?}",
        log.iter().map(|e| &e.message).collect::<Vec<_>>()
    );
    exercise(&f, 1.0);
    assert_eq!(categories(&f), vec!["logStatusWarning", "logStatusError"]);
    assert_eq!(f.set_integer(FAULT, 1), fmi2OK);
    assert_eq!(f.step(1.1, 0.1), fmi2Discard);
    assert_eq!(categories(&f), vec!["logStatusDiscard"]);
}

/// Naming logCalls (or logAll, or nCategories = 0, the standard's "all") turns the trace on; the messages are
/// plain text with FMI argument names, no Rust debug formatting.
#[test]
fn the_call_trace_is_opt_in_and_plain_text() {
    let f = Fmu::try_new("traced", true).unwrap();
    assert_eq!(f.debug_logging(true, &["logCalls"]), fmi2OK);
    f.log.take();
    f.initialize();
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    let messages: Vec<String> = f
        .log
        .take()
        .into_iter()
        .filter(|e| e.category == "logCalls")
        .map(|e| e.message)
        .collect();
    assert!(
        messages
            .iter()
            .any(|m| m
                .starts_with("fmi2DoStep(currentCommunicationPoint=0, communicationStepSize=0.1")),
        "{messages:?}"
    );
    for m in &messages {
        assert_no_debug_formatting(m);
    }
}

/// Rust's `{:?}` of an Option or a string shows as `Some(`, `None` or `"`; messages are for people.
fn assert_no_debug_formatting(message: &str) {
    for pattern in ["Some(", "None", "\"", "[\""] {
        assert!(
            !message.contains(pattern),
            "Rust debug formatting ({pattern}) in the log message {message:?}"
        );
    }
}

/// The instantiation trace names the arguments as the standard does, quoting strings plainly.
#[test]
fn instantiate_and_error_messages_use_plain_text() {
    // SetDebugLogging cannot come before fmi2Instantiate: read the errors, which are always delivered.
    let f = Fmu::try_new("plain", true).unwrap();
    assert_eq!(f.set_real(9999, 1.0), fmi2Error);
    assert_eq!(f.set_string(ANGLE, "x"), fmi2Error);
    assert_eq!(f.debug_logging(true, &["logNothing"]), fmi2Error);
    let errors = f.errors();
    assert_eq!(errors.len(), 3, "{errors:?}");
    for m in &errors {
        assert_no_debug_formatting(m);
    }
    assert!(errors[1].contains("'angle'"), "{errors:?}");
    assert!(errors[2].contains("'logNothing'"), "{errors:?}");
}
