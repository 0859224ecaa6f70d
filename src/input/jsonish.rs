//! What the JSON-based readers share: telling which app wrote a JSON file from its top-level
//! keys (our recordings, Rnote, tldraw, Excalidraw, perfect-freehand point arrays), parsing
//! with errors placed at a line and column, and reading fields with errors placed at the
//! shape, element or point they belong to.

use serde::de::{DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::Value;

use super::InputFormat;
use crate::error::{BristleError, Result};

/// What the top level of a JSON document showed: its keys (in file order), the string value
/// of a top-level `type`, whether every top-level value is an array, or that the top level
/// itself is an array. Filled as far as the text allows, so a truncated file still tells.
#[derive(Debug, Default)]
struct TopLevel {
    is_array: bool,
    is_object: bool,
    keys: Vec<String>,
    type_value: Option<String>,
    all_values_arrays: bool,
}

struct TopSeed<'a>(&'a mut TopLevel);

impl<'de> DeserializeSeed<'de> for TopSeed<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> std::result::Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for TopSeed<'_> {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON object or array")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<(), A::Error> {
        self.0.is_array = true;
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(())
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<(), A::Error> {
        self.0.is_object = true;
        self.0.all_values_arrays = true;
        while let Some(key) = map.next_key::<String>()? {
            self.0.keys.push(key.clone());
            if key == "type" {
                let v: Value = map.next_value()?;
                self.0.type_value = v.as_str().map(str::to_string);
                self.0.all_values_arrays = false;
            } else {
                let is_array = map.next_value_seed(IsArray)?;
                self.0.all_values_arrays &= is_array;
            }
        }
        Ok(())
    }
}

/// Skips a value, answering whether it was an array.
struct IsArray;

impl<'de> DeserializeSeed<'de> for IsArray {
    type Value = bool;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> std::result::Result<bool, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for IsArray {
    type Value = bool;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<bool, A::Error> {
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(true)
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<bool, A::Error> {
        while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
        Ok(false)
    }
    fn visit_bool<E>(self, _: bool) -> std::result::Result<bool, E> {
        Ok(false)
    }
    fn visit_i64<E>(self, _: i64) -> std::result::Result<bool, E> {
        Ok(false)
    }
    fn visit_u64<E>(self, _: u64) -> std::result::Result<bool, E> {
        Ok(false)
    }
    fn visit_f64<E>(self, _: f64) -> std::result::Result<bool, E> {
        Ok(false)
    }
    fn visit_str<E>(self, _: &str) -> std::result::Result<bool, E> {
        Ok(false)
    }
    fn visit_unit<E>(self) -> std::result::Result<bool, E> {
        Ok(false)
    }
}

/// Which reader a JSON document belongs to, judged from its top level; `None` when the keys
/// do not tell (the caller then goes by the extension, and reads our JSON otherwise).
pub(crate) fn kind(content: &[u8]) -> Option<InputFormat> {
    let mut top = TopLevel::default();
    let mut de = serde_json::Deserializer::from_slice(content);
    // An error only stops the scan: what was seen before it still counts.
    let _ = TopSeed(&mut top).deserialize(&mut de);
    let has = |k: &str| top.keys.iter().any(|key| key == k);
    if top.is_array {
        return Some(InputFormat::Freehand);
    }
    if !top.is_object {
        return None;
    }
    if has("strokes") {
        return Some(InputFormat::Json);
    }
    match top.type_value.as_deref() {
        Some(t) if t.starts_with("excalidraw") => return Some(InputFormat::Excalidraw),
        _ => {}
    }
    let tldraw_v1_or_editor = has("document") && (has("session") || has("fileHandle"));
    if has("tldrawFileFormatVersion")
        || (has("schema") && (has("records") || has("store")))
        || tldraw_v1_or_editor
    {
        return Some(InputFormat::Tldraw);
    }
    if has("version") && has("data") {
        return Some(InputFormat::Rnote);
    }
    if has("elements") || has("libraryItems") || has("library") {
        return Some(InputFormat::Excalidraw);
    }
    if !top.keys.is_empty() && top.all_values_arrays {
        return Some(InputFormat::Freehand);
    }
    None
}

/// Parses JSON text into a value; syntax errors (and nesting deeper than serde_json's limit of
/// 128) are placed at their line and column.
pub(crate) fn parse(bytes: &[u8], what: &str) -> Result<Value> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    serde_json::from_slice(bytes).map_err(|e| syntax_error(&e, what))
}

/// A serde_json error as "line L, column C: invalid WHAT JSON: message".
pub(crate) fn syntax_error(e: &serde_json::Error, what: &str) -> BristleError {
    let message = e.to_string();
    let message = message.rsplit_once(" at line ").map_or(message.as_str(), |(m, _)| m);
    BristleError::input(format!("invalid {what} JSON: {message}")).at(format!(
        "line {}, column {}",
        e.line(),
        e.column()
    ))
}

/// The JSON type of a value, for messages.
pub(crate) fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn wrong(key: &str, want: &str, v: &Value, place: &str) -> BristleError {
    BristleError::input(format!("`{key}` is {}, not {want}", type_name(v))).at(place.to_string())
}

fn missing(key: &str, place: &str) -> BristleError {
    BristleError::input(format!("`{key}` is missing")).at(place.to_string())
}

/// A required number field.
pub(crate) fn num(obj: &Value, key: &str, place: &str) -> Result<f64> {
    match obj.get(key) {
        None | Some(Value::Null) => Err(missing(key, place)),
        Some(v) => v.as_f64().ok_or_else(|| wrong(key, "a number", v, place)),
    }
}

/// An optional number field (absent or null gives `default`).
pub(crate) fn num_or(obj: &Value, key: &str, default: f64, place: &str) -> Result<f64> {
    match obj.get(key) {
        None | Some(Value::Null) => Ok(default),
        Some(v) => v.as_f64().ok_or_else(|| wrong(key, "a number", v, place)),
    }
}

/// An optional boolean field.
pub(crate) fn bool_or(obj: &Value, key: &str, default: bool, place: &str) -> Result<bool> {
    match obj.get(key) {
        None | Some(Value::Null) => Ok(default),
        Some(v) => v.as_bool().ok_or_else(|| wrong(key, "a boolean", v, place)),
    }
}

/// A required array field.
pub(crate) fn array<'a>(obj: &'a Value, key: &str, place: &str) -> Result<&'a Vec<Value>> {
    match obj.get(key) {
        None | Some(Value::Null) => Err(missing(key, place)),
        Some(v) => v.as_array().ok_or_else(|| wrong(key, "an array", v, place)),
    }
}

