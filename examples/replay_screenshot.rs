//! A screenshot of a run's `replay.html` in headless Chromium, halfway through the run (for the paper's:
//! tracking on the surface, the force arrow drawn, the trace coloured by mode), panels shown: `make figures`
//! makes docs/figures/replay.png with it.
//!
//! `cargo run --release --example replay_screenshot -- out/paper/replay.html docs/figures/replay.png`

#[path = "../tests/suite/support/cdp.rs"]
mod cdp;

use std::path::PathBuf;

use anyhow::{Context, Result, bail};

fn main() -> Result<()> {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [page, png] = &args[..] else {
        bail!("usage: replay_screenshot PAGE.html OUT.png");
    };
    let mut browser = cdp::Browser::start(1200, 750).map_err(anyhow::Error::msg)?;
    browser
        .open(page, "window.surfnav && window.surfnav.ready")
        .map_err(anyhow::Error::msg)?;
    let t = browser
        .evaluate("(surfnav.t0 + surfnav.t1) / 2")
        .map_err(anyhow::Error::msg)?;
    browser
        .evaluate(&format!("surfnav.setTime({t})"))
        .map_err(anyhow::Error::msg)?;
    let bytes = browser.screenshot().map_err(anyhow::Error::msg)?;
    browser.evaluate("1").map_err(anyhow::Error::msg)?;
    if !browser.problems().is_empty() {
        bail!("{}: {}", page.display(), browser.problems().join("; "));
    }
    std::fs::write(png, bytes).with_context(|| png.display().to_string())?;
    println!("wrote {} (t = {t} s)", png.display());
    Ok(())
}
