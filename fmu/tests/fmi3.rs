//! FMI 3.0 through the C boundary of the one `RegenBlend.so`, beside FMI 2.0: a whole
//! schedule gives every Real output bit for bit as FMI 2.0 does; neither standard accepts
//! the other's handles or FMU states; instantiation refuses what the FMU does not offer
//! with a message; an error terminates the instance (FMI 3.0 §2.3.1) and a reset revives
//! it; enumerations travel as Int64; start values are readable before initialization.

mod common;

use common::fmi3::*;
use common::{Fmi3, Standard};
use fmi_layer::{Causality, Type};
use model_description::VARIABLES;
use regenblend::params::Params;
use regenblend::schedule::builtin;
use regenblend::vehicle::demand_trace;
use std::ffi::CString;
use std::ptr;

fn real_outputs() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && matches!(v.ty, Type::Real { .. }))
        .map(|v| v.vr)
        .collect()
}

/// Every Real output after every step of UDDS through FMI 2.0 and through FMI 3.0.
#[test]
fn fmi3_co_simulation_gives_the_bits_of_fmi2() {
    let params = Params::default();
    let trace = demand_trace(&builtin("udds").unwrap(), &params.vehicle, &params.options);
    let outputs = real_outputs();
    let inputs = [vr("speed"), vr("drive_demand"), vr("brake_demand")];
    let n = trace.time_s.len() - 1;
    let mut by2 = Vec::with_capacity(n * outputs.len());
    let mut by3 = Vec::with_capacity(n * outputs.len());
    let mut values = vec![0.0; outputs.len()];

    let r2 = common::Resources::default_params("fmi3-vs-fmi2-a");
    let log2 = Log::new();
    let functions = common::callbacks(&log2);
    let c2 = common::instantiate("fmi2", &r2.uri(), &functions);
    let r3 = Resources::default_params("fmi3-vs-fmi2-b");
    let log3 = Log::new();
    let c3 = instantiate_cs("fmi3", &resource_path(&r3), &log3);
    assert!(
        !c2.is_null() && !c3.is_null(),
        "{:?} {:?}",
        log2.all(),
        log3.all()
    );
    // SAFETY: both instances live until freed at the end; arrays have the lengths passed.
    unsafe {
        common::initialize(c2);
        initialize(c3, 0.0);
        let mut t = trace.time_s[0];
        for k in 0..n {
            let u = [
                trace.speed_m_s[k],
                trace.drive_force_n[k],
                trace.brake_force_n[k],
            ];
            let h = trace.time_s[k + 1] - trace.time_s[k];
            assert_eq!(
                common::fmi2SetReal(c2, inputs.as_ptr(), 3, u.as_ptr()),
                Status::OK
            );
            assert_eq!(common::fmi2DoStep(c2, t, h, common::fmi2True), Status::OK);
            let s = common::fmi2GetReal(c2, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
            assert_eq!(s, Status::OK);
            by2.extend(values.iter().map(|x| x.to_bits()));

            assert_eq!(
                fmi3SetFloat64(c3, inputs.as_ptr(), 3, u.as_ptr(), 3),
                Status::OK
            );
            let (s, last) = do_step(c3, t, h);
            assert_eq!(s, Status::OK, "step {k}");
            assert_eq!(last.to_bits(), (t + h).to_bits(), "lastSuccessfulTime");
            let n = outputs.len();
            let s = fmi3GetFloat64(c3, outputs.as_ptr(), n, values.as_mut_ptr(), n);
            assert_eq!(s, Status::OK);
            by3.extend(values.iter().map(|x| x.to_bits()));
            t += h;
        }
        common::fmi2FreeInstance(c2);
        fmi3FreeInstance(c3);
    }
    assert!(
        log2.is_empty() && log3.is_empty(),
        "{:?} {:?}",
        log2.all(),
        log3.all()
    );
    assert_eq!(by2.len(), n * outputs.len());
    if let Some(k) = (0..by2.len()).find(|&k| by2[k] != by3[k]) {
        panic!("value {k} differs: {:#x} vs {:#x}", by2[k], by3[k]);
    }
}

#[test]
fn neither_standard_takes_the_other_standards_handles_or_states() {
    let r2 = common::Resources::default_params("cross-a");
    let r3 = Resources::default_params("cross-b");
    let (log2, log3) = (Log::new(), Log::new());
    let functions = common::callbacks(&log2);
    let c2 = common::instantiate("fmi2", &r2.uri(), &functions);
    let c3 = instantiate_cs("fmi3", &resource_path(&r3), &log3);
    // SAFETY: live instances of either standard (refused by magic when crossed); FMU
    // states freed before the instances.
    unsafe {
        common::initialize(c2);
        initialize(c3, 0.0);
        let (mut a, mut b, mut e, mut last) = (false, false, false, 0.0);
        let s = fmi3DoStep(c2, 0.0, 1.0, true, &mut a, &mut b, &mut e, &mut last);
        assert_eq!(s, Status::Error);
        assert_eq!(
            common::fmi2DoStep(c3, 0.0, 1.0, common::fmi2True),
            Status::Error
        );
        common::fmi2FreeInstance(c3); // ignored: not an FMI 2.0 instance
        fmi3FreeInstance(c2); // ignored: not an FMI 3.0 instance
        assert!(
            log2.is_empty() && log3.is_empty(),
            "wrong handles log nothing"
        );
        // An FMI 2.0 state is not an FMI 3.0 state, in memory or serialized.
        let mut s2: common::fmi2FMUstate = ptr::null_mut();
        assert_eq!(common::fmi2GetFMUstate(c2, &mut s2), Status::OK);
        assert_eq!(fmi3SetFMUState(c3, s2), Status::Error);
        assert!(log3.all()[0].message.contains("not a state of this FMU"));
        // The error terminated the FMI 3.0 instance; a reset brings it back.
        assert_eq!(do_step(c3, 0.0, 1.0).0, Status::Error);
        assert!(log3.all()[1].message.contains("called in state Terminated"));
        let mut bytes = vec![0u8; 4096];
        let mut n = 0;
        assert_eq!(
            common::fmi2SerializedFMUstateSize(c2, s2, &mut n),
            Status::OK
        );
        assert_eq!(
            common::fmi2SerializeFMUstate(c2, s2, bytes.as_mut_ptr().cast(), n),
            Status::OK
        );
        let mut s3: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(c3, bytes.as_ptr(), n, &mut s3),
            Status::Error
        );
        assert!(s3.is_null());
        assert!(log3.all()[2].message.contains("not a serialized FMU state"));
        assert_eq!(common::fmi2FreeFMUstate(c2, &mut s2), Status::OK);
        assert_eq!(fmi3Reset(c3), Status::OK);
        initialize(c3, 0.0);
        assert_eq!(do_step(c3, 0.0, 1.0).0, Status::OK);
        common::fmi2FreeInstance(c2);
        fmi3FreeInstance(c3);
    }
}

