//! The error type and status codes of the core (docs/conventions.md#errors-warnings-and-status-codes).
use cdpr_core::error::{
    check_finite, check_non_negative, check_positive, try_with_capacity, MAX_OUTPUT_LEN,
};
use cdpr_core::{CdprError, Status};

#[test]
fn status_codes_and_words_are_the_documented_table() {
    let table = [
        (Status::Ok, 0, "ok"),
        (Status::InvalidInput, 1, "invalid input"),
        (Status::NotConverged, 2, "not converged"),
        (Status::Slack, 3, "slack cable"),
        (Status::Infeasible, 4, "infeasible"),
        (Status::Degenerate, 5, "degenerate configuration"),
        (Status::Interrupted, 6, "interrupted"),
    ];
    for (s, code, word) in table {
        assert_eq!(s.code(), code);
        assert_eq!(s.to_string(), word);
    }
}

#[test]
fn display_texts_and_statuses_of_every_variant() {
    let cases = [
        (
            CdprError::invalid("l0", -1.0, "must be > 0"),
            "l0 = -1: must be > 0",
            Status::InvalidInput,
        ),
        (
            CdprError::NotConverged {
                what: "forward".into(),
                iterations: 7,
                residual: 1.5e-3,
            },
            "forward did not converge after 7 iterations (residual 1.500e-3)",
            Status::NotConverged,
        ),
        (
            CdprError::slack("chord < l0"),
            "slack cable: chord < l0",
            Status::Slack,
        ),
        (
            CdprError::Infeasible {
                context: "cable 2 at max".into(),
                cables: vec![2],
            },
            "infeasible: cable 2 at max",
            Status::Infeasible,
        ),
        (
            CdprError::degenerate("folded"),
            "degenerate configuration: folded",
            Status::Degenerate,
        ),
        (CdprError::Interrupted, "interrupted", Status::Interrupted),
    ];
    for (e, text, status) in cases {
        assert_eq!(e.to_string(), text);
        assert_eq!(e.status(), status);
    }
}

#[test]
fn in_cable_names_the_cable_and_puts_it_first() {
    let e = CdprError::invalid("ea", 0.0, "must be > 0").in_cable(3, "cable 'NE'");
    assert_eq!(e.to_string(), "cables[3].ea = 0: must be > 0 (cable 'NE')");
    assert!(e.cables().is_empty());
    let e = CdprError::Infeasible {
        context: "at max".into(),
        cables: vec![5],
    }
    .in_cable(1, "cable 1");
    assert_eq!(e.to_string(), "infeasible: cable 1: at max");
    assert_eq!(e.cables(), &[1, 5]);
    let e = CdprError::slack("too long").in_cable(2, "c2");
    assert_eq!(
        (e.to_string().as_str(), e.cables()),
        ("slack cable: c2: too long", &[2][..])
    );
    let e = CdprError::degenerate("vertical").in_cable(0, "c0");
    assert_eq!(e.cables(), &[0]);
    let e = CdprError::NotConverged {
        what: "solve".into(),
        iterations: 3,
        residual: 1.0,
    }
    .in_cable(4, "c4");
    assert!(
        e.to_string().starts_with("c4: solve did not converge"),
        "{e}"
    );
    assert_eq!(
        CdprError::Interrupted.in_cable(1, "x"),
        CdprError::Interrupted
    );
    // in_field prefixes input fields only.
    let e = CdprError::invalid("l0", 1.0, "r").in_field("cables[7].");
    assert_eq!(e.to_string(), "cables[7].l0 = 1: r");
    assert_eq!(CdprError::slack("s").in_field("p."), CdprError::slack("s"));
}

#[test]
fn range_checks_accept_and_refuse_the_documented_ranges() {
    assert_eq!(check_finite("x", -2.0), Ok(-2.0));
    assert!(check_finite("x", f64::NAN).is_err());
    assert!(check_finite("x", f64::INFINITY).is_err());
    assert_eq!(check_positive("x", 1e-300), Ok(1e-300));
    assert!(check_positive("x", 0.0).is_err());
    assert_eq!(check_non_negative("x", 0.0), Ok(0.0));
    let e = check_non_negative("weight", -1e-3).unwrap_err();
    assert_eq!(e.to_string(), "weight = -0.001: must be finite and >= 0");
}

#[test]
fn try_with_capacity_refuses_sizes_above_the_limit() {
    assert_eq!(MAX_OUTPUT_LEN, 1 << 30);
    let v: Vec<f64> = try_with_capacity("n", Some(10)).unwrap();
    assert!(v.is_empty() && v.capacity() >= 10);
    let e = try_with_capacity::<f64>("poses", Some(MAX_OUTPUT_LEN + 1)).unwrap_err();
    assert_eq!(e.status(), Status::InvalidInput);
    assert!(
        e.to_string()
            .starts_with("poses = 1073741825: the output would hold more than"),
        "{e}"
    );
    // An overflowed size (None from checked_mul) is refused, never allocated.
    let e = try_with_capacity::<f64>("items", 10usize.checked_mul(usize::MAX)).unwrap_err();
    assert!(e.to_string().starts_with("items = inf"), "{e}");
}
