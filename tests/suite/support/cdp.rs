//! A headless Chromium driven through the DevTools protocol (CDP): the small part of it the replay page's
//! test needs (open a page, evaluate JavaScript, take screenshots, collect console errors and failed
//! loads). Shared by `tests/suite/replay_browser.rs` and `examples/replay_screenshot.rs` (each includes it with
//! `#[path]`).
//!
//! The browser is Debian's `chromium` (`SURFNAV_CHROMIUM` names another binary), started with a fresh
//! profile in a temporary folder and `--remote-debugging-port=0`; it writes the port it chose into the
//! profile's `DevToolsActivePort`, and the client speaks JSON over one WebSocket (tungstenite) to the
//! browser, addressing the page's session by the `sessionId` of a flat attachment.

#![allow(dead_code)]

use std::fs;
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use base64::Engine;
use serde_json::{Value, json};
use tungstenite::WebSocket;

/// The longest the browser may take to start, to answer one command or to make the page ready: a bound
/// against a hang, not a measurement.
const PATIENCE: Duration = Duration::from_secs(120);

/// The browser binary: `SURFNAV_CHROMIUM`, else Debian's `/usr/bin/chromium`.
pub(crate) fn chromium_binary() -> Result<PathBuf, String> {
    let path = std::env::var_os("SURFNAV_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "{} not found: `make chromium` installs Debian's chromium (or set SURFNAV_CHROMIUM)",
            path.display()
        ))
    }
}

/// One headless Chromium with one page; killed when dropped.
pub(crate) struct Browser {
    child: Child,
    profile: tempfile::TempDir,
    socket: WebSocket<TcpStream>,
    next_id: u64,
    session: String,
    /// The page's console errors, uncaught exceptions and failed loads, one line each.
    problems: Vec<String>,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Browser {
    /// Starts Chromium with a `width` × `height` CSS px page (device scale 1) and attaches to it.
    pub(crate) fn start(width: u32, height: u32) -> Result<Browser, String> {
        let binary = chromium_binary()?;
        let profile = tempfile::tempdir().map_err(|e| format!("profile folder: {e}"))?;
        let log =
            fs::File::create(profile.path().join("chromium.log")).map_err(|e| e.to_string())?;
        let child = Command::new(&binary)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                // WebGL without a GPU: ANGLE on SwiftShader, which Chromium only uses when asked.
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--no-first-run",
                "--no-default-browser-check",
                "--hide-scrollbars",
                "--mute-audio",
                "--remote-debugging-port=0",
                &format!("--window-size={width},{height}"),
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(log)
            .spawn()
            .map_err(|e| format!("{}: {e}", binary.display()))?;
        let mut browser_child = Some(child);
        let endpoint = (|| {
            let file = profile.path().join("DevToolsActivePort");
            let start = Instant::now();
            loop {
                if let Ok(text) = fs::read_to_string(&file) {
                    let mut lines = text.lines();
                    if let (Some(port), Some(path)) = (lines.next(), lines.next()) {
                        return Ok((port.trim().to_owned(), path.trim().to_owned()));
                    }
                }
                if let Some(status) = browser_child
                    .as_mut()
                    .and_then(|c| c.try_wait().ok().flatten())
                {
                    return Err(format!(
                        "chromium exited ({status}) before listening: {}",
                        tail(&profile.path().join("chromium.log"))
                    ));
                }
                if start.elapsed() > PATIENCE {
                    return Err("chromium did not write DevToolsActivePort".to_owned());
                }
                std::thread::sleep(Duration::from_millis(50));
            }
        })();
        let mut child = browser_child.take().expect("the child");
        let (port, path) = match endpoint {
            Ok(e) => e,
            Err(e) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(e);
            }
        };
        let stream = TcpStream::connect(format!("127.0.0.1:{port}"))
            .map_err(|e| format!("DevTools port {port}: {e}"))?;
        stream
            .set_read_timeout(Some(PATIENCE))
            .map_err(|e| e.to_string())?;
        let (socket, _) = tungstenite::client(format!("ws://127.0.0.1:{port}{path}"), stream)
            .map_err(|e| format!("DevTools WebSocket: {e}"))?;
        let mut browser = Browser {
            child,
            profile,
            socket,
            next_id: 0,
            session: String::new(),
            problems: Vec::new(),
        };
        let target =
            browser.browser_call("Target.createTarget", json!({ "url": "about:blank" }))?;
        let target_id = target["targetId"].as_str().ok_or("no targetId")?.to_owned();
        let attached = browser.browser_call(
            "Target.attachToTarget",
            json!({ "targetId": target_id, "flatten": true }),
        )?;
        browser.session = attached["sessionId"]
            .as_str()
            .ok_or("no sessionId")?
            .to_owned();
        for domain in [
            "Runtime.enable",
            "Log.enable",
            "Network.enable",
            "Page.enable",
        ] {
            browser.call(domain, json!({}))?;
        }
        browser.call(
            "Emulation.setDeviceMetricsOverride",
            json!({ "width": width, "height": height, "deviceScaleFactor": 1, "mobile": false }),
        )?;
        Ok(browser)
    }

