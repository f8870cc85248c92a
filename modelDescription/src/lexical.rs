//! FMI's lexical forms of attribute values (`xs:double`, `xs:list`) as serde
//! helpers the types use, in both versions.

use std::fmt;

use serde::Serializer;

/// Formats an `f64` as an `xs:double` that parses back to exactly the same value.
///
/// Uses Rust's shortest round-trip representation: positional (`6.38`, `0.0001355525`)
/// for magnitudes in `[1e-5, 1e15)` and zero, scientific (`1e-300`, `6.02e23`)
/// otherwise; non-finite values become `NaN`, `INF` and `-INF`.
pub fn format_f64(value: f64) -> String {
    if value.is_nan() {
        "NaN".to_owned()
    } else if value.is_infinite() {
        if value > 0.0 { "INF" } else { "-INF" }.to_owned()
    } else if value == 0.0 || (1e-5..1e15).contains(&value.abs()) {
        value.to_string()
    } else {
        format!("{value:e}")
    }
}

/// Serializes an optional `f64` attribute with [`format_f64`].
pub(crate) fn opt_f64<S: Serializer>(value: &Option<f64>, serializer: S) -> Result<S::Ok, S::Error> {
    match value {
        Some(v) => serializer.serialize_str(&format_f64(*v)),
        None => serializer.serialize_none(),
    }
}

/// Serializes an optional list attribute as space-separated items (`xs:list`);
/// `Some(vec![])` becomes the empty string.
pub(crate) fn opt_list<T: fmt::Display, S: Serializer>(
    value: &Option<Vec<T>>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    match value {
        Some(items) => {
            let items: Vec<String> = items.iter().map(T::to_string).collect();
            serializer.serialize_str(&items.join(" "))
        }
        None => serializer.serialize_none(),
    }
}

/// `skip_serializing_if` predicate for exponents that default to zero.
pub(crate) fn is_zero(value: &i32) -> bool {
    *value == 0
}

#[cfg(test)]
mod tests {
    use super::format_f64;

    #[test]
    fn doubles_are_shortest_and_exact() {
        for (value, text) in [
            (1.355525e-4, "0.0001355525"),
            (0.1 + 0.2, "0.30000000000000004"),
            (1e-300, "1e-300"),
            (6.02e23, "6.02e23"),
            (6.38, "6.38"),
            (1.0, "1"),
            (-2.5e-7, "-2.5e-7"),
            (0.0, "0"),
            (-0.0, "-0"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (5e-324, "5e-324"),
            (57.29577951308232, "57.29577951308232"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "INF"),
            (f64::NEG_INFINITY, "-INF"),
        ] {
            assert_eq!(format_f64(value), text);
            if value.is_finite() {
                assert_eq!(text.parse::<f64>().unwrap().to_bits(), value.to_bits(), "{text}");
            }
        }
    }
}
