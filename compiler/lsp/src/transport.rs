//! JSON-RPC framing on standard input and output, hardened for untrusted peers.
//!
//! `lsp_server::Connection::stdio` stops reading at the first malformed message and sizes its
//! buffer by the peer's `Content-Length`. Ours bounds every message, skips what it cannot read
//! and tells the main loop so, then goes on: a bad message never brings the server down.
//!
//! Results go out as JSON text written straight from the LSP types ([`Outgoing::Result`]):
//! `lsp_server::Response` holds a `serde_json::Value`, and building, serializing and dropping
//! that tree cost six times what writing the text does (the outline of a 10,000-task mission is
//! 2 MB of JSON; `docs/performance.md`).

use crossbeam_channel::{Receiver, Sender, bounded};
use lsp_server::{Message, RequestId};
use std::io::{self, BufRead, Read, Write};
use std::thread;

/// What the main loop sends to the client.
#[derive(Debug)]
pub enum Outgoing {
    Message(Message),
    /// A successful response, its result already JSON text.
    Result {
        id: RequestId,
        json: String,
    },
}

impl From<Message> for Outgoing {
    fn from(m: Message) -> Outgoing {
        Outgoing::Message(m)
    }
}

impl From<lsp_server::Response> for Outgoing {
    fn from(r: lsp_server::Response) -> Outgoing {
        Outgoing::Message(r.into())
    }
}

impl From<lsp_server::Request> for Outgoing {
    fn from(r: lsp_server::Request) -> Outgoing {
        Outgoing::Message(r.into())
    }
}

impl From<lsp_server::Notification> for Outgoing {
    fn from(n: lsp_server::Notification) -> Outgoing {
        Outgoing::Message(n.into())
    }
}

/// Both directions of a session.
pub struct Connection {
    pub sender: Sender<Outgoing>,
    pub receiver: Receiver<Message>,
}

/// The largest message read: a mission at the compiler's size limit, escaped as JSON.
pub const MAX_MESSAGE_BYTES: usize = 160 << 20;

/// The longest header line kept; longer ones are skipped.
const MAX_HEADER_LINE: usize = 1024;

/// A message that could not be read, forwarded to the main loop in place of it.
pub const MALFORMED: &str = "$/tml/malformed";

/// What the reader gives for one framed message.
#[derive(Debug)]
pub enum Frame {
    Message(Message),
    /// Unreadable; the text says why, and the request id, when one could be read, is given so
    /// that the request can still be answered with an error.
    Malformed(String, Option<lsp_server::RequestId>),
}

pub struct Threads {
    reader: thread::JoinHandle<()>,
    writer: thread::JoinHandle<io::Result<()>>,
}

impl Threads {
    /// Waits for the writer to flush what the server sent. The reader is left alone: it may be
    /// blocked on a standard input the client never closes.
    pub fn join(self) -> io::Result<()> {
        drop(self.reader);
        self.writer
            .join()
            .unwrap_or_else(|_| Err(io::Error::other("the writer thread panicked")))
    }
}

/// A connection on standard input and output.
pub fn stdio() -> (Connection, Threads) {
    let (reader_sender, reader_receiver) = bounded::<Message>(0);
    let (writer_sender, writer_receiver) = bounded::<Outgoing>(0);
    let reader = thread::Builder::new()
        .name("tml-lsp-reader".into())
        .spawn(move || {
            let stdin = io::stdin();
            read_all(&mut stdin.lock(), &reader_sender);
        })
        .expect("a thread can be started");
    let writer = thread::Builder::new()
        .name("tml-lsp-writer".into())
        .spawn(move || write_all(&mut io::stdout().lock(), &writer_receiver))
        .expect("a thread can be started");
    let connection = Connection {
        sender: writer_sender,
        receiver: reader_receiver,
    };
    (connection, Threads { reader, writer })
}

fn write_all(out: &mut impl Write, messages: &Receiver<Outgoing>) -> io::Result<()> {
    for message in messages {
        write(out, &message)?;
    }
    Ok(())
}

/// Writes one framed message and flushes it.
pub fn write(out: &mut impl Write, message: &Outgoing) -> io::Result<()> {
    match message {
        Outgoing::Message(m) => m.write(out),
        Outgoing::Result { id, json } => {
            let id = serde_json::to_string(id)?;
            let head = format!("{{\"jsonrpc\":\"2.0\",\"id\":{id},\"result\":");
            let length = head.len() + json.len() + 1;
            write!(out, "Content-Length: {length}\r\n\r\n{head}")?;
            out.write_all(json.as_bytes())?;
            out.write_all(b"}")?;
            out.flush()
        }
    }
}

