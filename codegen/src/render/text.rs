//! Text of the generated files: float and hash literals, doc comments, and the names of output structs.

/// A finite `f64` as a Rust literal that reads back as the same value: the shortest round-trip form
/// (`3.0`, `0.1`, `1e-7`, `-2.5`, `1.5000000000000002`), which is always a valid float literal.
///
/// A negative literal needs parentheses beside a binary operator; [`crate::op::Op::rust`] adds them.
#[must_use]
pub fn literal(x: f64) -> String {
    debug_assert!(
        x.is_finite(),
        "tapes and constant folding produce finite constants only"
    );
    format!("{x:?}")
}

/// Escapes `[` and `]` in Markdown from a tape, so that rustdoc does not read units such as `[rad]` as
/// broken intra-doc links. Inline links `[text](url)`, intra-doc links written with code (``[`puma560_fk`]``),
/// code spans and already escaped brackets stay as they are.
#[must_use]
pub fn escape_brackets(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut in_code = false;
    let mut i = 0;
    while i < chars.len() {
        let ch = chars[i];
        match ch {
            '\\' => {
                out.extend(&chars[i..(i + 2).min(chars.len())]);
                i += 2;
                continue;
            }
            '`' => in_code = !in_code,
            '[' if !in_code => {
                let close = chars[i + 1..]
                    .iter()
                    .position(|&c| c == ']' || c == '[')
                    .map(|p| i + 1 + p);
                match close {
                    Some(close) if chars[close] == ']' => {
                        let is_link =
                            chars.get(i + 1) == Some(&'`') || chars.get(close + 1) == Some(&'(');
                        if is_link {
                            out.extend(&chars[i..=close]);
                        } else {
                            out.push_str("\\[");
                            out.extend(&chars[i + 1..close]);
                            out.push_str("\\]");
                        }
                        i = close + 1;
                    }
                    _ => {
                        out.push_str("\\[");
                        i += 1;
                    }
                }
                continue;
            }
            ']' if !in_code => {
                out.push_str("\\]");
                i += 1;
                continue;
            }
            _ => {}
        }
        out.push(ch);
        i += 1;
    }
    out
}

/// `///` lines of a doc comment (`///` alone for an empty line, no trailing spaces).
pub(crate) fn doc_comment(text: &str) -> Vec<String> {
    text.lines()
        .map(|line| {
            let line = line.trim_end();
            if line.is_empty() {
                "///".to_owned()
            } else {
                format!("/// {line}")
            }
        })
        .collect()
}

/// `Puma560DynamicsSetOutput` for `puma560_dynamics_set`.
#[must_use]
pub fn output_struct_name(function: &str) -> String {
    let mut name: String = function
        .split('_')
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            chars
                .next()
                .map(|c| c.to_ascii_uppercase())
                .into_iter()
                .chain(chars)
                .collect::<String>()
        })
        .collect();
    name.push_str("Output");
    name
}

/// A 64-bit hash as a hex literal in groups of four digits: `0xcbf2_9ce4_8422_2325`.
pub(crate) fn hex_literal(x: u64) -> String {
    let digits = format!("{x:016x}");
    let groups: Vec<&str> = (0..4).map(|i| &digits[4 * i..4 * i + 4]).collect();
    format!("0x{}", groups.join("_"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_are_valid_rust_floats() {
        assert_eq!(literal(3.0), "3.0");
        assert_eq!(literal(-0.0), "-0.0");
        assert_eq!(literal(1e-7), "1e-7");
        assert_eq!(literal(1e21), "1e21");
        assert_eq!(literal(0.1), "0.1");
        for x in [
            1.5000000000000002,
            6.02214076e23,
            -1e-300,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
        ] {
            assert_eq!(literal(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
            assert!(literal(x).contains(['.', 'e']), "{}", literal(x));
        }
    }

    #[test]
    fn brackets_are_escaped_but_links_kept() {
        assert_eq!(
            escape_brackets("joint angles [rad], [6]"),
            "joint angles \\[rad\\], \\[6\\]"
        );
        assert_eq!(
            escape_brackets("see [`puma560_fk`] and [paper](https://x.org)"),
            "see [`puma560_fk`] and [paper](https://x.org)"
        );
        assert_eq!(
            escape_brackets("code `a[i]` and \\[m\\]"),
            "code `a[i]` and \\[m\\]"
        );
        assert_eq!(escape_brackets("open [ only ]"), "open \\[ only \\]");
        assert_eq!(escape_brackets("lone ] and [x"), "lone \\] and \\[x");
    }

    #[test]
    fn struct_names_are_upper_camel_case() {
        assert_eq!(
            output_struct_name("puma560_dynamics_set"),
            "Puma560DynamicsSetOutput"
        );
        assert_eq!(output_struct_name("toy_mixed"), "ToyMixedOutput");
    }

    #[test]
    fn hashes_are_grouped_hex() {
        assert_eq!(hex_literal(0xcbf2_9ce4_8422_2325), "0xcbf2_9ce4_8422_2325");
        assert_eq!(hex_literal(0xff), "0x0000_0000_0000_00ff");
    }
}
