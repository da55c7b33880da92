//! Codes that cross the wasm boundary.

/// `"a, b or c"`.
pub(crate) fn one_of<const N: usize>(items: [String; N]) -> String {
    match items.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}