/// fmi3InstantiateCoSimulation with the given token, `eventModeUsed`, required
/// intermediate variables and `loggingOn`: NULL or not, and what was logged.
fn try_cs(
    token: Option<&str>,
    event_mode: bool,
    required: &[u32],
    logging_on: bool,
) -> (bool, Vec<Entry>) {
    let r = Resources::default_params(&format!("inst-{event_mode}-{}", required.len()));
    let log = Log::new();
    let token = token.map(|t| CString::new(t).unwrap());
    let name = CString::new("inst").unwrap();
    // SAFETY: NUL-terminated strings, `required` holds its length; freed below.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ref().map_or(ptr::null(), |t| t.as_ptr()),
            resource_path(&r).as_ptr(),
            false,
            logging_on,
            event_mode,
            true,
            required.as_ptr(),
            required.len(),
            log.env(),
            Some(logger),
            None,
        )
    };
    let made = !c.is_null();
    // SAFETY: a live instance or NULL (ignored).
    unsafe { fmi3FreeInstance(c) };
    (made, log.all())
}

#[test]
fn instantiation_refuses_what_the_fmu_does_not_offer_with_a_message() {
    let good = model_description::instantiation_token();
    assert!(
        try_cs(Some(good), false, &[], true).0,
        "earlyReturnAllowed alone is fine"
    );
    for (token, event_mode, required, phrase) in [
        (
            Some(model_description::guid()),
            false,
            &[][..],
            "does not match this binary's",
        ),
        (None, false, &[], "instantiationToken is NULL"),
        (Some(good), true, &[], "hasEventMode=\"false\""),
        (
            Some(good),
            false,
            &[1u32][..],
            "intermediateUpdate=\"true\"",
        ),
    ] {
        let (made, log) = try_cs(token, event_mode, required, true);
        assert!(!made, "{phrase}");
        assert!(
            log.iter().any(|e| e.status == 3
                && e.message.starts_with("fmi3InstantiateCoSimulation: ")
                && e.message.contains(phrase)),
            "{phrase}: {log:?}"
        );
        // FMI 3.0 §2.3.1: with loggingOn = fmi3False, logMessage is never called.
        let (made, log) = try_cs(token, event_mode, required, false);
        assert!(!made && log.is_empty(), "{phrase}: {log:?}");
    }
    let log = Log::new();
    let name = CString::new("se").unwrap();
    let token = token();
    // SAFETY: NUL-terminated strings; no instance is made.
    let c = unsafe {
        fmi3InstantiateScheduledExecution(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            true,
            log.env(),
            Some(logger),
            None,
            None,
            None,
        )
    };
    assert!(c.is_null());
    assert!(log.all()[0]
        .message
        .contains("does not offer Scheduled Execution"));
    // No logger: no message, still refused or made as the arguments say.
    let r = Resources::default_params("no-logger");
    let name = CString::new("quiet").unwrap();
    // SAFETY: NUL-terminated strings; freed below.
    unsafe {
        let c = fmi3InstantiateModelExchange(
            name.as_ptr(),
            token.as_ptr(),
            resource_path(&r).as_ptr(),
            false,
            false,
            ptr::null_mut(),
            None,
        );
        assert!(!c.is_null());
        assert_eq!(
            fmi3DoStep(
                c,
                0.0,
                1.0,
                true,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut()
            ),
            Status::Error
        );
        fmi3FreeInstance(c);
    }
}

