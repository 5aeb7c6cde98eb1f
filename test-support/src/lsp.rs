//! A language-server client for the tests and the latency benchmark: it starts `tmlc lsp` (the
//! caller's build of it, `env!("CARGO_BIN_EXE_tmlc")` in the root package's tests and benches),
//! writes JSON-RPC frames to its standard input and reads what it answers, with every wait
//! bounded so that a broken server fails a test instead of hanging it. Messages are decoded
//! when they are waited for, not when they arrive, so that [`Client::request_raw`] can time a
//! response without the cost of decoding it into a `serde_json::Value`.

use serde_json::{Value, json};
use std::ffi::OsStr;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

pub const WAIT: Duration = Duration::from_secs(30);

pub struct Client {
    child: Child,
    stdin: Option<ChildStdin>,
    /// Frame bodies, as received.
    messages: Receiver<String>,
    next_id: i64,
    /// Messages received while waiting for another, in order.
    pub seen: Vec<Value>,
}

impl Client {
    /// Starts `program lsp` in `dir`, `program` a build of `tmlc` (no initialize sent yet).
    pub fn start(program: impl AsRef<OsStr>, dir: &Path) -> Client {
        let mut child = Command::new(program)
            .arg("lsp")
            .current_dir(dir)
            // The explanations it links to are written there, not into the user's cache.
            .env("XDG_CACHE_HOME", dir.join(".cache"))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("tmlc lsp starts");
        let stdin = child.stdin.take();
        let stdout = child.stdout.take().unwrap();
        let (sender, messages) = channel();
        std::thread::spawn(move || {
            let mut out = BufReader::new(stdout);
            while let Some(message) = read_frame(&mut out) {
                if sender.send(message).is_err() {
                    return;
                }
            }
        });
        Client {
            child,
            stdin,
            messages,
            next_id: 1,
            seen: Vec::new(),
        }
    }

    /// Starts the server and initializes it with `capabilities` and `options`.
    pub fn initialized(
        program: impl AsRef<OsStr>,
        dir: &Path,
        capabilities: Value,
        options: Value,
    ) -> (Client, Value) {
        Client::initialize(Client::start(program, dir), dir, capabilities, options)
    }

    /// Initializes a started server.
    pub fn initialize(
        mut client: Client,
        dir: &Path,
        capabilities: Value,
        options: Value,
    ) -> (Client, Value) {
        let root = url(dir);
        let result = client
            .request(
                "initialize",
                json!({
                    "processId": null,
                    "rootUri": root,
                    "capabilities": capabilities,
                    "initializationOptions": options,
                }),
            )
            .expect("initialize succeeds");
        client.notify("initialized", json!({}));
        (client, result)
    }

    pub fn send_raw(&mut self, bytes: &[u8]) {
        let stdin = self.stdin.as_mut().expect("stdin is open");
        stdin.write_all(bytes).unwrap();
        stdin.flush().unwrap();
    }

    pub fn send(&mut self, message: &Value) {
        let body = message.to_string();
        let frame = format!("Content-Length: {}\r\n\r\n{body}", body.len());
        self.send_raw(frame.as_bytes());
    }

