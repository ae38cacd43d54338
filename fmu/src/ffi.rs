//! The C boundary of the 34 FMI 2.0 Co-Simulation functions (25 common + 9 CS), generic
//! over the model: one `unsafe fn` per function here, and [`export_fmi2!`](crate::export_fmi2)
//! to define the `#[no_mangle] extern "C"` symbols for one model type in a shared library.
//! Each checks its pointers, converts C values and forwards to [`Instance`]; each runs
//! inside `catch_unwind`, so a panic becomes `fmi2Fatal` with a logged message, never an
//! abort. Nothing here allocates on the per-step path (fmi2SetReal/DoStep/GetReal) unless the
//! host switched `logCalls` on (each logged call then becomes a C string).
//!
//! `fmi2Component` is a `Box<Handle>`; `fmi2FMUstate` a `Box<StateHandle>`. Both start with
//! a magic number that is checked (best effort against foreign pointers) and cleared on
//! free. There is no global state: everything lives in the handles.
#![allow(non_snake_case)]

use crate::fmi2::*;
use crate::instance::{FmuState, Instance, LogSink};
use crate::model::FmuModel;
use crate::state_machine::Call;
use crate::uri::file_uri_to_path;
use std::any::Any;
use std::ffi::{c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

const INSTANCE_MAGIC: u64 = 0x5245_4745_4e42_4c44; // "REGENBLD"
const STATE_MAGIC: u64 = 0x5245_4745_4e53_5441; // "REGENSTA"

/// `repr(C)` so that `magic` is the first 8 bytes, readable before the pointer is trusted.
#[repr(C)]
struct Handle<M: FmuModel> {
    magic: u64,
    instance: Instance<M>,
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

/// The instance behind `c`, if it is one of ours. The magic check is a best-effort guard
/// against handles of the wrong kind (an FMU state, a host buffer): it cannot make a freed
/// or unmapped pointer safe, which the FMI contract excludes.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate`] (fmi2Instantiate) and not yet freed.
unsafe fn handle<'a, M: FmuModel>(c: fmi2Component) -> Option<&'a mut Handle<M>> {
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
    Some(unsafe { &mut *(c as *mut Handle<M>) })
}

/// Runs `f` on the instance, catching panics.
///
/// # Safety
/// As for [`handle`].
unsafe fn with<M: FmuModel>(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: forwarded contract.
    let Some(h) = (unsafe { handle::<M>(c) }) else {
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

pub fn get_types_platform() -> *const fmi2Char {
    TYPES_PLATFORM.as_ptr().cast()
}

pub fn get_version() -> *const fmi2Char {
    VERSION.as_ptr().cast()
}

/// # Safety
/// FMI 2.0 calling contract: `c` from fmi2Instantiate; `categories` holds `n` C strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: FMI calling contract (see the function's Safety section).
    unsafe {
        with::<M>(c, Call::SetDebugLogging, |i| {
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
pub unsafe fn instantiate<M: FmuModel>(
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
        match Instance::<M>::new(
            &name,
            &guid,
            resources.as_deref(),
            loggingOn != fmi2False,
            sink(functions, &name),
        ) {
            Ok(instance) => Box::into_raw(Box::new(Handle::<M> {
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
pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    // SAFETY: FMI calling contract.
    let Some(h) = (unsafe { handle::<M>(c) }) else {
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
    // (the magic is cleared first. That makes a stale handle likely to be refused, but only
    // best effort: reading freed or foreign memory is undefined behaviour, outside the contract).
    let boxed = unsafe { Box::from_raw(c as *mut Handle<M>) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

/// # Safety
/// `c` from fmi2Instantiate.
pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::SetupExperiment, |i| {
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
pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::EnterInitializationMode, |i| {
            i.enter_initialization_mode()
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::ExitInitializationMode, |i| {
            i.exit_initialization_mode()
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
pub unsafe fn terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe { with::<M>(c, Call::Terminate, |i| i.terminate()) }
}

/// # Safety
/// `c` from fmi2Instantiate.
pub unsafe fn reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe { with::<M>(c, Call::Reset, |i| i.reset()) }
}

/// An fmi2Get* call: checks both arrays (NULL with `nvr > 0` is an error naming the
/// argument), then hands them to `f`.
///
/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
unsafe fn values_out<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    f: impl FnOnce(&mut Instance<M>, &[fmi2ValueReference], &mut [T]) -> Status,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, call, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(call, "vr[]", nvr);
            };
            let Some(out) = slice_mut(value, nvr) else {
                return i.null_argument(call, "value[]", nvr);
            };
            f(i, vrs, out)
        })
    }
}

/// An fmi2Set* call: as [`values_out`] for input arrays.
///
/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
unsafe fn values_in<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    f: impl FnOnce(&mut Instance<M>, &[fmi2ValueReference], &[T]) -> Status,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, call, |i| {
            let Some(vrs) = slice(vr, nvr) else {
                return i.null_argument(call, "vr[]", nvr);
            };
            let Some(values) = slice(value, nvr) else {
                return i.null_argument(call, "value[]", nvr);
            };
            f(i, vrs, values)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        values_out::<M, _>(c, Call::GetReal, vr, nvr, value, |i, vrs, out| {
            i.get_real(vrs, out)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
pub unsafe fn get_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        values_out::<M, _>(c, Call::GetInteger, vr, nvr, value, |i, vrs, out| {
            i.get_integer(vrs, out)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        values_out::<M, _>(c, Call::GetBoolean, vr, nvr, value, |i, vrs, out| {
            i.get_boolean(vrs, out)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        values_out::<M, _>(c, Call::GetString, vr, nvr, value, |i, vrs, _| {
            i.get_string(vrs)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        values_in::<M, _>(c, Call::SetReal, vr, nvr, value, |i, vrs, values| {
            i.set_real(vrs, values)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        values_in::<M, _>(c, Call::SetInteger, vr, nvr, value, |i, vrs, values| {
            i.set_integer(vrs, values)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        values_in::<M, _>(c, Call::SetBoolean, vr, nvr, value, |i, vrs, values| {
            i.set_boolean(vrs, values)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        values_in::<M, _>(c, Call::SetString, vr, nvr, value, |i, vrs, _| {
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
pub unsafe fn get_fmu_state<M: FmuModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::GetFMUstate, |i| {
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
pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::SetFMUstate, |i| match state_handle(FMUstate) {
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
pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::FreeFMUstate, |i| {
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
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::SerializedFMUstateSize, |i| {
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
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::SerializeFMUstate, |i| {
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
pub unsafe fn de_serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::DeSerializeFMUstate, |i| {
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
pub unsafe fn get_directional_derivative<M: FmuModel>(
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
        with::<M>(c, Call::GetDirectionalDerivative, |i| {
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
pub unsafe fn set_real_input_derivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::SetRealInputDerivatives, |i| {
            i.unsupported(
                Call::SetRealInputDerivatives,
                "inputs are held constant over a step (canInterpolateInputs=\"false\")",
            )
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
pub unsafe fn get_real_output_derivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::GetRealOutputDerivatives, |i| {
            i.unsupported(
                Call::GetRealOutputDerivatives,
                "no output derivatives (maxOutputDerivativeOrder=\"0\")",
            )
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::DoStep, |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate.
pub unsafe fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::CancelStep, |i| {
            i.unsupported(
                Call::CancelStep,
                "steps are never asynchronous (canRunAsynchronuously=\"false\")",
            )
        })
    }
}

/// A status query this FMU has no value for (no asynchronous steps): checks the handle
/// and the output pointer, then reports the kind as unavailable.
///
/// # Safety
/// `c` from fmi2Instantiate; `value` writable or NULL.
unsafe fn unavailable_status<M: FmuModel, T>(
    c: fmi2Component,
    call: Call,
    s: fmi2StatusKind,
    value: *mut T,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, call, |i| {
            if value.is_null() {
                return i.null_argument(call, "value", 1);
            }
            i.status_unavailable(call, s)
        })
    }
}

/// # Safety
/// `c` from fmi2Instantiate; `value` writable.
pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { unavailable_status::<M, _>(c, Call::GetStatus, s, value) }
}

/// # Safety
/// `c` from fmi2Instantiate; `value` writable.
pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::GetRealStatus, |i| {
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
pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { unavailable_status::<M, _>(c, Call::GetIntegerStatus, s, value) }
}

/// # Safety
/// `c` from fmi2Instantiate; `value` writable.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI calling contract.
    unsafe {
        with::<M>(c, Call::GetBooleanStatus, |i| {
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
pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { unavailable_status::<M, _>(c, Call::GetStringStatus, s, value) }
}

/// Defines the 34 `#[no_mangle] extern "C"` FMI 2.0 Co-Simulation functions for the model
/// type `$model` (an [`FmuModel`]), each forwarding to the generic function of this module
/// of the same name. Invoke it once per shared library: `fmu/src/exports.rs` for RegenBlend,
/// `fmu/floor` for the benchmark's floor FMU.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[allow(unused_imports)]
        use $crate::fmi2::*;

        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const fmi2Char {
            $crate::ffi::get_types_platform()
        }

        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> *const fmi2Char {
            $crate::ffi::get_version()
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: fmi2Component,
            loggingOn: fmi2Boolean,
            nCategories: usize,
            categories: *const fmi2String,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe {
                $crate::ffi::set_debug_logging::<$model>(c, loggingOn, nCategories, categories)
            }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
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
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe {
                $crate::ffi::instantiate::<$model>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    fmuResourceLocation,
                    functions,
                    _visible,
                    loggingOn,
                )
            }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::free_instance::<$model>(c) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: fmi2Component,
            toleranceDefined: fmi2Boolean,
            tolerance: fmi2Real,
            startTime: fmi2Real,
            stopTimeDefined: fmi2Boolean,
            stopTime: fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe {
                $crate::ffi::setup_experiment::<$model>(
                    c,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::enter_initialization_mode::<$model>(c) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::exit_initialization_mode::<$model>(c) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::terminate::<$model>(c) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::reset::<$model>(c) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_real::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2Integer,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_integer::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2Boolean,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_boolean::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2String,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_string::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::set_real::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2Integer,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::set_integer::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2Boolean,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::set_boolean::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2String,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::set_string::<$model>(c, vr, nvr, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: fmi2Component,
            FMUstate: *mut fmi2FMUstate,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_fmu_state::<$model>(c, FMUstate) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: fmi2Component,
            FMUstate: fmi2FMUstate,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::set_fmu_state::<$model>(c, FMUstate) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: fmi2Component,
            FMUstate: *mut fmi2FMUstate,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::free_fmu_state::<$model>(c, FMUstate) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: fmi2Component,
            FMUstate: fmi2FMUstate,
            size: *mut usize,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::serialized_fmu_state_size::<$model>(c, FMUstate, size) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: fmi2Component,
            FMUstate: fmi2FMUstate,
            serializedState: *mut fmi2Byte,
            size: usize,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe {
                $crate::ffi::serialize_fmu_state::<$model>(c, FMUstate, serializedState, size)
            }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: fmi2Component,
            serializedState: *const fmi2Byte,
            size: usize,
            FMUstate: *mut fmi2FMUstate,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe {
                $crate::ffi::de_serialize_fmu_state::<$model>(c, serializedState, size, FMUstate)
            }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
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
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe {
                $crate::ffi::get_directional_derivative::<$model>(
                    c,
                    _vUnknown_ref,
                    _nUnknown,
                    _vKnown_ref,
                    _nKnown,
                    _dvKnown,
                    _dvUnknown,
                )
            }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: fmi2Component,
            _vr: *const fmi2ValueReference,
            _nvr: usize,
            _order: *const fmi2Integer,
            _value: *const fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe {
                $crate::ffi::set_real_input_derivatives::<$model>(c, _vr, _nvr, _order, _value)
            }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: fmi2Component,
            _vr: *const fmi2ValueReference,
            _nvr: usize,
            _order: *const fmi2Integer,
            _value: *mut fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe {
                $crate::ffi::get_real_output_derivatives::<$model>(c, _vr, _nvr, _order, _value)
            }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DoStep(
            c: fmi2Component,
            currentCommunicationPoint: fmi2Real,
            communicationStepSize: fmi2Real,
            _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe {
                $crate::ffi::do_step::<$model>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    _noSetFMUStatePriorToCurrentPoint,
                )
            }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::cancel_step::<$model>(c) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Status,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_status::<$model>(c, s, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_real_status::<$model>(c, s, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Integer,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_integer_status::<$model>(c, s, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Boolean,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_boolean_status::<$model>(c, s, value) }
        }

        /// # Safety
        /// The FMI 2.0 calling contract, as for the generic function it forwards to.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2String,
        ) -> fmi2Status {
            // SAFETY: the caller keeps the FMI 2.0 calling contract, which is the generic
            // function's contract.
            unsafe { $crate::ffi::get_string_status::<$model>(c, s, value) }
        }
    };
}
