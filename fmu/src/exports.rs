//! The 34 exported FMI 2.0 Co-Simulation functions (25 common + 9 CS). Each checks its
//! pointers, converts C values and forwards to [`Instance`]; each runs inside
//! `catch_unwind`, so a panic becomes `fmi2Fatal` with a logged message, never an abort.
//!
//! `fmi2Component` is a `Box<Handle>`; `fmi2FMUstate` a `Box<StateHandle>`. Both start with
//! a magic number that is checked (best effort against foreign pointers) and cleared on
//! free. There is no global state: everything lives in the handles.
#![allow(non_snake_case)]

use crate::fmi2::*;
use crate::instance::{FmuState, Instance, LogSink};
use crate::state_machine::Call;
use crate::uri::file_uri_to_path;
use regenblend::cosim::CoSim;
use std::any::Any;
use std::ffi::{c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

const INSTANCE_MAGIC: u64 = 0x5245_4745_4e42_4c44; // "REGENBLD"
const STATE_MAGIC: u64 = 0x5245_4745_4e53_5441; // "REGENSTA"

/// `repr(C)` so that `magic` is the first 8 bytes, readable before the pointer is trusted.
#[repr(C)]
struct Handle {
    magic: u64,
    instance: Instance<CoSim>,
}

/// `repr(C)` for the same reason as [`Handle`].
#[repr(C)]
struct StateHandle {
    magic: u64,
    state: FmuState,
}

fn panic_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// The instance behind `c`, if it is one of ours.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`fmi2Instantiate`] and not yet freed.
unsafe fn handle<'a>(c: fmi2Component) -> Option<&'a mut Handle> {
    if c.is_null() {
        return None;
    }
    // SAFETY: by the contract `c` points to at least 8 readable bytes (a live `Handle`
    // starts with its magic, repr(C)); read as a plain u64 before any reference is made, so
    // a pointer to some other object of the host (an FMU state, a buffer) is refused.
    let magic = unsafe { ptr::read_unaligned(c as *const u64) };
    if magic != INSTANCE_MAGIC {
        return None;
    }
    // SAFETY: the magic says `c` is a live Handle made by fmi2Instantiate.
    Some(unsafe { &mut *(c as *mut Handle) })
}

/// Runs `f` on the instance, catching panics.
///
/// # Safety
/// As for [`handle`].
unsafe fn with(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance<CoSim>) -> Status,
) -> Status {
    // SAFETY: forwarded contract.
    let Some(h) = (unsafe { handle(c) }) else {
        return Status::Error;
    };
    match catch_unwind(AssertUnwindSafe(|| f(&mut h.instance))) {
        Ok(status) => status,
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            catch_unwind(AssertUnwindSafe(|| h.instance.fatal(call, &text)))
                .unwrap_or(Status::Fatal)
        }
    }
}

