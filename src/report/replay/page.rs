//! The page's HTML: `page.html` filled with `page.css`, the import map of three.js, the data and `page.js`.
//!
//! three.js (`vendor/three/`) is two ES modules, `three.module.min.js` importing `./three.core.min.js`,
//! and the orbit camera's `OrbitControls.js` importing `three`. Each becomes a `data:` URL of the page's
//! import map, so the page loads nothing from the network or from another file (a `file://` page may not
//! load modules from its folder anyway). A `data:` module cannot import a relative URL, so the one
//! import of the core is renamed to the bare `three/core` in the copy embedded, the only change made
//! to the vendored files.

use base64::Engine;
use base64::engine::general_purpose::STANDARD;

use super::ReplayError;
use super::data::json;
use super::scene::ReplayScene;
use crate::simulation::log::LogRecord;

const TEMPLATE: &str = include_str!("page.html");
const STYLE: &str = include_str!("page.css");
const SCRIPT: &str = include_str!("page.js");

const THREE_CORE: &str = include_str!("../../../vendor/three/three.core.min.js");
const THREE_MODULE: &str = include_str!("../../../vendor/three/three.module.min.js");
const ORBIT_CONTROLS: &str = include_str!("../../../vendor/three/OrbitControls.js");

/// How `three.module.min.js` names the core, and the bare specifier the import map gives it.
const CORE_IMPORT: &str = "\"./three.core.min.js\"";
const CORE_SPECIFIER: &str = "three/core";

/// The placeholders of `page.html`, in the order they appear (each once).
const SLOTS: [&str; 5] = [
    "{{title}}",
    "{{style}}",
    "{{importmap}}",
    "{{data}}",
    "{{script}}",
];

/// The replay page of `records` of a run of `scene`: one HTML document with everything inside it.
pub fn page(records: &[LogRecord], scene: &ReplayScene) -> Result<String, ReplayError> {
    let data = json(records, scene)?;
    let title = match &scene.start {
        Some(start) => format!("surfnav replay: {} (sweep start {start})", scene.scenario),
        None => format!("surfnav replay: {}", scene.scenario),
    };
    // In a <script> element only `</script` (or `<!--`) could end it early; `<` appears in JSON only
    // inside strings, where `\u003c` is the same character.
    let data = data.replace('<', "\\u003c");
    Ok(fill(
        TEMPLATE,
        &[&escape(&title), STYLE, &import_map(), &data, SCRIPT],
    ))
}

/// The import map: `three`, `three/core` and the orbit controls as `data:` modules.
fn import_map() -> String {
    let module = THREE_MODULE.replace(CORE_IMPORT, &format!("\"{CORE_SPECIFIER}\""));
    let url = |text: &str| format!("data:text/javascript;base64,{}", STANDARD.encode(text));
    let map = serde_json::json!({
        "imports": {
            "three": url(&module),
            CORE_SPECIFIER: url(THREE_CORE),
            "three/addons/controls/OrbitControls.js": url(ORBIT_CONTROLS),
        }
    });
    map.to_string()
}

/// `template` with each of [`SLOTS`] replaced by `values`, in one pass: a value that contains a
/// placeholder's text is not filled again.
fn fill(template: &str, values: &[&str; SLOTS.len()]) -> String {
    let extra: usize = values.iter().map(|v| v.len()).sum();
    let mut out = String::with_capacity(template.len() + extra);
    let mut rest = template;
    for (slot, value) in SLOTS.iter().zip(values) {
        // The template is this module's own file; `slots_appear_once_in_order` checks it.
        let (before, after) = rest.split_once(slot).unwrap_or((rest, ""));
        out.push_str(before);
        out.push_str(value);
        rest = after;
    }
    out.push_str(rest);
    out
}

/// Text for HTML element content.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The three.js version embedded (the core's `REVISION`), for `vendor/three/README.md`'s check.
#[cfg(test)]
fn revision() -> Option<&'static str> {
    let at = THREE_CORE.find("const t=\"")? + "const t=\"".len();
    THREE_CORE[at..].split('"').next()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_appear_once_in_order() {
        let mut at = 0;
        for slot in SLOTS {
            assert_eq!(TEMPLATE.matches(slot).count(), 1, "{slot}");
            let found = TEMPLATE.find(slot).unwrap();
            assert!(found >= at, "{slot} out of order");
            at = found;
        }
    }

    #[test]
    fn a_value_is_not_filled_twice() {
        let filled = fill(
            "a {{title}} b {{style}} c {{importmap}} d {{data}} e {{script}} f",
            &["{{style}}", "S", "I", "{{script}}", "X"],
        );
        assert_eq!(filled, "a {{style}} b S c I d {{script}} e X f");
    }

    #[test]
    fn the_module_imports_the_core_by_the_name_the_map_gives_it() {
        // Two statements import from the core (its names and its re-exports); no other import is relative.
        assert_eq!(THREE_MODULE.matches(CORE_IMPORT).count(), 2);
        let module = THREE_MODULE.replace(CORE_IMPORT, "\"three/core\"");
        assert!(!module.contains("from\"./") && !module.contains("from \"./"));
        assert!(!THREE_CORE.contains("from\"") && !THREE_CORE.contains("import("));
        assert!(ORBIT_CONTROLS.contains("from 'three';"));
    }

    #[test]
    fn the_vendored_version_is_the_one_its_readme_names() {
        let readme = include_str!("../../../vendor/three/README.md");
        let revision = revision().expect("the core's REVISION");
        assert!(
            readme.contains(&format!("three@0.{revision}.")),
            "vendor/three/README.md does not name r{revision}"
        );
    }
}