#[test]
fn enumerations_travel_as_int64_and_start_values_are_readable_before_initialization() {
    let r = Resources::default_params("int64");
    let log = Log::new();
    let c = instantiate_cs("int64", &resource_path(&r), &log);
    let (strategy, region) = (vr("strategy"), vr("machine.region"));
    // SAFETY: a live instance, freed at the end; one-element arrays.
    unsafe {
        let mut x = 0i64;
        assert_eq!(fmi3GetInt64(c, &strategy, 1, &mut x, 1), Status::OK);
        assert_eq!(x, 5, "the default strategy is optimal (item 5)");
        assert_eq!(fmi3SetInt64(c, &strategy, 1, &2, 1), Status::OK);
        assert_eq!(fmi3GetInt64(c, &strategy, 1, &mut x, 1), Status::OK);
        assert_eq!(x, 2);
        // A calculated output has no value before initialization.
        let s = fmi3GetInt64(c, &region, 1, &mut x, 1);
        assert_eq!(s, Status::Error);
        assert!(log.all()[0]
            .message
            .contains("machine.region is calculated at initialization"));
        assert_eq!(fmi3Reset(c), Status::OK);
        // Beyond 32 bits: refused by its exact value, the instance unchanged (Discard).
        assert_eq!(fmi3SetInt64(c, &strategy, 1, &3, 1), Status::OK);
        log.clear();
        let big = 1i64 << 40;
        assert_eq!(fmi3SetInt64(c, &strategy, 1, &big, 1), Status::Discard);
        assert_eq!(fmi3GetInt64(c, &strategy, 1, &mut x, 1), Status::OK);
        assert_eq!(x, 3, "the value set before is kept");
        let m = &log.all()[0];
        assert_eq!(m.category, "logStatusDiscard");
        assert!(
            m.message
                .contains("strategy = 1099511627776 rejected: Strategy allows 1 (friction_only)"),
            "{m:?}"
        );
        // Int32 is not the accessor of an enumeration.
        let mut y = 0i32;
        assert_eq!(fmi3GetInt32(c, &strategy, 1, &mut y, 1), Status::Error);
        assert!(log.all()[1].message.contains("strategy (value reference"));
        assert!(log.all()[1].message.contains("is of type Enumeration"));
        // nValues must equal nValueReferences (scalars).
        assert_eq!(fmi3Reset(c), Status::OK);
        let mut two = [0i64; 2];
        assert_eq!(
            fmi3GetInt64(c, &strategy, 1, two.as_mut_ptr(), 2),
            Status::Error
        );
        assert!(log.all()[2].message.contains("nValues = 2"));
        assert_eq!(fmi3Reset(c), Status::OK);
        initialize(c, 0.0);
        assert_eq!(fmi3GetInt64(c, &region, 1, &mut x, 1), Status::OK);
        assert!((1..=5).contains(&x));
        fmi3FreeInstance(c);
    }
}

