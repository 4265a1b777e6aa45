//! docs/scenarios.md lists exactly the keys the parser accepts: the scenario file's `Deserialize` is traced
//! with serde-reflection (the parser's own description of every key, section and list), and the dotted
//! paths of its leaves are compared with the backquoted keys of the page's tables, both ways.

use std::collections::BTreeSet;

use serde_reflection::{ContainerFormat, Format, Registry, Samples, Tracer, TracerConfig};

use super::file::ScenarioFile;

/// The dotted paths of every leaf key under `format` (`obstacles[].center`, `navigation.kappa`): a struct
/// is a section, descended into; a list of structs is a repeated section (`name[]`); anything else (a
/// number, a string, an array of numbers, a per-mode table read as one value) is a key.
fn leaves(registry: &Registry, format: &Format, path: &str, out: &mut BTreeSet<String>) {
    match format {
        Format::Option(inner) => leaves(registry, inner, path, out),
        Format::Seq(inner) if matches!(**inner, Format::TypeName(_)) => {
            leaves(registry, inner, &format!("{path}[]"), out)
        }
        Format::TypeName(name) => match &registry[name] {
            ContainerFormat::Struct(fields) if !is_value_table(name) => {
                for field in fields {
                    let key = if path.is_empty() {
                        field.name.clone()
                    } else {
                        format!("{path}.{}", field.name)
                    };
                    leaves(registry, &field.value, &key, out);
                }
            }
            _ => {
                out.insert(path.to_owned());
            }
        },
        _ => {
            out.insert(path.to_owned());
        }
    }
}

/// Inline tables that the page documents as one value: the per-mode triple `{ approach, surface,
/// tracking }` (its three keys are named once, in the page's conventions).
fn is_value_table(name: &str) -> bool {
    name == "PerModeFile"
}

/// The keys of the parser, traced.
fn parser_keys() -> BTreeSet<String> {
    let mut tracer = Tracer::new(TracerConfig::default());
    let samples = Samples::new();
    let (format, _) = tracer
        .trace_type::<ScenarioFile>(&samples)
        .expect("the scenario file's Deserialize traces");
    // Unchecked: the enums nested in it (the fault kinds, the signals) are values, leaves of the page, so
    // their variants need not all be traced.
    let registry = tracer.registry_unchecked();
    let mut keys = BTreeSet::new();
    leaves(&registry, &format, "", &mut keys);
    keys
}

/// The keys the page documents: the first cell of each table row, when it is one backquoted key.
fn documented_keys(page: &str) -> BTreeSet<String> {
    page.lines()
        .filter_map(|line| line.strip_prefix("| `"))
        .filter_map(|rest| rest.split_once('`'))
        .map(|(key, _)| key.to_owned())
        .collect()
}

#[test]
fn docs_scenarios_lists_exactly_the_keys_the_parser_knows() {
    let page = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenarios.md"))
        .expect("docs/scenarios.md is readable");
    let documented = documented_keys(&page);
    let parsed = parser_keys();
    assert!(
        parsed.len() > 50,
        "the trace found only {} keys: {parsed:?}",
        parsed.len()
    );
    let missing: Vec<_> = parsed.difference(&documented).collect();
    let unknown: Vec<_> = documented.difference(&parsed).collect();
    assert!(
        missing.is_empty() && unknown.is_empty(),
        "docs/scenarios.md is out of step with the parser (src/scenario/file.rs):\n  \
         accepted but not documented: {missing:?}\n  documented but not accepted: {unknown:?}"
    );
}

#[test]
fn the_page_reader_finds_keys_only_in_first_cells() {
    let page =
        "| key | unit |\n|---|---|\n| `a.b` | m | see `c.d` |\ntext `e.f`\n| `g[].h` | — |\n";
    let keys = documented_keys(page);
    assert_eq!(keys, BTreeSet::from(["a.b".to_owned(), "g[].h".to_owned()]));
}
