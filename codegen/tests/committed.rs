//! The committed `generated/` crate is what the committed tapes render to: the drift check of
//! `make render-check`, without Python, in `cargo test`. (That the tapes are what the robot files and the
//! CasADi model give needs CasADi: `make codegen-check`.)

use std::path::Path;

use surfnav_codegen::{files, render, rustfmt_dir};

#[test]
fn the_committed_generated_crate_is_the_render_of_the_committed_tapes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let (tapes, out) = (root.join("codegen/tapes"), root.join("generated"));
    let rendered = render(&tapes, &rustfmt_dir(&out)).expect("the committed tapes render");
    let differences = files::check(&out, &rendered).expect("generated/ is readable");
    let names: Vec<String> = differences
        .iter()
        .map(|d| format!("{} ({:?})", d.file, d.drift))
        .collect();
    assert!(
        differences.is_empty(),
        "generated/ differs from the render of codegen/tapes (run `make render` and commit): {names:?}"
    );
}
