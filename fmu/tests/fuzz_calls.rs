//! Call-sequence fuzzer of the C boundary of both standards, FMI 2.0 and FMI 3.0, in
//! Co-Simulation and Model Exchange.
//!
//! Random sequences of all the standard's functions (44 of FMI 2.0, 75 of FMI 3.0), with
//! random arguments (valid and invalid value references, NULL pointers, zero and wrong
//! lengths, NaN/±inf/huge/negative values and times, FMI 3.0's Int64 beyond 32 bits, wrong
//! instance and FMU-state handles, among them instances of the other standard of the same
//! library; never a double free or a use after free), are run against the exported
//! `extern "C"` functions on instances of both interfaces (both always live), and against
//! a model of the standard written here from its text: FMI 2.0 §4.2.4 and §3.2.3 (the
//! Co-Simulation and Model Exchange state tables and their footnotes) and §2.1 (arguments,
//! FMU states); FMI 3.0 §2.3 (common states), §3.2 (Model Exchange) and §4.2
//! (Co-Simulation), the functions each state's "Allowed Function Calls" lists. The tables
//! (`fuzz_calls/fmi2/table.rs`, `fuzz_calls/fmi3/table.rs`) are independent of the
//! implementation's (`fmi-layer/src/state_machine*.rs`); where this FMU documents that it
//! accepts more than the standard's table, the table says so apart. Every returned status,
//! every value read back (the time, parameters, inputs, outputs, continuous states,
//! derivatives, nominals, event updates), the state the instance ends up in and the logger
//! messages are checked against the model; outputs and derivatives against a reference
//! co-simulation model at the instance's inputs and parameters (`model::Reference`).
//!
//! What the model predicts beyond the standard is this FMU's documented contract (docs/fmi.md,
//! `fmi-layer/src/instance.rs`): a rejected call logs why and changes no value; under FMI
//! 2.0 it returns fmi2Error and the instance stays where it was (the standard allows it to
//! become unusable), under FMI 3.0 an fmi3Error terminates (§2.3.1) and a value outside its
//! range is refused with fmi3Discard.
//!
//! Written once for both standards (`fuzz_calls/`: `fuzzer.rs` the checks, argument choice
//! and values predicted, `model.rs` what is predicted, `instances.rs`, `values.rs`,
//! `capabilities.rs`, `co_simulation.rs`, `model_exchange.rs` and `fmu_states.rs` the
//! calls); what differs is each standard's adapter (`adapter.rs`: `fmi2/`, `fmi3/`), its
//! functions and their C calls, its state model and its conventions.
//!
//! - CI run: `cargo test -p regenblend-fmu --test fuzz_calls` (a fixed seed per standard).
//! - Reproduce a failure: `REGENBLEND_FUZZ_SEED=<seed> cargo test -p regenblend-fmu --test
//!   fuzz_calls fmi2:: -- --nocapture` (or `fmi3::`; the seed is in the failure message).
//! - Long run (prints calls/s and the status tables): `cargo test --release -p
//!   regenblend-fmu --test fuzz_calls -- --ignored --nocapture` (`REGENBLEND_FUZZ_CALLS`
//!   per seed, default 2,000,000, over `REGENBLEND_FUZZ_SEEDS` seeds, default 5).

mod common;
mod fuzz_calls {
    pub mod adapter;
    pub mod capabilities;
    pub mod co_simulation;
    pub mod fmi2;
    pub mod fmi3;
    pub mod fmu_states;
    pub mod fuzzer;
    pub mod instances;
    pub mod model;
    pub mod model_exchange;
    pub mod rng;
    pub mod values;
}

use common::Status;
use fmi_layer::Interface;
use fuzz_calls::adapter::Adapter;
use fuzz_calls::fuzzer::{label, Fuzzer};
use fuzz_calls::model::Class;
use std::collections::BTreeSet;

fn env_u64(name: &str) -> Option<u64> {
    let text = std::env::var(name).ok()?;
    let t = text.trim();
    let parsed = match t.strip_prefix("0x") {
        Some(hex) => u64::from_str_radix(hex, 16),
        None => t.parse(),
    };
    Some(parsed.unwrap_or_else(|e| panic!("{name} = {text:?}: {e}")))
}

/// Runs `calls` calls from `seed`; panics with the seed and the last calls on a mismatch.
fn run<S: Adapter>(seed: u64, calls: u64, fresh_budget: u32) -> Fuzzer<S> {
    let mut f = Fuzzer::<S>::new(seed, fresh_budget);
    while f.calls < calls {
        if let Err(e) = f.step() {
            let _ = f.finish();
            panic!("{e}");
        }
    }
    if let Err(e) = f.finish() {
        panic!("{e}");
    }
    f
}