/// `n` elements at `p`, or `None` for a NULL pointer with `n > 0` or a length no
/// allocation can have.
///
/// # Safety
/// A non-NULL `p` points to `n` valid, initialized `T`s that stay valid for `'a`.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-NULL, length bounded, validity per the contract.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Mutable counterpart of [`slice`].
///
/// # Safety
/// A non-NULL `p` points to `n` writable `T`s, not aliased during `'a`.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-NULL, length bounded, validity per the contract.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string as Rust text (`None` for NULL).
///
/// # Safety
/// A non-NULL `p` is NUL-terminated.
unsafe fn text(p: fmi2String) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated per the contract.
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// A log sink calling the host's logger with `"%s"` as the format.
fn sink(functions: fmi2CallbackFunctions, name: &str) -> LogSink {
    let name = CString::new(name.replace('\0', " ")).unwrap_or_default();
    Box::new(move |status, category, message| {
        let Some(logger) = functions.logger else {
            return;
        };
        let category = CString::new(category.replace('\0', " ")).unwrap_or_default();
        let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        // SAFETY: `logger` is the host's fmi2CallbackLogger; every string is NUL-terminated
        // and outlives the call; the format "%s" consumes exactly the one `char*` passed.
        unsafe {
            logger(
                functions.componentEnvironment,
                name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    })
}

// ---------------------------------------------------------------- common functions (25)

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const fmi2Char {
    TYPES_PLATFORM.as_ptr().cast()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const fmi2Char {
    VERSION.as_ptr().cast()
}

/// # Safety
/// FMI 2.0 calling contract: `c` from fmi2Instantiate; `categories` holds `n` C strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: FMI calling contract (see the function's Safety section).
    unsafe {
        with(c, Call::SetDebugLogging, |i| {
            let Some(list) = slice(categories, nCategories) else {
                return i.null_argument(Call::SetDebugLogging, "categories[]", nCategories);
            };
            let mut names = Vec::with_capacity(list.len());
            for p in list {
                match text(*p) {
                    Some(s) => names.push(s),
                    None => return i.null_argument(Call::SetDebugLogging, "a category", 1),
                }
            }
            i.set_debug_logging(loggingOn != fmi2False, &names)
        })
    }
}

/// # Safety
/// FMI 2.0 calling contract: strings NUL-terminated or NULL, `functions` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return ptr::null_mut();
    }
    // SAFETY: non-NULL, points to the host's callback struct; copied, not retained.
    let functions = unsafe { *functions };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: FMI calling contract for the strings.
        let name = unsafe { text(instanceName) }.unwrap_or_default();
        let log = sink(functions, &name);
        let fail = |message: &str| {
            log(
                Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: {message}"),
            );
            ptr::null_mut()
        };
        if functions.logger.is_none() {
            return ptr::null_mut();
        }
        if fmuType != fmi2CoSimulation {
            return fail(&format!(
                "fmuType = {fmuType}: this FMU supports Co-Simulation ({fmi2CoSimulation}) only"
            ));
        }
        // SAFETY: FMI calling contract for the strings.
        let Some(guid) = (unsafe { text(fmuGUID) }) else {
            return fail("fmuGUID is NULL");
        };
        // SAFETY: FMI calling contract for the strings.
        let resources = match unsafe { text(fmuResourceLocation) } {
            None => None,
            Some(uri) => match file_uri_to_path(&uri) {
                Ok(p) => Some(p),
                Err(e) => return fail(&e),
            },
        };
        match Instance::<CoSim>::new(
            &name,
            &guid,
            resources.as_deref(),
            loggingOn != fmi2False,
            sink(functions, &name),
        ) {
            Ok(instance) => Box::into_raw(Box::new(Handle {
                magic: INSTANCE_MAGIC,
                instance,
            })) as fmi2Component,
            Err(_) => ptr::null_mut(), // already logged
        }
    }));
    result.unwrap_or_else(|payload| {
        let text = panic_text(payload.as_ref());
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: FMI calling contract for the strings.
            let name = unsafe { text_or_empty(instanceName) };
            sink(functions, &name)(
                Status::Fatal,
                "logStatusFatal",
                &format!("fmi2Instantiate: internal error (panic): {text}"),
            )
        }));
        ptr::null_mut()
    })
}

/// [`text`], empty for NULL.
///
/// # Safety
/// As for [`text`].
unsafe fn text_or_empty(p: fmi2String) -> String {
    // SAFETY: forwarded contract.
    unsafe { text(p) }.unwrap_or_default()
}

