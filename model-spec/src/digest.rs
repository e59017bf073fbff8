//! [`digest`]: a fingerprint of a spec file's text, which a generated module records
//! (`SPEC_DIGEST`) so a tool can tell whether a compiled model still matches its spec.

/// The 64-bit FNV-1a hash of `text`, as `fnv1a64:` and 16 hex digits.
///
/// Any change of the text changes it (whitespace too): it answers "is this the file the model
/// was generated from?", not "are these the same equations?". It is not a cryptographic hash.
/// A leading byte-order mark is not part of it ([`crate::load`] skips it too).
///
/// ```
/// let a = gimbalgen_spec::digest(r#"{"name": "pendulum"}"#);
/// assert_eq!(a.len(), "fnv1a64:".len() + 16);
/// assert_ne!(a, gimbalgen_spec::digest(r#"{"name": "pendulum2"}"#));
/// // FNV-1a's published test vector: the empty text hashes to the offset basis
/// assert_eq!(gimbalgen_spec::digest(""), "fnv1a64:cbf29ce484222325");
/// ```
pub fn digest(text: &str) -> String {
    const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let hash = crate::strip_bom(text)
        .bytes()
        .fold(OFFSET_BASIS, |h, b| (h ^ u64::from(b)).wrapping_mul(PRIME));
    format!("fnv1a64:{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::digest;

    #[test]
    fn matches_the_published_fnv1a_vectors() {
        // From the FNV reference test suite (draft-eastlake-fnv): "a" and "foobar".
        assert_eq!(digest("a"), "fnv1a64:af63dc4c8601ec8c");
        assert_eq!(digest("foobar"), "fnv1a64:85944171f73967e8");
    }

    #[test]
    fn a_byte_order_mark_does_not_change_it() {
        assert_eq!(digest("\u{feff}foobar"), digest("foobar"));
        assert_ne!(digest("foobar\u{feff}"), digest("foobar"));
    }
}