#[test]
fn an_error_terminates_the_instance_and_a_reset_or_an_fmu_state_revives_it() {
    let r = Resources::default_params("terminate");
    let log = Log::new();
    let c = instantiate_cs("terminate", &resource_path(&r), &log);
    // SAFETY: a live instance, freed at the end.
    unsafe {
        initialize(c, 0.0);
        let speed = vr("speed");
        assert_eq!(fmi3SetFloat64(c, &speed, 1, &12.0, 1), Status::OK);
        let mut saved: fmi3FMUState = ptr::null_mut();
        assert_eq!(fmi3GetFMUState(c, &mut saved), Status::OK);
        // A bad step size is an illegal argument: fmi3Error, and the instance terminates.
        assert_eq!(do_step(c, 0.0, -1.0).0, Status::Error);
        assert_eq!(do_step(c, 0.0, 1.0).0, Status::Error);
        let messages: Vec<String> = log.all().into_iter().map(|e| e.message).collect();
        assert!(
            messages[0].contains("communicationStepSize = -1"),
            "{messages:?}"
        );
        assert!(
            messages[1].contains("fmi3DoStep called in state Terminated"),
            "{messages:?}"
        );
        // Values stay readable (for debugging, §2.3.9).
        assert_eq!(get_f64(c, speed), (Status::OK, 12.0));
        // The saved state brings back Step Mode with its values.
        assert_eq!(fmi3SetFMUState(c, saved), Status::OK);
        assert_eq!(do_step(c, 0.0, 1.0), (Status::OK, 1.0));
        assert_eq!(fmi3FreeFMUState(c, &mut saved), Status::OK);
        // An unknown log category: an error whose message escapes '#' (FMI 3.0 §2.3.1).
        log.clear();
        let category = CString::new("log#Calls").unwrap();
        let list = [category.as_ptr()];
        assert_eq!(
            fmi3SetDebugLogging(c, true, 1, list.as_ptr()),
            Status::Error
        );
        assert!(
            log.all()[0].message.contains("\"log##Calls\""),
            "{:?}",
            log.all()
        );
        assert_eq!(fmi3Reset(c), Status::OK);
        initialize(c, 0.0);
        assert_eq!(do_step(c, 0.0, 1.0), (Status::OK, 1.0));
        fmi3FreeInstance(c);
    }
}