    /// Opens `file` (`file://`) and waits until `ready` (a JavaScript expression) is true.
    pub(crate) fn open(&mut self, file: &Path, ready: &str) -> Result<(), String> {
        let file = file
            .canonicalize()
            .map_err(|e| format!("{}: {e}", file.display()))?;
        let url = format!("file://{}", file.display());
        let navigated = self.call("Page.navigate", json!({ "url": url }))?;
        if let Some(error) = navigated.get("errorText") {
            return Err(format!("{url}: {error}"));
        }
        let start = Instant::now();
        loop {
            if self.evaluate(&format!("Boolean({ready})"))? == json!(true) {
                return Ok(());
            }
            if !self.problems.is_empty() {
                return Err(format!(
                    "{url} did not get ready: {}",
                    self.problems.join("; ")
                ));
            }
            if start.elapsed() > PATIENCE {
                return Err(format!("{url}: `{ready}` still false after {PATIENCE:?}"));
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// The value of a JavaScript expression (returned by value: JSON).
    pub(crate) fn evaluate(&mut self, expression: &str) -> Result<Value, String> {
        let result = self.call(
            "Runtime.evaluate",
            json!({ "expression": expression, "returnByValue": true, "awaitPromise": true }),
        )?;
        if let Some(exception) = result.get("exceptionDetails") {
            return Err(format!(
                "`{expression}` threw: {}",
                describe_exception(exception)
            ));
        }
        Ok(result["result"]
            .get("value")
            .cloned()
            .unwrap_or(Value::Null))
    }

    /// A PNG of the page as shown.
    pub(crate) fn screenshot(&mut self) -> Result<Vec<u8>, String> {
        let shot = self.call("Page.captureScreenshot", json!({ "format": "png" }))?;
        let data = shot["data"].as_str().ok_or("no screenshot data")?;
        base64::engine::general_purpose::STANDARD
            .decode(data)
            .map_err(|e| format!("screenshot: {e}"))
    }

    /// The console errors, exceptions and failed loads seen so far.
    pub(crate) fn problems(&self) -> &[String] {
        &self.problems
    }

    fn browser_call(&mut self, method: &str, params: Value) -> Result<Value, String> {
        self.send(method, params, None)
    }

    fn call(&mut self, method: &str, params: Value) -> Result<Value, String> {
        let session = self.session.clone();
        self.send(method, params, Some(session))
    }

    fn send(
        &mut self,
        method: &str,
        params: Value,
        session: Option<String>,
    ) -> Result<Value, String> {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({ "id": id, "method": method, "params": params });
        if let Some(session) = session {
            message["sessionId"] = json!(session);
        }
        self.socket
            .send(tungstenite::Message::text(message.to_string()))
            .map_err(|e| format!("{method}: {e}"))?;
        loop {
            let text = match self.socket.read().map_err(|e| format!("{method}: {e}"))? {
                tungstenite::Message::Text(text) => text,
                _ => continue,
            };
            let reply: Value = serde_json::from_str(&text).map_err(|e| format!("{method}: {e}"))?;
            if reply["id"] == json!(id) {
                if let Some(error) = reply.get("error") {
                    return Err(format!("{method}: {error}"));
                }
                return Ok(reply["result"].clone());
            }
            self.note(&reply);
        }
    }

    /// Records an event that means the page is broken.
    fn note(&mut self, event: &Value) {
        let params = &event["params"];
        let problem = match event["method"].as_str() {
            Some("Runtime.exceptionThrown") => Some(format!(
                "uncaught: {}",
                describe_exception(&params["exceptionDetails"])
            )),
            Some("Runtime.consoleAPICalled")
                if matches!(params["type"].as_str(), Some("error" | "assert")) =>
            {
                let args: Vec<String> = params["args"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .map(|a| {
                        a.get("value")
                            .map_or_else(|| a["description"].to_string(), |v| v.to_string())
                    })
                    .collect();
                Some(format!(
                    "console.{}: {}",
                    params["type"].as_str().unwrap_or(""),
                    args.join(" ")
                ))
            }
            Some("Log.entryAdded") if params["entry"]["level"] == json!("error") => Some(format!(
                "log: {} {}",
                params["entry"]["text"].as_str().unwrap_or(""),
                params["entry"]["url"].as_str().unwrap_or("")
            )),
            Some("Network.loadingFailed") => Some(format!(
                "failed load: {} ({})",
                params["errorText"].as_str().unwrap_or(""),
                params["requestId"]
            )),
            Some("Network.responseReceived")
                if params["response"]["status"]
                    .as_f64()
                    .is_some_and(|s| s >= 400.0) =>
            {
                Some(format!(
                    "HTTP {} for {}",
                    params["response"]["status"],
                    params["response"]["url"].as_str().unwrap_or("")
                ))
            }
            _ => None,
        };
        self.problems.extend(problem);
    }
}

fn describe_exception(details: &Value) -> String {
    let text = details["text"].as_str().unwrap_or("");
    let description = details["exception"]["description"].as_str().unwrap_or("");
    format!("{text} {description}").trim().to_owned()
}

fn tail(path: &Path) -> String {
    let text = fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(5)..].join(" | ")
}
