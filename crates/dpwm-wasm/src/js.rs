//! Reading JS arguments without trusting them: typed arrays through their real length (the
//! engine's own `%TypedArray%.prototype` getter, not an instance's `length` property), arrays
//! and their items through `Reflect` (whose exceptions come back as errors), sizes checked before
//! anything is copied. No user code runs outside a call that catches what it throws, so a
//! throwing getter or a `Proxy` gives an error, never an exception through Rust frames (which
//! would leave the model borrowed and leak what the call held).

use js_sys::{Array, ArrayBuffer, Float32Array, Function, Object, Reflect, Uint8Array};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// `%TypedArray%.prototype`'s `length` getter and `set`, and `Object.prototype.toString`,
/// looked up once.
struct Intrinsics {
    length: Function,
    set: Function,
    to_string: Function,
}

thread_local! {
    static INTRINSICS: Intrinsics = intrinsics();
}

fn intrinsics() -> Intrinsics {
    let fresh = Uint8Array::new_with_length(0);
    let typed = Object::get_prototype_of(&Object::get_prototype_of(&fresh));
    let length = Reflect::get_own_property_descriptor(&typed, &"length".into());
    let get = |o: &JsValue, k: &str| -> Function {
        Reflect::get(o, &k.into())
            .ok()
            .and_then(|f| f.dyn_into().ok())
            .expect("an ES2015 engine")
    };
    let object = Object::get_prototype_of(&Object::new());
    Intrinsics {
        length: get(&length.expect("an ES2015 engine"), "get"),
        set: get(&typed, "set"),
        to_string: get(&object, "toString"),
    }
}

/// What a value is, for messages: `a Float32Array`, `an Array`, `the number 5`, `null`, ….
pub fn describe(v: &JsValue) -> String {
    if v.is_null() {
        return "null".into();
    }
    if v.is_undefined() {
        return "undefined".into();
    }
    if let Some(n) = v.as_f64() {
        return format!("the number {n}");
    }
    if v.is_string() {
        return "a string".into();
    }
    if let Some(b) = v.as_bool() {
        return format!("the boolean {b}");
    }
    let tag = INTRINSICS
        .with(|i| i.to_string.call0(v))
        .ok()
        .and_then(|t| t.as_string())
        .unwrap_or_else(|| "[object Object]".into());
    let name = tag.trim_start_matches("[object ").trim_end_matches(']');
    let article = match name.starts_with(['A', 'E', 'I', 'O']) {
        true => "an",
        false => "a",
    };
    match name {
        "Object" => "an object (not a genuine typed array or Array)".into(),
        _ => format!("{article} {name}"),
    }
}

/// The number of elements of a genuine typed array, or `None` for anything else (including an
/// object that only claims a typed array's prototype).
fn typed_len(v: &JsValue) -> Option<usize> {
    INTRINSICS.with(|i| i.length.call0(v).ok()?.as_f64().map(|n| n as usize))
}

/// `src`'s `n` elements copied into a new vector, through the engine's own `set`.
fn copy<T: Clone + Default, V: JsCast>(
    src: &JsValue,
    n: usize,
    what: &str,
    view: impl Fn(&[T]) -> V,
) -> Result<Vec<T>, JsError> {
    let out = vec![T::default(); n];
    // The view is used before anything else allocates (an allocation may move wasm memory).
    let dst = view(&out);
    match INTRINSICS.with(|i| i.set.call1(dst.unchecked_ref(), src)) {
        Ok(_) => Ok(out),
        Err(e) => Err(JsError::new(&format!(
            "{what}: copying it threw {} (a detached buffer?)",
            message(&e)
        ))),
    }
}

/// A `Float32Array`'s values, refused beyond `max` of them.
pub fn f32s(v: &JsValue, what: &str, max: usize) -> Result<Option<Vec<f32>>, JsError> {
    match v.dyn_ref::<Float32Array>().and(typed_len(v)) {
        None => Ok(None),
        Some(n) => {
            check_size(what, n, max)?;
            copy(v, n, what, |s| unsafe { Float32Array::view(s) }).map(Some)
        }
    }
}

/// A `Uint8Array`'s (or `Uint8ClampedArray`'s) bytes, refused beyond `max` of them.
pub fn bytes(v: &JsValue, what: &str, max: usize) -> Result<Option<Vec<u8>>, JsError> {
    let is_bytes =
        v.is_instance_of::<Uint8Array>() || v.is_instance_of::<js_sys::Uint8ClampedArray>();
    match is_bytes.then(|| typed_len(v)).flatten() {
        None => Ok(None),
        Some(n) => {
            check_size(what, n, max)?;
            copy(v, n, what, |s| unsafe { Uint8Array::view(s) }).map(Some)
        }
    }
}

/// An `ArrayBuffer`'s bytes, refused beyond `max` of them.
pub fn buffer(v: &JsValue, what: &str, max: usize) -> Result<Option<Vec<u8>>, JsError> {
    match v.dyn_ref::<ArrayBuffer>() {
        None => Ok(None),
        Some(b) => bytes(&Uint8Array::new(b).into(), what, max),
    }
}

/// The items of a JS array, refused beyond `max` of them.
pub fn items(v: &JsValue, what: &str, max: usize) -> Result<Option<Vec<JsValue>>, JsError> {
    if !v.is_instance_of::<Array>() {
        return Ok(None);
    }
    let thrown = |e: JsValue| JsError::new(&format!("{what}: reading it threw {}", message(&e)));
    let n = Reflect::get(v, &"length".into()).map_err(thrown)?;
    let n = n.as_f64().unwrap_or(f64::NAN);
    if !(n >= 0.0 && n.fract() == 0.0) {
        return Err(JsError::new(&format!(
            "{what}: its length {n} is not a count"
        )));
    }
    check_size(what, n as usize, max)?;
    (0..n as u32)
        .map(|i| Reflect::get_u32(v, i).map_err(thrown))
        .collect::<Result<_, _>>()
        .map(Some)
}

fn check_size(what: &str, n: usize, max: usize) -> Result<(), JsError> {
    match n <= max {
        true => Ok(()),
        false => Err(JsError::new(&format!(
            "{what}: {n} elements are more than the {max} one call may take; split the call"
        ))),
    }
}

/// An exception's message, or what it was.
pub fn message(e: &JsValue) -> String {
    match e.dyn_ref::<js_sys::Error>() {
        Some(_) => Reflect::get(e, &"message".into())
            .ok()
            .and_then(|m| m.as_string())
            .map(|m| format!("'{m}'"))
            .unwrap_or_else(|| "an error".into()),
        None => describe(e),
    }
}

/// A JS `Error` with `e`'s message.
pub(crate) fn js_err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}
