//! Reading the text files a user hands in (specs, scenarios, sweeps, profile tables): at most a
//! stated number of bytes, so `/dev/zero`, a FIFO or a wrong file cannot exhaust the memory; a
//! leading UTF-8 byte-order mark (what Windows editors write) skipped; and JSON parsed with
//! duplicate object keys refused, where serde would silently keep the last value.

use std::fmt;
use std::io::Read;
use std::path::Path;

use serde::de::{self, DeserializeOwned, DeserializeSeed, Deserializer, MapAccess, SeqAccess};

/// The UTF-8 byte-order mark.
const BOM: char = '\u{feff}';

/// Whether `c` may not appear in an input file's strings: a control character other than tab
/// and newline (a carriage return would end up bare in a generated doc comment, the others
/// move a terminal's cursor or are invisible), or an invisible text-direction control or mark
/// (U+202A–U+202E, U+2066–U+2069, U+200E, U+200F, U+061C), which makes text read differently
/// from what it is and which rustc refuses in comments.
pub(crate) fn is_forbidden(c: char) -> bool {
    (c.is_control() && c != '\t' && c != '\n')
        || matches!(
            c,
            '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}' | '\u{200E}' | '\u{200F}' | '\u{061C}'
        )
}

/// How a forbidden character is named in a message.
pub(crate) fn describe_forbidden(c: char) -> String {
    let kind = if c.is_control() {
        "control character"
    } else {
        "text-direction control"
    };
    format!("the invisible {kind} U+{:04X}", c as u32)
}

/// `text` without a leading UTF-8 byte-order mark.
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix(BOM).unwrap_or(text)
}

/// The text of the file `path`, read up to `limit` bytes, without a leading byte-order mark.
///
/// `what` names the kind of file in the message (e.g. `"a scenario file"`). A regular file
/// over the limit is refused before reading, with its size; anything else (a pipe,
/// `/dev/zero`) is read no further than the limit. Errors are [`std::io::Error`]s whose
/// message says what to do; not valid UTF-8 is [`std::io::ErrorKind::InvalidData`].
///
/// ```
/// let err = gimbalgen_spec::read_text(std::path::Path::new("/dev/zero"), 1024, "a spec file")
///     .unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "it has more than 1 KiB; a spec file may have at most 1 KiB: is this the right file?"
/// );
/// ```
pub fn read_text(path: &Path, limit: u64, what: &str) -> std::io::Result<String> {
    let too_large = |size: String| {
        std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!(
                "it has {size}; {what} may have at most {}: is this the right file?",
                Bytes(limit)
            ),
        )
    };
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if meta.is_file() && meta.len() > limit {
        return Err(too_large(format!(
            "{} ({} bytes)",
            Bytes(meta.len()),
            meta.len()
        )));
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(format!("more than {}", Bytes(limit))));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "it is not UTF-8 text (invalid byte at offset {}); save it as UTF-8",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    Ok(match text.strip_prefix(BOM) {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// A byte count in the largest binary unit it fills: `16 MiB`, `1.5 KiB`, `12 bytes`.
struct Bytes(u64);

impl fmt::Display for Bytes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let units = [(1u64 << 30, "GiB"), (1 << 20, "MiB"), (1 << 10, "KiB")];
        for (size, unit) in units {
            if self.0 >= size {
                let value = self.0 as f64 / size as f64;
                return if self.0 % size == 0 {
                    write!(f, "{} {unit}", self.0 / size)
                } else {
                    write!(f, "{value:.1} {unit}")
                };
            }
        }
        write!(f, "{} bytes", self.0)
    }
}

/// Parse JSON `text` as a `T`, after skipping a leading byte-order mark and refusing any
/// object with a key twice (the error names the key and the field path and has the line and
/// column of the second occurrence) and any string with a control character other than tab
/// and newline or an invisible text-direction control, such as an escaped `\u0007` or
/// `\u202e` (line and column of the string's end).
///
/// ```
/// use std::collections::BTreeMap;
/// let err = gimbalgen_spec::json_from_str::<BTreeMap<String, BTreeMap<String, f64>>>(
///     "{\"parameters\": {\"LC\": 1,\n \"LC\": 2}}",
/// )
/// .unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "duplicate key `LC` in `parameters`: give each key once at line 2 column 5"
/// );
/// ```
pub fn json_from_str<T: DeserializeOwned>(text: &str) -> Result<T, serde_json::Error> {
    let text = strip_bom(text);
    let mut deserializer = serde_json::Deserializer::from_str(text);
    Unique { path: "" }.deserialize(&mut deserializer)?;
    deserializer.end()?;
    serde_json::from_str(text)
}