/// # Safety
/// `c` from fmi2Instantiate, not used again afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: FMI calling contract.
    let Some(h) = (unsafe { handle(c) }) else {
        return;
    };
    let legal = catch_unwind(AssertUnwindSafe(|| h.instance.check(Call::FreeInstance)));
    match legal {
        Ok(Status::OK) => {}
        Ok(_) => return, // illegal in this state: logged, nothing freed
        // A panic while checking: the instance is in an unknown state, so it is freed.
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                h.instance.fatal(Call::FreeInstance, &text)
            }));
        }
    }
    h.magic = 0;
    // SAFETY: `c` came from Box::into_raw in fmi2Instantiate and is freed exactly once
    // (the magic is cleared first, so a second free is refused while memory is mapped).
    let boxed = unsafe { Box::from_raw(c as *mut Handle) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::SetupExperiment, |i| {
            i.setup_experiment(
                (toleranceDefined != fmi2False).then_some(tolerance),
                startTime,
                (stopTimeDefined != fmi2False).then_some(stopTime),
            )
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::EnterInitializationMode, |i| {
            i.enter_initialization_mode()
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::ExitInitializationMode, |i| {
            i.exit_initialization_mode()
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe { with(c, Call::Terminate, |i| i.terminate()) }
}

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe { with(c, Call::Reset, |i| i.reset()) }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetReal, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(Call::GetReal, "vr[]", nvr);
            };
            let Some(out) = slice_mut(value, nvr) else {
                return i.null_argument(Call::GetReal, "value[]", nvr);
            };
            i.get_real(vrs, out)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetInteger, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(Call::GetInteger, "vr[]", nvr);
            };
            let Some(out) = slice_mut(value, nvr) else {
                return i.null_argument(Call::GetInteger, "value[]", nvr);
            };
            i.get_integer(vrs, out)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetBoolean, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(Call::GetBoolean, "vr[]", nvr);
            };
            let Some(out) = slice_mut(value, nvr) else {
                return i.null_argument(Call::GetBoolean, "value[]", nvr);
            };
            let mut values = vec![false; nvr];
            let status = i.get_boolean(vrs, &mut values);
            for (o, v) in out.iter_mut().zip(values) {
                *o = if v { fmi2True } else { fmi2False };
            }
            status
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetString, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(Call::GetString, "vr[]", nvr);
            };
            if slice_mut(value, nvr).is_none() {
                return i.null_argument(Call::GetString, "value[]", nvr);
            }
            i.get_string(vrs)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::SetReal, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(Call::SetReal, "vr[]", nvr);
            };
            let Some(values) = slice(value, nvr) else {
                return i.null_argument(Call::SetReal, "value[]", nvr);
            };
            i.set_real(vrs, values)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::SetInteger, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(Call::SetInteger, "vr[]", nvr);
            };
            let Some(values) = slice(value, nvr) else {
                return i.null_argument(Call::SetInteger, "value[]", nvr);
            };
            i.set_integer(vrs, values)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::SetBoolean, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(Call::SetBoolean, "vr[]", nvr);
            };
            let Some(values) = slice(value, nvr) else {
                return i.null_argument(Call::SetBoolean, "value[]", nvr);
            };
            let values: Vec<bool> = values.iter().map(|b| *b != fmi2False).collect();
            i.set_boolean(vrs, &values)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::SetString, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(Call::SetString, "vr[]", nvr);
            };
            if slice(value, nvr).is_none() {
                return i.null_argument(Call::SetString, "value[]", nvr);
            }
            i.set_string(vrs)
        })
    }
}

/// The FMU state behind `s`, if it is one of ours.
///
/// # Safety
/// `s` is NULL or a live pointer from fmi2GetFMUstate / fmi2DeSerializeFMUstate.
unsafe fn state_handle<'a>(s: fmi2FMUstate) -> Option<&'a mut StateHandle> {
    if s.is_null() {
        return None;
    }
    // SAFETY: as in [`handle`]: the first 8 bytes are read as a u64 before trusting `s`.
    let magic = unsafe { ptr::read_unaligned(s as *const u64) };
    if magic != STATE_MAGIC {
        return None;
    }
    // SAFETY: the magic says `s` is a live StateHandle made by this FMU.
    Some(unsafe { &mut *(s as *mut StateHandle) })
}

fn new_state(state: FmuState) -> fmi2FMUstate {
    Box::into_raw(Box::new(StateHandle {
        magic: STATE_MAGIC,
        state,
    })) as *mut c_void
}