/// Reads frames until the input ends (or the exit notification), sending each on.
pub fn read_all(input: &mut impl BufRead, sender: &Sender<Message>) {
    let mut frames = Frames::new(input);
    loop {
        let message = match frames.next_frame() {
            Ok(None) => return,
            Ok(Some(Frame::Message(m))) => m,
            Ok(Some(Frame::Malformed(why, id))) => malformed(why, id),
            Err(e) => malformed(format!("cannot read the input: {e}"), None),
        };
        let exit = matches!(&message, Message::Notification(n) if n.method == "exit");
        if sender.send(message).is_err() || exit {
            return;
        }
    }
}

fn malformed(why: String, id: Option<lsp_server::RequestId>) -> Message {
    Message::Notification(lsp_server::Notification {
        method: MALFORMED.to_string(),
        params: serde_json::json!({ "why": why, "id": id }),
    })
}

/// One frame: headers, a blank line, then `Content-Length` bytes. `Ok(None)` at the end of the
/// input. After a length over the limit the input is read on to the next `Content-Length:`,
/// without keeping it, and reading goes on from there.
pub fn read_frame(input: &mut impl BufRead) -> io::Result<Option<Frame>> {
    read_frame_from(input, Vec::new())
}

fn read_frame_from(input: &mut impl BufRead, mut first: Vec<u8>) -> io::Result<Option<Frame>> {
    let mut length = None;
    let mut bad_header = None;
    let mut line = Vec::new();
    let mut any = !first.is_empty();
    loop {
        line.clear();
        line.append(&mut first);
        let n = input
            .by_ref()
            .take(MAX_HEADER_LINE as u64)
            .read_until(b'\n', &mut line)?;
        if n == 0 && line.is_empty() {
            return Ok(match (any, bad_header) {
                (false, _) => None,
                (true, why) => Some(Frame::Malformed(
                    why.unwrap_or_else(|| "the input ended inside a message's headers".into()),
                    None,
                )),
            });
        }
        any = true;
        if !line.ends_with(b"\n") && n > 0 {
            skip_line(input)?;
            bad_header.get_or_insert_with(|| "a header line is too long".to_string());
            continue;
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end_matches(['\r', '\n']);
        if text.is_empty() {
            break;
        }
        match text.split_once(':') {
            Some((name, value)) if name.trim().eq_ignore_ascii_case("content-length") => {
                match value.trim().parse::<usize>() {
                    Ok(n) => length = Some(n),
                    Err(_) => {
                        bad_header =
                            Some(format!("`Content-Length: {}` is not a size", value.trim()))
                    }
                }
            }
            Some(_) => {}
            None => bad_header = Some(format!("`{text}` is not a header")),
        }
    }
    let Some(length) = length else {
        return Ok(Some(Frame::Malformed(
            bad_header.unwrap_or_else(|| "a message has no Content-Length header".into()),
            None,
        )));
    };
    if length > MAX_MESSAGE_BYTES {
        let skipped = skip_to_header(input)?;
        let why = format!(
            "a message of {length} bytes is over the limit of {MAX_MESSAGE_BYTES} bytes; \
             {skipped} bytes skipped to the next header"
        );
        return Ok(Some(Frame::Malformed(why, None)));
    }
    let mut body = Vec::new();
    input.by_ref().take(length as u64).read_to_end(&mut body)?;
    if body.len() < length {
        return Ok(Some(Frame::Malformed(
            format!(
                "the input ended {} bytes into a message of {length}",
                body.len()
            ),
            None,
        )));
    }
    Ok(Some(parse_body(&body)))
}

const MARK: &[u8] = b"Content-Length:";

/// Reads up to and including the next `Content-Length:`, keeping nothing; how many bytes went
/// before it. A reader that finds the mark parses the rest of its line as that header's value.
fn skip_to_header(input: &mut impl BufRead) -> io::Result<u64> {
    let (mut skipped, mut matched) = (0u64, 0usize);
    loop {
        let buf = input.fill_buf()?;
        if buf.is_empty() {
            return Ok(skipped);
        }
        let mut used = 0;
        for &b in buf {
            used += 1;
            // `C` occurs once in the mark, so a mismatch restarts at it or before it.
            matched = match b {
                _ if b == MARK[matched] => matched + 1,
                b'C' => 1,
                _ => 0,
            };
            if matched == MARK.len() {
                break;
            }
        }
        input.consume(used);
        skipped += used as u64;
        if matched == MARK.len() {
            return Ok(skipped - MARK.len() as u64);
        }
    }
}

/// Reads frames, resuming after a skipped one at the header found.
pub struct Frames<R> {
    input: R,
    resume: bool,
}

impl<R: BufRead> Frames<R> {
    pub fn new(input: R) -> Self {
        Frames {
            input,
            resume: false,
        }
    }

    pub fn next_frame(&mut self) -> io::Result<Option<Frame>> {
        let first = if std::mem::take(&mut self.resume) {
            MARK.to_vec()
        } else {
            Vec::new()
        };
        let frame = read_frame_from(&mut self.input, first)?;
        self.resume =
            matches!(&frame, Some(Frame::Malformed(why, _)) if why.contains("to the next header"));
        Ok(frame)
    }
}

fn parse_body(body: &[u8]) -> Frame {
    let Ok(text) = std::str::from_utf8(body) else {
        return Frame::Malformed("a message is not UTF-8".into(), None);
    };
    match serde_json::from_str::<Message>(text) {
        Ok(m) => Frame::Message(m),
        Err(e) => {
            let id = serde_json::from_str::<serde_json::Value>(text)
                .ok()
                .and_then(|v| v.get("id").cloned())
                .and_then(|id| serde_json::from_value(id).ok());
            Frame::Malformed(format!("a message is not JSON-RPC: {e}"), id)
        }
    }
}

fn skip_line(input: &mut impl BufRead) -> io::Result<()> {
    loop {
        let buf = input.fill_buf()?;
        if buf.is_empty() {
            return Ok(());
        }
        match buf.iter().position(|&b| b == b'\n') {
            Some(i) => {
                input.consume(i + 1);
                return Ok(());
            }
            None => {
                let n = buf.len();
                input.consume(n);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(input: &[u8]) -> Vec<Frame> {
        let mut frames = Frames::new(io::Cursor::new(input.to_vec()));
        std::iter::from_fn(|| frames.next_frame().unwrap()).collect()
    }

    fn framed(body: &str) -> String {
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    }

    #[test]
    fn a_result_written_as_text_reads_back_as_the_response() {
        let mut out = Vec::new();
        let id = RequestId::from("a\"b".to_string());
        let json = r#"[{"label":"é🚁"}]"#.to_string();
        write(
            &mut out,
            &Outgoing::Result {
                id: id.clone(),
                json,
            },
        )
        .unwrap();
        let got = frames(&out);
        let [Frame::Message(Message::Response(r))] = got.as_slice() else {
            panic!("{got:?}");
        };
        assert_eq!(r.id, id);
        assert_eq!(
            r.response_result.as_ref().ok(),
            Some(&serde_json::json!([{"label": "é🚁"}]))
        );
    }

    #[test]
    fn reads_messages_one_after_another() {
        let a = r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#;
        let b = r#"{"jsonrpc":"2.0","id":1,"method":"shutdown"}"#;
        let got = frames(format!("{}{}", framed(a), framed(b)).as_bytes());
        assert_eq!(got.len(), 2);
        assert!(matches!(&got[1], Frame::Message(Message::Request(r)) if r.method == "shutdown"));
    }

    #[test]
    fn a_bad_message_is_reported_and_the_next_one_read() {
        let good = r#"{"jsonrpc":"2.0","id":2,"method":"shutdown"}"#;
        let cases: [Vec<u8>; 6] = [
            framed("not json").into(),
            framed(r#"{"jsonrpc":"2.0","id":7,"method":3}"#).into(),
            b"Content-Length: many\r\n\r\n".to_vec(),
            b"Content-Type: x\r\n\r\n".to_vec(),
            format!("X-{}\r\n\r\n", "a".repeat(5000)).into(),
            b"Content-Length: 3\r\n\r\n\xff\xfe\xfd".to_vec(),
        ];
        for case in cases {
            let mut input = case.clone();
            input.extend_from_slice(framed(good).as_bytes());
            let got = frames(&input);
            assert!(matches!(got[0], Frame::Malformed(..)), "{case:?}: {got:?}");
            assert!(
                matches!(got.last(), Some(Frame::Message(Message::Request(r))) if r.method == "shutdown"),
                "{case:?}: {got:?}"
            );
        }
    }

    #[test]
    fn the_id_of_an_unreadable_request_is_kept() {
        let got = frames(framed(r#"{"jsonrpc":"2.0","id":7,"method":3}"#).as_bytes());
        assert!(matches!(&got[0], Frame::Malformed(_, Some(id)) if *id == 7.into()));
    }

    #[test]
    fn an_oversized_length_is_skipped_to_the_next_header_without_allocating_it() {
        let good = r#"{"jsonrpc":"2.0","id":2,"method":"shutdown"}"#;
        let input = format!(
            "Content-Length: {}\r\n\r\nabcCont{}",
            usize::MAX,
            framed(good)
        );
        let got = frames(input.as_bytes());
        assert_eq!(got.len(), 2, "{got:?}");
        assert!(matches!(&got[0], Frame::Malformed(why, None) if why.contains("over the limit")));
        assert!(matches!(&got[1], Frame::Message(Message::Request(r)) if r.method == "shutdown"));
    }

    #[test]
    fn a_truncated_message_is_malformed_not_an_error() {
        let got = frames(b"Content-Length: 100\r\n\r\n{\"jsonrpc\"");
        assert!(matches!(&got[0], Frame::Malformed(why, None) if why.contains("ended")));
        let got = frames(b"Content-Length: 100\r\n");
        assert!(matches!(&got[0], Frame::Malformed(..)));
    }
}