fn random_call_sequences_match_the_standard_state_table<S: Adapter>() {
    let seed = env_u64("REGENBLEND_FUZZ_SEED").unwrap_or(S::CI_SEED);
    let calls = env_u64("REGENBLEND_FUZZ_CALLS").unwrap_or(S::CI_CALLS);
    let f = run::<S>(seed, calls, S::CI_FRESH);
    let report = f.report();
    eprintln!("{report}");
    assert!(f.calls >= calls);
    // The run must have exercised the whole surface: every function of the standard, every
    // class, and every status this FMU can return, on instances of both interfaces; each
    // function of one interface called on its instances and refused on the other's; every
    // state each interface can be in.
    let functions: BTreeSet<&str> = f.per_function.keys().map(|(f, _, _)| *f).collect();
    assert_eq!(functions.len(), S::FUNCTIONS, "{report}");
    let standard: BTreeSet<&str> = S::standard_functions().into_iter().collect();
    assert_eq!(functions, standard, "{report}");
    let ran = |function: &str, kind: &str, classes: &[Class]| {
        classes
            .iter()
            .any(|c| f.per_function.contains_key(&(function, kind, *c)))
    };
    let seen = f.per_state.borrow();
    for (interface, other) in [
        (Interface::CoSimulation, Interface::ModelExchange),
        (Interface::ModelExchange, Interface::CoSimulation),
    ] {
        let kind = label(interface);
        for class in [Class::Valid, Class::BadArgument, Class::IllegalState] {
            assert!(
                f.stats.keys().any(|(i, c, _)| *i == kind && *c == class),
                "{kind} {class:?} never ran\n{report}"
            );
        }
        for function in S::only(interface) {
            let any = [Class::Valid, Class::BadArgument, Class::IllegalState];
            assert!(
                ran(function, kind, &any),
                "{function} never ran on a {kind} instance"
            );
            let refused = ran(function, label(other), &[Class::IllegalState]);
            assert!(
                refused,
                "{function} never refused on a {} instance",
                label(other)
            );
        }
        for phase in S::phases(interface) {
            let n = seen.get(&(kind, *phase)).copied().unwrap_or(0);
            assert!(
                n >= S::CALLS_PER_STATE,
                "{kind} {}: {n} calls\n{report}",
                S::column(*phase)
            );
        }
    }
    assert!(f.stats.keys().any(|(_, c, _)| *c == Class::WrongHandle));
    for status in [Status::OK, Status::Discard, Status::Error] {
        assert!(
            f.stats.keys().any(|(_, _, s)| *s == status),
            "{status:?} never seen"
        );
    }
    assert!(!f.stats.keys().any(|(_, _, s)| *s == Status::Fatal));
    let refused_step = f
        .stats
        .keys()
        .any(|(_, c, s)| *c == Class::Valid && *s == Status::Discard);
    assert!(refused_step, "no refused step\n{report}");
}

/// The fuzzer tells a table that differs from the standard's: with one cell of this test's
/// table turned over (a call made legal where the standard forbids it, or illegal where it
/// allows it) the implementation's statuses no longer match within a short run.
fn a_table_with_one_cell_turned_over_is_caught<S: Adapter>() {
    for &(function, phase) in S::MUTATIONS {
        let mut f = Fuzzer::<S>::new(S::CI_SEED ^ 0x5eed, S::CI_FRESH);
        f.flipped = Some((function, phase));
        let mut caught = None;
        while caught.is_none() && f.calls < 200_000 {
            caught = f.step().err();
        }
        let _ = f.finish();
        let e = caught.unwrap_or_else(|| panic!("{function} in {phase:?} turned over: not caught"));
        assert!(e.contains(function), "{function} in {phase:?}: {e}");
    }
}

/// A misspelt name in the model's table, or in what the fuzzer calls, would make it allow
/// or refuse silently: every name is one of the standard's functions.
fn the_table_of_this_test_names_only_functions_of_the_standard<S: Adapter>() {
    let standard = S::standard_functions();
    assert_eq!(standard.len(), S::FUNCTIONS);
    let names = S::NAMES;
    let called = [
        names.set_debug_logging,
        names.free_instance,
        names.get_integer,
        names.exit_initialization,
        names.terminate,
        names.reset,
        names.do_step,
        names.get_fmu_state,
        names.set_fmu_state,
        names.free_fmu_state,
        names.serialized_size,
        names.serialize,
        names.deserialize,
        names.enter_event_mode,
        names.enter_continuous_time_mode,
        names.completed_integrator_step,
        names.discrete_states,
        names.set_time,
        names.set_continuous_states,
        S::GET_REAL,
        S::SET_REAL,
        S::SET_INTEGER,
    ];
    let listed = S::named()
        .into_iter()
        .chain(called)
        .chain(S::READS.iter().map(|(_, function, _)| *function))
        .chain(S::UNTYPED.iter().map(|u| u.function))
        .chain(S::UNSUPPORTED.iter().map(|(f, _)| *f))
        .chain(S::EVALUATING.iter().copied())
        .chain(S::MUTATIONS.iter().map(|(f, _)| *f));
    for f in listed {
        assert!(standard.contains(&f), "{f} is no {} function", S::NAME);
    }
}

fn long_run<S: Adapter>() {
    let calls = env_u64("REGENBLEND_FUZZ_CALLS").unwrap_or(2_000_000);
    let seeds = env_u64("REGENBLEND_FUZZ_SEEDS").unwrap_or(5);
    let first = env_u64("REGENBLEND_FUZZ_SEED").unwrap_or(S::CI_SEED + 1);
    let t0 = std::time::Instant::now();
    let mut total = 0;
    for seed in first..first + seeds {
        let f = run::<S>(seed, calls, 40);
        total += f.calls;
        eprintln!("{}", f.report());
    }
    let secs = t0.elapsed().as_secs_f64();
    eprintln!(
        "{} long run: {total} calls in {secs:.1} s ({:.0} calls/s)",
        S::NAME,
        total as f64 / secs
    );
}

for_both_standards!(
    random_call_sequences_match_the_standard_state_table,
    a_table_with_one_cell_turned_over_is_caught,
    the_table_of_this_test_names_only_functions_of_the_standard,
    #[ignore = "long run: cargo test --release -p regenblend-fmu --test fuzz_calls -- --ignored --nocapture"]
    long_run,
);