/// # Safety
/// `c` from fmi2Instantiate; `FMUstate` points to writable storage for one pointer, which
/// is NULL or holds a state of this instance's FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetFMUstate, |i| {
            if FMUstate.is_null() {
                return i.null_argument(Call::GetFMUstate, "FMUstate", 1);
            }
            let saved = match i.get_fmu_state() {
                Ok(s) => s,
                Err(status) => return status,
            };
            match state_handle(*FMUstate) {
                Some(existing) => existing.state = saved,
                None => *FMUstate = new_state(saved),
            }
            Status::OK
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `FMUstate` from fmi2GetFMUstate / fmi2DeSerializeFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::SetFMUstate, |i| match state_handle(FMUstate) {
            Some(h) => i.set_fmu_state(&h.state),
            None => i.null_argument(
                Call::SetFMUstate,
                "FMUstate (NULL or not a state of this FMU)",
                1,
            ),
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `FMUstate` points to a pointer that is NULL or a live state.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::FreeFMUstate, |i| {
            let status = i.check(Call::FreeFMUstate);
            if status != Status::OK {
                return status;
            }
            // NULL: nothing to free (FMI 2.0 §2.1.8, "the function call is ignored").
            if FMUstate.is_null() || (*FMUstate).is_null() {
                return Status::OK;
            }
            let Some(h) = state_handle(*FMUstate) else {
                return i.reject(
                    Call::FreeFMUstate,
                    "*FMUstate is not a state of this FMU (already freed, or foreign)",
                );
            };
            h.magic = 0;
            // SAFETY: the pointer came from Box::into_raw in new_state; the magic is cleared
            // and the host's pointer set to NULL, so it is freed once.
            drop(Box::from_raw(*FMUstate as *mut StateHandle));
            *FMUstate = ptr::null_mut();
            Status::OK
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `FMUstate` a live state; `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::SerializedFMUstateSize, |i| {
            let status = i.check(Call::SerializedFMUstateSize);
            if status != Status::OK {
                return status;
            }
            let (Some(h), false) = (state_handle(FMUstate), size.is_null()) else {
                return i.null_argument(Call::SerializedFMUstateSize, "FMUstate or size", 1);
            };
            *size = h.state.to_bytes().len();
            Status::OK
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `FMUstate` a live state; `serializedState` holds `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::SerializeFMUstate, |i| {
            let status = i.check(Call::SerializeFMUstate);
            if status != Status::OK {
                return status;
            }
            let Some(h) = state_handle(FMUstate) else {
                return i.null_argument(Call::SerializeFMUstate, "FMUstate", 1);
            };
            let bytes = h.state.to_bytes();
            if size < bytes.len() {
                return i.reject(
                    Call::SerializeFMUstate,
                    &format!("size = {size} bytes, the state needs {}", bytes.len()),
                );
            }
            let Some(out) = slice_mut(serializedState.cast::<u8>(), bytes.len()) else {
                return i.null_argument(Call::SerializeFMUstate, "serializedState[]", size);
            };
            out.copy_from_slice(&bytes);
            Status::OK
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `serializedState` holds `size` bytes; `FMUstate` writable and
/// NULL or a live state.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::DeSerializeFMUstate, |i| {
            if FMUstate.is_null() {
                return i.null_argument(Call::DeSerializeFMUstate, "FMUstate", 1);
            }
            let Some(bytes) = slice(serializedState.cast::<u8>(), size) else {
                return i.null_argument(Call::DeSerializeFMUstate, "serializedState[]", size);
            };
            let state = match i.deserialize_fmu_state(bytes) {
                Ok(s) => s,
                Err(status) => return status,
            };
            match state_handle(*FMUstate) {
                Some(existing) => existing.state = state,
                None => *FMUstate = new_state(state),
            }
            Status::OK
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetDirectionalDerivative, |i| {
            i.unsupported(
                Call::GetDirectionalDerivative,
                "not provided (providesDirectionalDerivative=\"false\")",
            )
        })
    }
}

// ---------------------------------------------------------------- Co-Simulation (9)

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::SetRealInputDerivatives, |i| {
            i.unsupported(
                Call::SetRealInputDerivatives,
                "inputs are held constant over a step (canInterpolateInputs=\"false\")",
            )
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetRealOutputDerivatives, |i| {
            i.unsupported(
                Call::GetRealOutputDerivatives,
                "no output derivatives (maxOutputDerivativeOrder=\"0\")",
            )
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::DoStep, |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::CancelStep, |i| {
            i.unsupported(
                Call::CancelStep,
                "steps are never asynchronous (canRunAsynchronuously=\"false\")",
            )
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetStatus, |i| {
            if value.is_null() {
                return i.null_argument(Call::GetStatus, "value", 1);
            }
            i.status_unavailable(Call::GetStatus, s)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetRealStatus, |i| {
            if value.is_null() {
                return i.null_argument(Call::GetRealStatus, "value", 1);
            }
            if s != fmi2LastSuccessfulTime {
                return i.status_unavailable(Call::GetRealStatus, s);
            }
            match i.last_successful_time() {
                Ok(t) => {
                    *value = t;
                    Status::OK
                }
                Err(status) => status,
            }
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetIntegerStatus, |i| {
            if value.is_null() {
                return i.null_argument(Call::GetIntegerStatus, "value", 1);
            }
            i.status_unavailable(Call::GetIntegerStatus, s)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetBooleanStatus, |i| {
            if value.is_null() {
                return i.null_argument(Call::GetBooleanStatus, "value", 1);
            }
            if s != fmi2Terminated {
                return i.status_unavailable(Call::GetBooleanStatus, s);
            }
            match i.terminated_status() {
                Ok(b) => {
                    *value = if b { fmi2True } else { fmi2False };
                    Status::OK
                }
                Err(status) => status,
            }
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with(c, Call::GetStringStatus, |i| {
            if value.is_null() {
                return i.null_argument(Call::GetStringStatus, "value", 1);
            }
            i.status_unavailable(Call::GetStringStatus, s)
        })
    }
}