/// A step the model cannot integrate (a demand of 1e308 N) is refused with fmi3Discard:
/// nothing integrated, the instance still in Step Mode at the same time (FMI 3.0 §4.2.1),
/// so the host can go on with other inputs or a shorter step.
#[test]
fn a_refused_step_is_discard_and_stays_in_step_mode() {
    let r = Resources::default_params("discard-step");
    let log = Log::new();
    let c = instantiate_cs("discard", &resource_path(&r), &log);
    let vrs = [vr("speed"), vr("drive_demand"), vr("brake_demand")];
    // SAFETY: a live instance, freed at the end; three-element arrays.
    unsafe {
        initialize(c, 0.0);
        let before = Fmi3::snapshot(c);
        let absurd = [30.0, 1e308, 0.0];
        assert_eq!(
            fmi3SetFloat64(c, vrs.as_ptr(), 3, absurd.as_ptr(), 3),
            Status::OK
        );
        assert_eq!(do_step(c, 0.0, 1.0), (Status::Discard, 0.0));
        // The refusing call also says (once) that the refused inputs leave the model's range.
        let said = log.all();
        assert_eq!(said.len(), 2, "{said:?}");
        let (w, m) = (&said[0], &said[1]);
        assert_eq!((w.status, w.category.as_str()), (1, "logStatusWarning"));
        assert!(w.message.contains("(machine.range = "), "{w:?}");
        assert_eq!((m.status, m.category.as_str()), (2, "logStatusDiscard"));
        assert!(m.message.starts_with("fmi3DoStep: "), "{m:?}");
        let moderate = [10.0, 300.0, 0.0];
        assert_eq!(
            fmi3SetFloat64(c, vrs.as_ptr(), 3, moderate.as_ptr(), 3),
            Status::OK
        );
        // The step goes on at inputs within the range, with nothing left to report.
        log.clear();
        assert_eq!(do_step(c, 0.0, 1.0), (Status::OK, 1.0));
        assert!(log.all().is_empty(), "{:?}", log.all());
        assert_eq!(do_step(c, 1.0, 1.0), (Status::OK, 2.0));
        // Taken back to the start, the instance is where it was before the refused step.
        let mut s: fmi3FMUState = ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(c, before.as_ptr(), before.len(), &mut s),
            Status::OK
        );
        assert_eq!(fmi3SetFMUState(c, s), Status::OK);
        assert_eq!(get_f64(c, vr("energy.battery")), (Status::OK, 0.0));
        assert_eq!(fmi3FreeFMUState(c, &mut s), Status::OK);
        fmi3FreeInstance(c);
    }
}

/// The parameter-file story of FMI 2.0 holds in the FMI 3.0 archive: a `params.toml`
/// edited after packing is refused at instantiation, and the FMI 3.0 modelDescription.xml
/// beside `resources/` (start values on the variable's own element) names the parameter.
#[test]
fn an_edited_parameter_file_is_refused_naming_the_fmi3_start_value() {
    let root = Resources::empty("fmi3-starts");
    let resources = root.dir.join("resources");
    std::fs::create_dir_all(&resources).unwrap();
    let edited =
        model_description::default_params_toml().replace("initial_soc = 0.9", "initial_soc = 0.5");
    assert_ne!(edited, model_description::default_params_toml());
    std::fs::write(resources.join("params.toml"), &edited).unwrap();
    std::fs::write(
        root.dir.join("modelDescription.xml"),
        model_description::model_description_xml3(),
    )
    .unwrap();
    let log = Log::new();
    let c = instantiate_cs("starts", &path_arg(&resources), &log);
    assert!(c.is_null());
    let errors = log.all();
    assert!(
        errors[0]
            .message
            .contains("battery.initial_soc = 0.5 in the file, start 0.9 in the XML"),
        "{errors:?}"
    );
    // As packed, it instantiates.
    std::fs::write(
        resources.join("params.toml"),
        model_description::default_params_toml(),
    )
    .unwrap();
    let log = Log::new();
    let c = instantiate_me("starts", &path_arg(&resources), &log);
    assert!(!c.is_null(), "{:?}", log.all());
    // SAFETY: a live instance, freed once.
    unsafe { fmi3FreeInstance(c) };
}

/// fmi3InstantiateCoSimulation without a resourcePath: NULL, with a message that names the
/// FMI 3.0 argument (the parameters are read from resources/).
#[test]
fn a_null_resource_path_is_refused_naming_it() {
    let log = Log::new();
    let c = instantiate_cs_at("no-resources", None, &log);
    assert!(c.is_null());
    let all = log.all();
    assert!(
        all.iter().any(|e| e
            .message
            .contains("fmi3Instantiate*'s resourcePath is NULL")
            && e.message.contains("resources/params.toml")),
        "{all:?}"
    );
}

