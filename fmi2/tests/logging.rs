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
    // loggingOn at instantiation: all categories, including every call.
    let cats = categories(&f);
    assert!(
        cats.iter().filter(|c| *c == "logCalls").count() >= 3,
        "{cats:?}"
    );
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
    assert!(f.errors().last().unwrap().contains("\"%s%n\""));
}
