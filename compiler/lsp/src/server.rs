//! The main loop: one thread, one message at a time, missions checked when typing pauses.
//!
//! Every change restarts its document's timer; when a document's timer runs out it is checked
//! with the same pipeline as `tmlc --check` and its diagnostics are published. A request that
//! needs diagnostics (code actions) checks its document first if a check is due. Nothing a
//! client sends can stop the loop but `exit`: bad parameters get an error response, unknown
//! methods `MethodNotFound`, and a panic in a handler is caught and answered as an internal error.

use crate::explain::Explanations;
use crate::setup::{Settings, Setup, Setups};
use crate::text::{Encoding, Text};
use crate::transport::{Connection, Outgoing};
use crate::{fixes, ide, to_lsp, transport, uri, workspace};
use crossbeam_channel::RecvTimeoutError;
use lsp_server::{ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types as lsp;
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::rc::Rc;
use std::time::{Duration, Instant};
use tml_compiler::compile::{self, Feasibility, Options};
use tml_compiler::diagnostic::Diagnostic;
use tml_compiler::format;
use tml_compiler::levels::Levels;
use tml_compiler::limits::InputLimits;

/// The pause in typing after which a mission is checked again, unless the settings say otherwise.
pub const DEBOUNCE: Duration = Duration::from_millis(150);

/// How the session ended.
#[derive(Debug, PartialEq, Eq)]
pub enum Outcome {
    /// `shutdown`, then `exit`.
    Clean,
    /// `exit` without `shutdown`, which the protocol says is an error.
    ExitWithoutShutdown,
}

struct Document {
    uri: lsp::Uri,
    version: i32,
    text: Text,
    /// When it is to be checked, if a check is pending.
    due: Option<Instant>,
    /// What the last check found, as given and as published.
    diagnostics: Vec<(Diagnostic, lsp::Diagnostic)>,
    /// The setup the last check used, to publish its problems only when it changes.
    setup: Option<Rc<Setup>>,
    /// "Fix all" of the last check, computed the first time a code action asks for it.
    fix_all: fixes::FixAll,
}

pub struct Server {
    connection: Connection,
    encoding: Encoding,
    documents: BTreeMap<String, Document>,
    setups: Setups,
    /// `diagnostics.levels` of the settings, applied to every mission's diagnostics.
    levels: Levels,
    explanations: Explanations,
    debounce: Duration,
    shutting_down: bool,
    /// Messages already shown to the user, so that each shows once.
    shown: BTreeSet<String>,
    /// Open documents that are not missions (TOML files), answered with nothing.
    others: BTreeSet<String>,
    /// Files other than missions on which problems are shown, so that they can be cleared.
    flagged: BTreeSet<String>,
    /// What the client takes: snippets in completions, versioned document changes in
    /// workspace edits, how many folding ranges.
    snippets: bool,
    /// How the client takes code actions' edits with placeholders.
    fix_client: fixes::Client,
    /// Requests sent to the client, for their ids.
    sent: u32,
    document_changes: bool,
    fold_limit: Option<usize>,
    /// The workspace folders, for workspace symbols.
    folders: Vec<PathBuf>,
    symbols: workspace::Index,
}

/// Serves one session on `connection` until `exit`.
pub fn run(connection: Connection) -> Result<Outcome, String> {
    let Some((id, params, raw)) = wait_for_initialize(&connection)? else {
        return Ok(Outcome::ExitWithoutShutdown);
    };
    let encoding = encoding(&params);
    let settings = params
        .initialization_options
        .as_ref()
        .map(Settings::from_json)
        .transpose();
    let (settings, mut warnings) = match settings {
        Ok(s) => s.unwrap_or_default(),
        Err(e) => (Settings::default(), vec![e]),
    };
    let (levels, refused) = settings.levels();
    warnings.extend(refused);
    let result = lsp::InitializeResult {
        capabilities: capabilities(encoding, prepare_rename(&params)),
        server_info: Some(lsp::ServerInfo {
            name: "tmlc".to_string(),
            version: Some(env!("CARGO_PKG_VERSION").to_string()),
        }),
    };
    let mut server = Server {
        encoding,
        documents: BTreeMap::new(),
        explanations: Explanations::new(settings.explanation_url.clone()),
        debounce: settings.debounce_ms.map_or(DEBOUNCE, Duration::from_millis),
        levels,
        setups: Setups::new(settings, workspace_root(&params)),
        shutting_down: false,
        shown: BTreeSet::new(),
        others: BTreeSet::new(),
        flagged: BTreeSet::new(),
        snippets: snippets(&params),
        fix_client: fixes::Client::from_capabilities(&raw["capabilities"]),
        sent: 0,
        document_changes: document_changes(&params),
        fold_limit: fold_limit(&params),
        folders: workspace_folders(&params),
        symbols: workspace::Index::default(),
        connection,
    };
    server.respond(Response::new_ok(id, result));
    for warning in warnings {
        server.show(lsp::MessageType::WARNING, warning);
    }
    server.main_loop()
}

/// The `initialize` request (also as sent, for what lsp-types does not know), answering
/// everything before it as the protocol says; `None` if the client exits first.
fn wait_for_initialize(
    connection: &Connection,
) -> Result<Option<(RequestId, lsp::InitializeParams, Value)>, String> {
    loop {
        let message = connection
            .receiver
            .recv()
            .map_err(|_| "the client closed the connection before initializing".to_string())?;
        match message {
            Message::Request(r) if r.method == "initialize" => {
                match serde_json::from_value(r.params.clone()) {
                    Ok(params) => return Ok(Some((r.id, params, r.params))),
                    Err(e) => send(
                        connection,
                        Response::new_err(r.id, ErrorCode::InvalidParams as i32, e.to_string()),
                    ),
                }
            }
            Message::Request(r) => send(
                connection,
                Response::new_err(
                    r.id,
                    ErrorCode::ServerNotInitialized as i32,
                    "the server is not initialized yet".to_string(),
                ),
            ),
            Message::Notification(n) if n.method == "exit" => return Ok(None),
            Message::Notification(n) if n.method == transport::MALFORMED => {
                if let Some(response) = malformed_response(&n.params) {
                    send(connection, response);
                }
            }
            Message::Notification(_) | Message::Response(_) => {}
        }
    }
}

fn send(connection: &Connection, message: impl Into<Outgoing>) {
    // The writer is gone only when the client is; the reader then ends the loop.
    let _ = connection.sender.send(message.into());
}

fn encoding(params: &lsp::InitializeParams) -> Encoding {
    let offered = params
        .capabilities
        .general
        .as_ref()
        .and_then(|g| g.position_encodings.as_ref());
    match offered {
        Some(kinds) if kinds.contains(&lsp::PositionEncodingKind::UTF8) => Encoding::Utf8,
        _ => Encoding::Utf16,
    }
}

fn snippets(params: &lsp::InitializeParams) -> bool {
    let completion = params
        .capabilities
        .text_document
        .as_ref()
        .and_then(|t| t.completion.as_ref());
    completion
        .and_then(|c| c.completion_item.as_ref())
        .and_then(|i| i.snippet_support)
        .unwrap_or(false)
}

fn document_changes(params: &lsp::InitializeParams) -> bool {
    let workspace = params.capabilities.workspace.as_ref();
    workspace
        .and_then(|w| w.workspace_edit.as_ref())
        .and_then(|e| e.document_changes)
        .unwrap_or(false)
}

fn fold_limit(params: &lsp::InitializeParams) -> Option<usize> {
    let text = params.capabilities.text_document.as_ref();
    let limit = text.and_then(|t| t.folding_range.as_ref())?.range_limit?;
    Some(limit as usize)
}

fn prepare_rename(params: &lsp::InitializeParams) -> bool {
    let text = params.capabilities.text_document.as_ref();
    text.and_then(|t| t.rename.as_ref())
        .and_then(|r| r.prepare_support)
        .unwrap_or(false)
}

fn workspace_root(params: &lsp::InitializeParams) -> Option<PathBuf> {
    workspace_folders(params).into_iter().next()
}

/// The workspace folders, else the root URI, as paths.
#[allow(deprecated)]
fn workspace_folders(params: &lsp::InitializeParams) -> Vec<PathBuf> {
    match &params.workspace_folders {
        Some(folders) if !folders.is_empty() => folders
            .iter()
            .filter_map(|f| uri::to_path(&f.uri))
            .collect(),
        _ => params.root_uri.iter().filter_map(uri::to_path).collect(),
    }
}

/// What the server serves: exactly what `dispatch` answers.
fn capabilities(encoding: Encoding, prepare_rename: bool) -> lsp::ServerCapabilities {
    lsp::ServerCapabilities {
        position_encoding: Some(match encoding {
            Encoding::Utf8 => lsp::PositionEncodingKind::UTF8,
            Encoding::Utf16 => lsp::PositionEncodingKind::UTF16,
        }),
        text_document_sync: Some(lsp::TextDocumentSyncCapability::Options(
            lsp::TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(lsp::TextDocumentSyncKind::INCREMENTAL),
                save: Some(lsp::TextDocumentSyncSaveOptions::Supported(true)),
                ..Default::default()
            },
        )),
        completion_provider: Some(lsp::CompletionOptions {
            trigger_characters: Some(["<", "\"", " ", "/"].map(String::from).to_vec()),
            ..Default::default()
        }),
        hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
        definition_provider: Some(lsp::OneOf::Left(true)),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        references_provider: Some(lsp::OneOf::Left(true)),
        document_highlight_provider: Some(lsp::OneOf::Left(true)),
        // The options only for a client that says it sends `prepareRename`.
        rename_provider: Some(if prepare_rename {
            lsp::OneOf::Right(lsp::RenameOptions {
                prepare_provider: Some(true),
                work_done_progress_options: Default::default(),
            })
        } else {
            lsp::OneOf::Left(true)
        }),
        folding_range_provider: Some(lsp::FoldingRangeProviderCapability::Simple(true)),
        workspace_symbol_provider: Some(lsp::OneOf::Left(true)),
        document_formatting_provider: Some(lsp::OneOf::Left(true)),
        document_range_formatting_provider: Some(lsp::OneOf::Left(true)),
        code_action_provider: Some(lsp::CodeActionProviderCapability::Options(
            lsp::CodeActionOptions {
                code_action_kinds: Some(vec![lsp::CodeActionKind::QUICKFIX, fixes::FIX_ALL]),
                resolve_provider: Some(true),
                ..Default::default()
            },
        )),
        execute_command_provider: Some(lsp::ExecuteCommandOptions {
            commands: vec![fixes::SELECT.to_string()],
            ..Default::default()
        }),
        ..Default::default()
    }
}