/// An optional string field.
pub(crate) fn str_of<'a>(obj: &'a Value, key: &str) -> Option<&'a str> {
    obj.get(key).and_then(Value::as_str)
}

/// A required object field.
pub(crate) fn object<'a>(obj: &'a Value, key: &str, place: &str) -> Result<&'a Value> {
    match obj.get(key) {
        None | Some(Value::Null) => Err(missing(key, place)),
        Some(v) if v.is_object() => Ok(v),
        Some(v) => Err(wrong(key, "an object", v, place)),
    }
}

/// A JSON object's entries in file order (serde_json's own map sorts its keys).
pub(crate) struct OrderedObject(pub Vec<(String, Value)>);

impl<'de> serde::Deserialize<'de> for OrderedObject {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = OrderedObject;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut map: A,
            ) -> std::result::Result<OrderedObject, A::Error> {
                let mut out = Vec::new();
                while let Some(entry) = map.next_entry::<String, Value>()? {
                    out.push(entry);
                }
                Ok(OrderedObject(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// "3 draw shapes" / "1 draw shape": a count with its noun, plural when needed.
pub(crate) fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else if let Some(stem) = noun.strip_suffix('y').filter(|_| !noun.ends_with("ey")) {
        format!("{n} {stem}ies")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_from_top_level_keys() {
        assert_eq!(kind(br#"{"version": 1, "strokes": []}"#), Some(InputFormat::Json));
        assert_eq!(
            kind(br#"{"type": "excalidraw", "elements": []}"#),
            Some(InputFormat::Excalidraw)
        );
        assert_eq!(
            kind(br#"{"type": "excalidrawlib", "library": []}"#),
            Some(InputFormat::Excalidraw)
        );
        assert_eq!(kind(br#"{"tldrawFileFormatVersion": 1, "rec"#), Some(InputFormat::Tldraw));
        assert_eq!(kind(br#"{"store": {}, "schema": {}}"#), Some(InputFormat::Tldraw));
        assert_eq!(kind(br#"{"document": {}, "session": {}}"#), Some(InputFormat::Tldraw));
        assert_eq!(
            kind(br#"{"name": "", "fileHandle": null, "document": {}}"#),
            Some(InputFormat::Tldraw)
        );
        assert_eq!(kind(br#"{"version": "0.9.4", "data": {}}"#), Some(InputFormat::Rnote));
        assert_eq!(kind(b"[[1, 2], [3, 4]]"), Some(InputFormat::Freehand));
        assert_eq!(kind(br#"{"a": [[1, 2]], "b": []}"#), Some(InputFormat::Freehand));
        assert_eq!(kind(br#"{"a": [[1, 2]], "b": 3}"#), None);
        assert_eq!(kind(b"{}"), None);
        assert_eq!(kind(b"{\"vers"), None);
    }

    #[test]
    fn counts() {
        assert_eq!(count(1, "draw shape"), "1 draw shape");
        assert_eq!(count(2, "entry"), "2 entries");
        assert_eq!(count(0, "element"), "0 elements");
    }
}