/// `resourcePath` as hosts pass it: an absolute path, a `file:` URI in either case of the
/// scheme (FMI 2.0-minded hosts) — each instantiates with the packed parameters; a relative
/// path is refused naming it.
#[test]
fn resource_paths_and_uris_are_read_and_a_relative_path_is_refused() {
    let r = Resources::default_params("fmi3-resource-forms");
    let uri = common::file_uri(&r.dir).into_string().unwrap();
    let upper = format!("FILE{}", &uri[4..]);
    for (form, path) in [
        ("path", resource_path(&r)),
        ("uri", CString::new(uri.clone()).unwrap()),
        ("upper-case uri", CString::new(upper).unwrap()),
    ] {
        let log = Log::new();
        let c = instantiate_cs("forms", &path, &log);
        assert!(!c.is_null(), "{form}: {:?}", log.all());
        // SAFETY: a live instance, freed once.
        unsafe { fmi3FreeInstance(c) };
    }
    let log = Log::new();
    let relative = CString::new("some/dir/resources/").unwrap();
    let c = instantiate_cs("relative", &relative, &log);
    assert!(c.is_null());
    let all = log.all();
    assert!(
        all.iter().any(|e| e
            .message
            .contains("resourcePath \"some/dir/resources/\" is not an absolute path")),
        "{all:?}"
    );
}

/// A serialized FMU state cut short anywhere in the model's bytes is refused by the
/// deserialization of both standards, naming why, with no state made; the whole one is
/// taken (FMI 3.0 §2.3.4 hands the bytes over at deserialization, so a damaged state is
/// reported there, not first when it is set).
#[test]
fn a_truncated_fmu_state_is_refused_where_it_is_deserialized() {
    let r2 = Resources::default_params("truncated2");
    let r3 = Resources::default_params("truncated3");
    let (log2, log3) = (Log::new(), Log::new());
    let functions = common::callbacks(&log2);
    let c2 = common::instantiate("truncated", &r2.uri(), &functions);
    let c3 = instantiate_cs("truncated", &resource_path(&r3), &log3);
    // SAFETY: live instances, freed at the end; buffers hold the lengths passed.
    unsafe {
        common::initialize(c2);
        initialize(c3, 0.0);
        let bytes3 = Fmi3::snapshot(c3);
        let mut s2: common::fmi2FMUstate = ptr::null_mut();
        assert_eq!(common::fmi2GetFMUstate(c2, &mut s2), Status::OK);
        let mut n2 = 0;
        assert_eq!(
            common::fmi2SerializedFMUstateSize(c2, s2, &mut n2),
            Status::OK
        );
        let mut bytes2 = vec![0u8; n2];
        let ser = common::fmi2SerializeFMUstate(c2, s2, bytes2.as_mut_ptr().cast(), n2);
        assert_eq!(ser, Status::OK);
        assert_eq!(common::fmi2FreeFMUstate(c2, &mut s2), Status::OK);
        // The layer's header is 27 bytes; cut inside the model's bytes.
        for keep in [27, 30, 40, bytes3.len() / 2, bytes3.len() - 1] {
            log3.clear();
            let mut s3: fmi3FMUState = ptr::null_mut();
            let got = fmi3DeserializeFMUState(c3, bytes3.as_ptr(), keep, &mut s3);
            assert_eq!(
                (got, s3.is_null()),
                (Status::Error, true),
                "fmi3, {keep} bytes"
            );
            let e = log3.all();
            assert!(
                e.iter()
                    .any(|e| e.message.starts_with("fmi3DeserializeFMUState: ")
                        && e.message.contains("state")),
                "{e:?}"
            );
            // The error terminated the FMI 3.0 instance: reset and initialize again.
            assert_eq!(fmi3Reset(c3), Status::OK);
            initialize(c3, 0.0);
        }
        for keep in [27, 30, 40, bytes2.len() / 2, bytes2.len() - 1] {
            log2.clear();
            let mut s2: common::fmi2FMUstate = ptr::null_mut();
            let got = common::fmi2DeSerializeFMUstate(c2, bytes2.as_ptr().cast(), keep, &mut s2);
            assert_eq!(
                (got, s2.is_null()),
                (Status::Error, true),
                "fmi2, {keep} bytes"
            );
            assert!(log2.all()[0]
                .message
                .starts_with("fmi2DeSerializeFMUstate: "));
        }
        let mut s3: fmi3FMUState = ptr::null_mut();
        let whole = fmi3DeserializeFMUState(c3, bytes3.as_ptr(), bytes3.len(), &mut s3);
        assert_eq!(whole, Status::OK);
        assert_eq!(fmi3SetFMUState(c3, s3), Status::OK);
        assert_eq!(fmi3FreeFMUState(c3, &mut s3), Status::OK);
        common::fmi2FreeInstance(c2);
        fmi3FreeInstance(c3);
    }
}