/// Walks a JSON value, failing at the first object key seen twice; `path` is where the value
/// is (`""` at the top, `parameters`, `plots[0]`).
struct Unique<'p> {
    path: &'p str,
}

impl<'de> DeserializeSeed<'de> for Unique<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> de::Visitor<'de> for Unique<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<(), E> {
        match v.chars().find(|&c| is_forbidden(c)) {
            None => Ok(()),
            Some(c) => Err(E::custom(format!(
                "{} (written `\\u{:04x}`) in the text of `{}` is not allowed: it is invisible \
                 or moves the cursor and makes the text read differently from what it is; \
                 delete it",
                describe_forbidden(c),
                c as u32,
                if self.path.is_empty() {
                    "the file"
                } else {
                    self.path
                },
            ))),
        }
    }
    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut i = 0;
        loop {
            let path = format!("{}[{i}]", self.path);
            if seq.next_element_seed(Unique { path: &path })?.is_none() {
                return Ok(());
            }
            i += 1;
        }
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let mut seen = std::collections::HashSet::new();
        while let Some(key) = map.next_key::<String>()? {
            let path = if self.path.is_empty() {
                key.clone()
            } else {
                format!("{}.{key}", self.path)
            };
            if seen.contains(&key) {
                let within = if self.path.is_empty() {
                    "at the top level".to_string()
                } else {
                    format!("in `{}`", self.path)
                };
                return Err(de::Error::custom(format!(
                    "duplicate key `{key}` {within}: give each key once"
                )));
            }
            map.next_value_seed(Unique { path: &path })?;
            seen.insert(key);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    #[test]
    fn sizes_read_in_binary_units() {
        assert_eq!(Bytes(16 << 20).to_string(), "16 MiB");
        assert_eq!(Bytes(1536).to_string(), "1.5 KiB");
        assert_eq!(Bytes(12).to_string(), "12 bytes");
    }

    #[test]
    fn a_key_twice_is_an_error_at_every_level() {
        let top = json_from_str::<Value>("{\"a\": 1, \"a\": 2}").unwrap_err();
        assert!(
            top.to_string()
                .starts_with("duplicate key `a` at the top level"),
            "{top}"
        );
        let deep = json_from_str::<Value>("{\"p\": [{\"b\": 1}, {\"b\": 1, \"c\": {}, \"b\": 2}]}")
            .unwrap_err();
        assert!(
            deep.to_string().starts_with("duplicate key `b` in `p[1]`"),
            "{deep}"
        );
        // at the end of the second key
        assert_eq!((deep.line(), deep.column()), (1, 38));
    }

    #[test]
    fn the_same_key_in_sibling_objects_is_fine() {
        let v: Value = json_from_str("[{\"a\": 1}, {\"a\": 2}]").unwrap();
        assert_eq!(v[1]["a"], 2);
    }

    #[test]
    fn a_byte_order_mark_is_skipped_and_trailing_text_refused() {
        let v: Value = json_from_str("\u{feff}{\"a\": 1}").unwrap();
        assert_eq!(v["a"], 1);
        assert!(json_from_str::<Value>("{} x").is_err());
    }

    #[test]
    fn an_escaped_control_in_a_string_is_an_error_naming_the_field() {
        for (escape, code) in [
            ("\\u0007", "U+0007"),
            ("\\r", "U+000D"),
            ("\\u202e", "U+202E"),
        ] {
            let text = format!("{{\"p\": [{{\"doc\": \"a{escape}b\"}}]}}");
            let e = json_from_str::<Value>(&text).unwrap_err().to_string();
            assert!(e.contains(code) && e.contains("`p[0].doc`"), "{e}");
        }
        let fine: Value = json_from_str("{\"doc\": \"a\\tb\\nc θ\"}").unwrap();
        assert_eq!(fine["doc"], "a\tb\nc θ");
    }
}