/// The error response to a message the transport could not read, when it had a request id.
fn malformed_response(params: &Value) -> Option<Response> {
    let id: RequestId = serde_json::from_value(params.get("id")?.clone()).ok()?;
    let why = params
        .get("why")
        .and_then(Value::as_str)
        .unwrap_or("malformed");
    Some(Response::new_err(
        id,
        ErrorCode::InvalidRequest as i32,
        why.to_string(),
    ))
}

/// Why a document cannot be formatted: the first of the diagnostics that make it not
/// well-formed XML.
fn not_formatted(diagnostics: Vec<Diagnostic>) -> Failure {
    let why = diagnostics.first().map_or_else(
        || "the mission cannot be formatted".to_string(),
        |d| {
            format!(
                "not formatted: {} ({}); mend the XML first",
                d.message, d.code
            )
        },
    );
    Failure(ErrorCode::RequestFailed, why)
}

/// A handler's failure, answered to the client.
struct Failure(ErrorCode, String);

fn params<P: DeserializeOwned>(value: Value) -> Result<P, Failure> {
    serde_json::from_value(value).map_err(|e| Failure(ErrorCode::InvalidParams, e.to_string()))
}

impl Server {
    fn main_loop(&mut self) -> Result<Outcome, String> {
        loop {
            let next = self.documents.values().filter_map(|d| d.due).min();
            let received = match next {
                Some(due) => self.connection.receiver.recv_deadline(due),
                None => self
                    .connection
                    .receiver
                    .recv()
                    .map_err(|_| RecvTimeoutError::Disconnected),
            };
            match received {
                Ok(message) => {
                    if let Some(outcome) = self.handle(message) {
                        return Ok(outcome);
                    }
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => {
                    return Err("the client closed the connection without `exit`".to_string());
                }
            }
            self.check_due();
        }
    }

    fn handle(&mut self, message: Message) -> Option<Outcome> {
        match message {
            Message::Request(r) => self.request(r),
            Message::Notification(n) if n.method == "exit" => {
                return Some(if self.shutting_down {
                    Outcome::Clean
                } else {
                    Outcome::ExitWithoutShutdown
                });
            }
            Message::Notification(n) => {
                let method = n.method.clone();
                let caught = catch_unwind(AssertUnwindSafe(|| self.notification(n)));
                match caught {
                    Ok(Ok(())) => {}
                    Ok(Err(Failure(_, why))) => {
                        self.log(lsp::MessageType::ERROR, format!("{method}: {why}"))
                    }
                    Err(_) => self.log(
                        lsp::MessageType::ERROR,
                        format!("{method}: internal error (a panic, caught); please report it"),
                    ),
                }
            }
            Message::Response(_) => {}
        }
        None
    }

    fn request(&mut self, r: Request) {
        let id = r.id.clone();
        if self.shutting_down {
            let why = "the server is shutting down".to_string();
            return self.respond(Response::new_err(id, ErrorCode::InvalidRequest as i32, why));
        }
        let method = r.method.clone();
        let caught = catch_unwind(AssertUnwindSafe(|| self.dispatch(r)));
        let response: Outgoing = match caught {
            Ok(Ok(json)) => Outgoing::Result { id, json },
            Ok(Err(Failure(code, why))) => Response::new_err(id, code as i32, why).into(),
            Err(_) => Response::new_err(
                id,
                ErrorCode::InternalError as i32,
                format!("{method}: internal error (a panic, caught); please report it"),
            )
            .into(),
        };
        send(&self.connection, response);
    }

    /// The result of a request, as JSON text.
    fn dispatch(&mut self, r: Request) -> Result<String, Failure> {
        let document = r.params.get("textDocument").and_then(|d| d.get("uri"));
        if document
            .and_then(Value::as_str)
            .is_some_and(|u| self.others.contains(u))
        {
            return json(Value::Null);
        }
        match r.method.as_str() {
            "initialize" => Err(Failure(
                ErrorCode::InvalidRequest,
                "the server is already initialized".to_string(),
            )),
            "shutdown" => {
                self.shutting_down = true;
                json(Value::Null)
            }
            "textDocument/completion" => json(self.completion(params(r.params)?)?),
            "textDocument/hover" => json(self.hover(params(r.params)?)?),
            "textDocument/definition" => json(self.definition(params(r.params)?)?),
            "textDocument/documentSymbol" => json(self.symbols(params(r.params)?)?),
            "textDocument/references" => json(self.references(params(r.params)?)?),
            "textDocument/documentHighlight" => json(self.highlights(params(r.params)?)?),
            "textDocument/prepareRename" => json(self.prepare_rename(params(r.params)?)?),
            "textDocument/rename" => json(self.rename(params(r.params)?)?),
            "textDocument/foldingRange" => json(self.folding(params(r.params)?)?),
            "textDocument/formatting" => json(self.formatting(params(r.params)?)?),
            "textDocument/rangeFormatting" => json(self.range_formatting(params(r.params)?)?),
            "workspace/symbol" => json(self.workspace_symbols(params(r.params)?)),
            "textDocument/codeAction" => json(self.code_actions(params(r.params)?)?),
            "codeAction/resolve" => json(self.resolve_code_action(params(r.params)?)?),
            "workspace/executeCommand" => json(self.execute_command(params(r.params)?)?),
            method => Err(Failure(
                ErrorCode::MethodNotFound,
                format!("`{method}` is not served"),
            )),
        }
    }

    fn notification(&mut self, n: Notification) -> Result<(), Failure> {
        match n.method.as_str() {
            "textDocument/didOpen" => {
                let p: lsp::DidOpenTextDocumentParams = params(n.params)?;
                let doc = p.text_document;
                if !is_mission(&doc.uri, &doc.language_id) {
                    self.others.insert(doc.uri.as_str().to_string());
                    return Ok(());
                }
                self.documents.insert(
                    doc.uri.as_str().to_string(),
                    Document {
                        uri: doc.uri,
                        version: doc.version,
                        text: Text::new(doc.text),
                        due: Some(Instant::now()),
                        diagnostics: Vec::new(),
                        setup: None,
                        fix_all: fixes::FixAll::default(),
                    },
                );
            }
            "textDocument/didChange" => {
                let p: lsp::DidChangeTextDocumentParams = params(n.params)?;
                let (encoding, due) = (self.encoding, Instant::now() + self.debounce);
                let doc = self
                    .documents
                    .get_mut(p.text_document.uri.as_str())
                    .ok_or_else(|| not_open(&p.text_document.uri))?;
                doc.text.apply(p.content_changes, encoding);
                doc.version = p.text_document.version;
                doc.due = Some(due);
            }
            "textDocument/didClose" => {
                let p: lsp::DidCloseTextDocumentParams = params(n.params)?;
                self.others.remove(p.text_document.uri.as_str());
                if let Some(doc) = self.documents.remove(p.text_document.uri.as_str()) {
                    self.publish(doc.uri, Vec::new(), None);
                }
            }
            "textDocument/didSave" => {
                let p: lsp::DidSaveTextDocumentParams = params(n.params)?;
                if p.text_document.uri.as_str().ends_with(".toml") {
                    self.recheck_all();
                }
            }
            "workspace/didChangeWatchedFiles" => self.recheck_all(),
            "workspace/didChangeConfiguration" => {
                let p: lsp::DidChangeConfigurationParams = params(n.params)?;
                let (settings, mut warnings) = Settings::from_json(&p.settings)
                    .map_err(|e| Failure(ErrorCode::InvalidParams, e))?;
                let (levels, refused) = settings.levels();
                warnings.extend(refused);
                self.levels = levels;
                for warning in warnings {
                    self.show(lsp::MessageType::WARNING, warning);
                }
                self.explanations
                    .set_template(settings.explanation_url.clone());
                self.debounce = settings.debounce_ms.map_or(DEBOUNCE, Duration::from_millis);
                self.setups.set_settings(settings);
                self.recheck_all();
            }
            transport::MALFORMED => {
                let why = n.params.get("why").and_then(Value::as_str).unwrap_or("");
                self.log(
                    lsp::MessageType::ERROR,
                    format!("unreadable message: {why}"),
                );
                if let Some(response) = malformed_response(&n.params) {
                    self.respond(response);
                }
            }
            _ => {}
        }
        Ok(())
    }

    fn recheck_all(&mut self) {
        self.setups.clear();
        let now = Instant::now();
        for doc in self.documents.values_mut() {
            doc.due = Some(now);
        }
    }

    fn check_due(&mut self) {
        let now = Instant::now();
        let due: Vec<String> = self
            .documents
            .iter()
            .filter(|(_, d)| d.due.is_some_and(|t| t <= now))
            .map(|(k, _)| k.clone())
            .collect();
        for key in due {
            let caught = catch_unwind(AssertUnwindSafe(|| self.check(&key)));
            if caught.is_err() {
                self.log(
                    lsp::MessageType::ERROR,
                    format!("checking {key}: internal error (a panic, caught); please report it"),
                );
                if let Some(doc) = self.documents.get_mut(&key) {
                    doc.due = None;
                }
            }
        }
    }

    /// Checks one document now and publishes what is found.
    fn check(&mut self, key: &str) {
        let Some(doc) = self.documents.get(key) else {
            return;
        };
        let path = uri::to_path(&doc.uri);
        let setup = self.setups.for_mission(path.as_deref());
        let feasibility = setup
            .world
            .as_ref()
            .map_or(Feasibility::WithoutWorld, Feasibility::In);
        let options = Options { optimize: false };
        let limits = InputLimits::default();
        let compiled = compile::compile_source_in(
            doc.text.as_str(),
            &setup.profile,
            &limits,
            options,
            feasibility,
        );
        let published: Vec<(Diagnostic, lsp::Diagnostic)> = self
            .levels
            .apply(&compiled.diagnostics)
            .into_owned()
            .into_iter()
            .map(|d| {
                let l = to_lsp::diagnostic(
                    &d,
                    &doc.text,
                    self.encoding,
                    &doc.uri,
                    &mut self.explanations,
                );
                (d, l)
            })
            .collect();
        let (uri, version) = (doc.uri.clone(), doc.version);
        let setup_changed = !doc.setup.as_ref().is_some_and(|s| Rc::ptr_eq(s, &setup));
        self.publish(
            uri,
            published.iter().map(|(_, l)| l.clone()).collect(),
            Some(version),
        );
        if setup_changed {
            self.publish_setup(&setup);
        }
        if let Some(doc) = self.documents.get_mut(key) {
            doc.diagnostics = published;
            doc.due = None;
            doc.setup = Some(setup);
            doc.fix_all = fixes::FixAll::default();
        }
    }

    /// The problems of the files a setup was read from, on those files, and an empty list on
    /// each of them that showed problems before and has none now.
    fn publish_setup(&mut self, setup: &Setup) {
        let mut files: BTreeMap<String, (lsp::Uri, Vec<lsp::Diagnostic>)> = BTreeMap::new();
        for u in setup.files().filter_map(uri::from_path) {
            if self.flagged.contains(u.as_str()) {
                files.insert(u.as_str().to_string(), (u, Vec::new()));
            }
        }
        for problems in &setup.problems {
            let Some(u) = uri::from_path(&problems.path) else {
                continue;
            };
            let text = Text::new(problems.text.clone());
            let entry = files
                .entry(u.as_str().to_string())
                .or_insert_with(|| (u.clone(), Vec::new()));
            for d in &problems.diagnostics {
                let l = to_lsp::diagnostic(d, &text, self.encoding, &u, &mut self.explanations);
                entry.1.push(l);
            }
        }
        for (key, (u, diagnostics)) in files {
            if diagnostics.is_empty() {
                self.flagged.remove(&key);
            } else {
                self.flagged.insert(key);
            }
            self.publish(u, diagnostics, None);
        }
        let mut messages = setup.messages.clone();
        if let (Some(project), false) = (&setup.project, setup.problems.is_empty()) {
            messages.push(format!(
                "tml: `{}` has problems (shown in it); missions under it are checked with the \
                 built-in profile or without a world until they are mended",
                project.display()
            ));
        }
        for m in messages {
            if self.shown.insert(m.clone()) {
                self.show(lsp::MessageType::WARNING, m);
            }
        }
    }

    fn publish(&self, uri: lsp::Uri, diagnostics: Vec<lsp::Diagnostic>, version: Option<i32>) {
        self.notify::<lsp::notification::PublishDiagnostics>(lsp::PublishDiagnosticsParams {
            uri,
            diagnostics,
            version,
        });
    }

    fn document(&self, uri: &lsp::Uri) -> Result<&Document, Failure> {
        self.documents
            .get(uri.as_str())
            .ok_or_else(|| not_open(uri))
    }

    /// The document, its byte offset at `position`, and the profile it is checked with.
    fn at(
        &mut self,
        p: &lsp::TextDocumentPositionParams,
    ) -> Result<(&Document, usize, Rc<Setup>), Failure> {
        let path = uri::to_path(&p.text_document.uri);
        let setup = self.setups.for_mission(path.as_deref());
        let doc = self.document(&p.text_document.uri)?;
        let offset = doc.text.offset(p.position, self.encoding);
        Ok((doc, offset, setup))
    }

    fn completion(&mut self, p: lsp::CompletionParams) -> Result<lsp::CompletionResponse, Failure> {
        let (encoding, snippets) = (self.encoding, self.snippets);
        let (doc, offset, setup) = self.at(&p.text_document_position)?;
        let found = ide::complete(doc.text.as_str(), offset, &setup.profile);
        let items = found
            .items
            .into_iter()
            .enumerate()
            .map(|(i, c)| to_lsp::completion(c, i, &doc.text, encoding, snippets))
            .collect();
        Ok(lsp::CompletionResponse::List(lsp::CompletionList {
            is_incomplete: found.incomplete,
            items,
        }))
    }

    fn hover(&mut self, p: lsp::HoverParams) -> Result<Option<lsp::Hover>, Failure> {
        let encoding = self.encoding;
        let (doc, offset, setup) = self.at(&p.text_document_position_params)?;
        Ok(ide::hover(doc.text.as_str(), offset, &setup.profile)
            .map(|h| to_lsp::hover(h, &doc.text, encoding)))
    }

    fn definition(
        &mut self,
        p: lsp::GotoDefinitionParams,
    ) -> Result<Option<lsp::GotoDefinitionResponse>, Failure> {
        let encoding = self.encoding;
        let (doc, offset, setup) = self.at(&p.text_document_position_params)?;
        let targets: Vec<lsp::Location> =
            ide::definition(doc.text.as_str(), offset, &setup.profile)
                .into_iter()
                .map(|span| lsp::Location {
                    uri: doc.uri.clone(),
                    range: doc.text.range(span, encoding),
                })
                .collect();
        Ok((!targets.is_empty()).then_some(lsp::GotoDefinitionResponse::Array(targets)))
    }

    fn symbols(
        &mut self,
        p: lsp::DocumentSymbolParams,
    ) -> Result<lsp::DocumentSymbolResponse, Failure> {
        let doc = self.document(&p.text_document.uri)?;
        let symbols = ide::symbols(doc.text.as_str())
            .into_iter()
            .map(|s| to_lsp::symbol(s, &doc.text, self.encoding))
            .collect();
        Ok(lsp::DocumentSymbolResponse::Nested(symbols))
    }

    fn references(
        &mut self,
        p: lsp::ReferenceParams,
    ) -> Result<Option<Vec<lsp::Location>>, Failure> {
        let encoding = self.encoding;
        let include = p.context.include_declaration;
        let (doc, offset, setup) = self.at(&p.text_document_position)?;
        let found = ide::references(doc.text.as_str(), offset, &setup.profile, include);
        Ok(found.map(|refs| {
            refs.into_iter()
                .map(|r| lsp::Location {
                    uri: doc.uri.clone(),
                    range: doc.text.range(r.span, encoding),
                })
                .collect()
        }))
    }

    fn highlights(
        &mut self,
        p: lsp::DocumentHighlightParams,
    ) -> Result<Option<Vec<lsp::DocumentHighlight>>, Failure> {
        let encoding = self.encoding;
        let (doc, offset, setup) = self.at(&p.text_document_position_params)?;
        let found = ide::highlights(doc.text.as_str(), offset, &setup.profile);
        Ok(found.map(|refs| {
            refs.into_iter()
                .map(|r| to_lsp::highlight(r, &doc.text, encoding))
                .collect()
        }))
    }

    /// The name that a rename at the position changes; an error that says why when there is
    /// none, which editors show (`null` would only say that nothing can be renamed).
    fn prepare_rename(
        &mut self,
        p: lsp::TextDocumentPositionParams,
    ) -> Result<lsp::PrepareRenameResponse, Failure> {
        let encoding = self.encoding;
        let (doc, offset, setup) = self.at(&p)?;
        let (span, placeholder) = ide::prepare_rename(doc.text.as_str(), offset, &setup.profile)
            .map_err(|why| Failure(ErrorCode::RequestFailed, why))?;
        Ok(lsp::PrepareRenameResponse::RangeWithPlaceholder {
            range: doc.text.range(span, encoding),
            placeholder,
        })
    }

    fn rename(&mut self, p: lsp::RenameParams) -> Result<lsp::WorkspaceEdit, Failure> {
        let (encoding, versioned) = (self.encoding, self.document_changes);
        let (doc, offset, setup) = self.at(&p.text_document_position)?;
        let edits = ide::rename(doc.text.as_str(), offset, &setup.profile, &p.new_name)
            .map_err(|why| Failure(ErrorCode::RequestFailed, why))?;
        let edits = edits
            .iter()
            .map(|e| to_lsp::text_edit(e, &doc.text, encoding))
            .collect();
        Ok(to_lsp::workspace_edit(
            &doc.uri,
            doc.version,
            edits,
            versioned,
        ))
    }

    /// The document in the layout of `tmlc fmt`, as the lines that change. The layout is the
    /// canonical one whatever the client's tab size says, as rustfmt's is; a document that is
    /// not well-formed XML is refused with the first reason, which its diagnostics show too.
    fn formatting(
        &mut self,
        p: lsp::DocumentFormattingParams,
    ) -> Result<Vec<lsp::TextEdit>, Failure> {
        let doc = self.document(&p.text_document.uri)?;
        let text = doc.text.as_str();
        let formatted = format::format(text).map_err(not_formatted)?;
        Ok(tml_compiler::fix::edits_between(text, &formatted)
            .iter()
            .map(|e| to_lsp::text_edit(e, &doc.text, self.encoding))
            .collect())
    }

    /// The whole elements the range covers, laid out as `tmlc fmt` lays them out at their depth.
    fn range_formatting(
        &mut self,
        p: lsp::DocumentRangeFormattingParams,
    ) -> Result<Vec<lsp::TextEdit>, Failure> {
        let doc = self.document(&p.text_document.uri)?;
        let range = doc.text.span(p.range, self.encoding);
        let edits = format::format_range(doc.text.as_str(), range).map_err(not_formatted)?;
        Ok(edits
            .iter()
            .map(|e| to_lsp::text_edit(e, &doc.text, self.encoding))
            .collect())
    }

    fn folding(&mut self, p: lsp::FoldingRangeParams) -> Result<Vec<lsp::FoldingRange>, Failure> {
        let doc = self.document(&p.text_document.uri)?;
        let folds = ide::folding_ranges(doc.text.as_str());
        let folds = match self.fold_limit {
            Some(limit) => ide::outermost_folds(folds, limit),
            None => folds,
        };
        Ok(folds.into_iter().map(to_lsp::folding_range).collect())
    }

    fn workspace_symbols(&mut self, p: lsp::WorkspaceSymbolParams) -> lsp::WorkspaceSymbolResponse {
        let roots = self.projects();
        let open: Vec<workspace::Open> = self
            .documents
            .values()
            .map(|d| workspace::Open {
                uri: &d.uri,
                version: d.version,
                text: &d.text,
            })
            .collect();
        let found = self.symbols.search(&roots, &open, &p.query, self.encoding);
        for note in found.notes {
            if self.shown.insert(note.clone()) {
                self.log(lsp::MessageType::INFO, note);
            }
        }
        lsp::WorkspaceSymbolResponse::Flat(found.symbols)
    }

    /// The folders whose missions workspace symbols search: the folder of the nearest
    /// `tml.toml` of each open mission and of each workspace folder; the workspace folders when
    /// there is none.
    fn projects(&self) -> Vec<PathBuf> {
        let documents = self
            .documents
            .values()
            .filter_map(|d| uri::to_path(&d.uri)?.parent().map(PathBuf::from));
        let projects: BTreeSet<PathBuf> = documents
            .chain(self.folders.iter().cloned())
            .filter_map(|dir| {
                tml_compiler::project::find(&dir)?
                    .parent()
                    .map(PathBuf::from)
            })
            .collect();
        if projects.is_empty() {
            self.folders.clone()
        } else {
            projects.into_iter().collect()
        }
    }

    fn code_actions(&mut self, p: lsp::CodeActionParams) -> Result<Vec<Value>, Failure> {
        let range = p.range;
        let only = p.context.only.as_deref();
        self.with_fix_request(&p.text_document.uri, range, only, |r| {
            fixes::code_actions(r)
        })
    }

    /// A "fix all" offered without its edit, with it: for the version it was offered for.
    fn resolve_code_action(&mut self, action: lsp::CodeAction) -> Result<lsp::CodeAction, Failure> {
        let Some((uri, version)) = fixes::fix_all_target(&action) else {
            return Ok(action);
        };
        if self.document(&uri)?.version != version {
            return Err(Failure(
                ErrorCode::ContentModified,
                "the document changed since the fix was offered".to_string(),
            ));
        }
        let range = lsp::Range::default();
        self.with_fix_request(&uri, range, None, |r| fixes::resolve_fix_all(r, action))
    }

    /// The one command, [`fixes::SELECT`]: the client is asked to show the selection.
    fn execute_command(&mut self, p: lsp::ExecuteCommandParams) -> Result<Value, Failure> {
        let show = fixes::select(&p).map_err(|why| Failure(ErrorCode::InvalidParams, why))?;
        self.sent += 1;
        let id = RequestId::from(format!("tml-{}", self.sent));
        let method = <lsp::request::ShowDocument as lsp::request::Request>::METHOD;
        send(&self.connection, Request::new(id, method.to_string(), show));
        Ok(Value::Null)
    }

    /// `f` of the code-action request on the document `uri`, checked first if a check is due.
    fn with_fix_request<T>(
        &mut self,
        uri: &lsp::Uri,
        range: lsp::Range,
        only: Option<&[lsp::CodeActionKind]>,
        f: impl FnOnce(&fixes::Request) -> T,
    ) -> Result<T, Failure> {
        let key = uri.as_str().to_string();
        if self.document(uri)?.due.is_some() {
            self.check(&key);
        }
        let setup = match self.document(uri)?.setup.clone() {
            Some(setup) => setup,
            None => self.setups.for_mission(uri::to_path(uri).as_deref()),
        };
        let doc = self.document(uri)?;
        let request = fixes::Request {
            uri: &doc.uri,
            version: doc.version,
            text: &doc.text,
            encoding: self.encoding,
            diagnostics: &doc.diagnostics,
            setup: &setup,
            levels: &self.levels,
            client: self.fix_client,
            range: doc.text.span(range, self.encoding),
            only,
            fix_all: &doc.fix_all,
        };
        Ok(f(&request))
    }

    fn respond(&self, response: Response) {
        send(&self.connection, response);
    }

    fn notify<N: lsp::notification::Notification>(&self, params: N::Params)
    where
        N::Params: Serialize,
    {
        send(
            &self.connection,
            Notification::new(N::METHOD.to_string(), params),
        );
    }

    fn log(&self, typ: lsp::MessageType, message: String) {
        self.notify::<lsp::notification::LogMessage>(lsp::LogMessageParams { typ, message });
    }

    fn show(&self, typ: lsp::MessageType, message: String) {
        self.notify::<lsp::notification::ShowMessage>(lsp::ShowMessageParams { typ, message });
    }
}

/// Whether a document opened is a mission. Clients attach the server by file type; the project,
/// profile and world files are TOML and get their problems through the missions that use them.
fn is_mission(uri: &lsp::Uri, language: &str) -> bool {
    language != "toml" && !uri.as_str().ends_with(".toml")
}

fn json(value: impl Serialize) -> Result<String, Failure> {
    serde_json::to_string(&value).map_err(|e| Failure(ErrorCode::InternalError, e.to_string()))
}

fn not_open(uri: &lsp::Uri) -> Failure {
    Failure(
        ErrorCode::InvalidParams,
        format!("`{}` is not open", uri.as_str()),
    )
}