    pub fn notify(&mut self, method: &str, params: Value) {
        self.send(&json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// Sends a request without waiting; its id.
    pub fn send_request(&mut self, method: &str, params: Value) -> i64 {
        let id = self.next_id;
        self.next_id += 1;
        self.send(&json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        id
    }

    /// Sends a request and waits for its response: `Ok(result)` or `Err(error)`.
    pub fn request(&mut self, method: &str, params: Value) -> Result<Value, Value> {
        let id = self.send_request(method, params);
        self.response(id)
    }

    pub fn response(&mut self, id: i64) -> Result<Value, Value> {
        let response = self.wait_for(|m| m["id"] == json!(id) && m.get("method").is_none());
        match response.get("error") {
            Some(error) => Err(error.clone()),
            None => Ok(response["result"].clone()),
        }
    }

    /// The next message that satisfies `want`; the others are kept in `seen`.
    pub fn wait_for(&mut self, want: impl Fn(&Value) -> bool) -> Value {
        self.try_wait_for(WAIT, want)
            .unwrap_or_else(|| panic!("no such message within {WAIT:?}; seen: {:#?}", self.seen))
    }

    pub fn try_wait_for(&mut self, wait: Duration, want: impl Fn(&Value) -> bool) -> Option<Value> {
        let deadline = Instant::now() + wait;
        loop {
            let m = decode(&self.next_body(deadline)?);
            if want(&m) {
                return Some(m);
            }
            self.seen.push(m);
        }
    }

    /// The next frame's body, or None past the deadline.
    fn next_body(&mut self, deadline: Instant) -> Option<String> {
        let left = deadline.saturating_duration_since(Instant::now());
        match self.messages.recv_timeout(left) {
            Ok(body) => Some(body),
            Err(RecvTimeoutError::Timeout) => None,
            Err(RecvTimeoutError::Disconnected) => {
                panic!("the server closed its output; seen: {:#?}", self.seen)
            }
        }
    }

    /// Sends a request and waits for its response, returned as the frame's body (JSON text)
    /// without decoding its result: only the envelope is read to find it. Other messages are
    /// decoded into `seen`. An error response is `Err`.
    pub fn request_raw(&mut self, method: &str, params: Value) -> Result<String, Value> {
        #[derive(serde::Deserialize)]
        struct Envelope {
            id: Option<Value>,
            method: Option<serde::de::IgnoredAny>,
            error: Option<Value>,
        }
        let id = json!(self.send_request(method, params));
        let deadline = Instant::now() + WAIT;
        loop {
            let body = self
                .next_body(deadline)
                .unwrap_or_else(|| panic!("no response within {WAIT:?}; seen: {:#?}", self.seen));
            match serde_json::from_str::<Envelope>(&body) {
                Ok(e) if e.id.as_ref() == Some(&id) && e.method.is_none() => {
                    return match e.error {
                        Some(error) => Err(error),
                        None => Ok(body),
                    };
                }
                _ => self.seen.push(decode(&body)),
            }
        }
    }

    /// The diagnostics published for `uri` at `version` (any version for `None`).
    /// A publication that came while the client waited for something else counts (a code
    /// action checks its document first and publishes before it answers).
    pub fn diagnostics(&mut self, uri: &str, version: Option<i64>) -> Vec<Value> {
        let wanted = |m: &Value| {
            m["method"] == "textDocument/publishDiagnostics"
                && m["params"]["uri"] == uri
                && version.is_none_or(|v| m["params"]["version"] == json!(v))
        };
        let m = match self.seen.iter().position(wanted) {
            Some(i) => self.seen.remove(i),
            None => self.wait_for(wanted),
        };
        m["params"]["diagnostics"]
            .as_array()
            .cloned()
            .unwrap_or_default()
    }

    pub fn open(&mut self, uri: &str, text: &str) {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "xml", "version": 1, "text": text}}),
        );
    }

    /// Shuts the server down and waits for it to exit.
    pub fn shutdown(mut self) -> ExitStatus {
        self.request("shutdown", Value::Null)
            .expect("shutdown succeeds");
        self.notify("exit", Value::Null);
        self.wait()
    }

    /// Closes the server's input and waits for it to exit, within [`WAIT`].
    pub fn wait(mut self) -> ExitStatus {
        drop(self.stdin.take());
        let deadline = Instant::now() + WAIT;
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status;
            }
            if Instant::now() > deadline {
                let _ = self.child.kill();
                panic!("the server did not exit within {WAIT:?}");
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Whether the server process is still running.
    pub fn alive(&mut self) -> bool {
        self.child.try_wait().unwrap().is_none()
    }
}

impl Drop for Client {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A `file:` URL for a path (absolute, percent-encoded as editors send them).
pub fn url(path: &Path) -> String {
    let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = String::from("file://");
    for byte in path.to_string_lossy().bytes() {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                out.push(byte as char)
            }
            _ => out.push_str(&format!("%{byte:02X}")),
        }
    }
    out
}

/// Applies LSP text edits (UTF-16 positions) to a text.
pub fn apply_edits(text: &str, edits: &[Value]) -> String {
    let mut spans: Vec<(usize, usize, String)> = edits
        .iter()
        .map(|e| {
            let at = |p: &Value| {
                offset(
                    text,
                    p["line"].as_u64().unwrap(),
                    p["character"].as_u64().unwrap(),
                )
            };
            (
                at(&e["range"]["start"]),
                at(&e["range"]["end"]),
                e["newText"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    spans.sort_by_key(|s| std::cmp::Reverse((s.0, s.1)));
    let mut out = text.to_string();
    for (start, end, new) in spans {
        out.replace_range(start..end, &new);
    }
    out
}

/// The byte offset of a line and a UTF-16 column.
pub fn offset(text: &str, line: u64, character: u64) -> usize {
    let mut start = 0;
    for _ in 0..line {
        start += text[start..]
            .find('\n')
            .map_or(text.len() - start, |i| i + 1);
    }
    let mut units = 0;
    for (i, c) in text[start..].char_indices() {
        if units >= character || c == '\n' {
            return start + i;
        }
        units += c.len_utf16() as u64;
    }
    text.len()
}

/// A frame's body as JSON (`null` if it is not JSON, which a test then sees).
fn decode(body: &str) -> Value {
    serde_json::from_str(body).unwrap_or(Value::Null)
}

fn read_frame(input: &mut impl BufRead) -> Option<String> {
    let mut length = None;
    loop {
        let mut line = String::new();
        if input.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix("Content-Length: ") {
            length = v.parse::<usize>().ok();
        }
    }
    let mut body = vec![0; length?];
    input.read_exact(&mut body).ok()?;
    String::from_utf8(body).ok()
}
