// TML missions in VS Code: runs `tmlc lsp` (docs/editors.md) for the documents of the `tml`
// language, and gives that language to the XML files whose root element is <mission>.
'use strict';

const path = require('path');
const vscode = require('vscode');
const { LanguageClient, DidChangeConfigurationNotification } = require('vscode-languageclient/node');

let client;
let output;
let tomlWatcher;

// The name of the first element, past a byte order mark, the XML declaration, processing
// instructions, comments, a DOCTYPE and white space; undefined when there is none yet.
function rootElement(text) {
  let i = text.charCodeAt(0) === 0xfeff ? 1 : 0;
  for (;;) {
    while (i < text.length && /\s/.test(text[i])) i++;
    let close;
    if (text.startsWith('<!--', i)) close = '-->';
    else if (text.startsWith('<?', i)) close = '?>';
    else if (text.startsWith('<!', i)) close = '>';
    else {
      const m = /^<([\w:.-]+)/.exec(text.slice(i, i + 200));
      return m ? m[1] : undefined;
    }
    const end = text.indexOf(close, i + 2);
    if (end < 0) return undefined;
    i = end + close.length;
  }
}

function isMission(document) {
  const head = document.getText(new vscode.Range(0, 0, Math.min(document.lineCount, 200), 0));
  return rootElement(head) === 'mission';
}

function detect(document) {
  if (document.languageId !== 'xml') return;
  if (!vscode.workspace.getConfiguration('tml').get('detectMissions', true)) return;
  if (isMission(document)) vscode.languages.setTextDocumentLanguage(document, 'tml');
}

function firstFolder() {
  const folders = vscode.workspace.workspaceFolders;
  return folders && folders.length > 0 ? folders[0].uri.fsPath : undefined;
}

// What the server reads as its settings: only the keys it knows (docs/editors.md).
function serverSettings() {
  const config = vscode.workspace.getConfiguration('tml');
  const settings = {};
  for (const key of ['profile', 'world']) {
    const value = config.get(key);
    if (typeof value === 'string' && value.trim() !== '') settings[key] = value.trim();
  }
  const levels = config.get('diagnostics.levels');
  if (levels && typeof levels === 'object' && Object.keys(levels).length > 0) {
    settings.diagnostics = { levels };
  }
  return settings;
}

function serverCommand() {
  const configured = vscode.workspace.getConfiguration('tml').get('serverPath', 'tmlc').trim() || 'tmlc';
  const folder = firstFolder();
  const relative = !path.isAbsolute(configured) && /[\\/]/.test(configured);
  return relative && folder ? path.join(folder, configured) : configured;
}

async function start() {
  const command = serverCommand();
  const executable = { command, args: ['lsp'] };
  client = new LanguageClient(
    'tml',
    'TML',
    { run: executable, debug: executable },
    {
      documentSelector: [
        { scheme: 'file', language: 'tml' },
        { scheme: 'untitled', language: 'tml' },
      ],
      initializationOptions: serverSettings(),
      // The server re-reads every profile, world and tml.toml when one of them changes on disk.
      synchronize: { fileEvents: tomlWatcher },
      outputChannel: output,
    },
  );
  try {
    await client.start();
  } catch (error) {
    const choice = await vscode.window.showErrorMessage(
      `TML: could not start \`${command} lsp\` (${error && error.message ? error.message : error}). ` +
        'Install tmlc (`cargo install --path .` in the tml repository) or set `tml.serverPath`.',
      'Open settings',
    );
    if (choice) vscode.commands.executeCommand('workbench.action.openSettings', 'tml.serverPath');
  }
}

async function stop() {
  if (!client) return;
  const running = client;
  client = undefined;
  try {
    await running.stop();
  } catch (_) {
    // It had not started.
  }
}

async function activate(context) {
  output = vscode.window.createOutputChannel('TML');
  tomlWatcher = vscode.workspace.createFileSystemWatcher('**/*.toml');
  context.subscriptions.push(
    output,
    tomlWatcher,
    vscode.workspace.onDidOpenTextDocument(detect),
    vscode.workspace.onDidSaveTextDocument(detect),
    vscode.commands.registerCommand('tml.restartServer', async () => {
      await stop();
      await start();
    }),
    vscode.workspace.onDidChangeConfiguration(async (event) => {
      if (!event.affectsConfiguration('tml')) return;
      if (event.affectsConfiguration('tml.serverPath')) {
        await stop();
        await start();
      } else if (client && client.isRunning()) {
        client.sendNotification(DidChangeConfigurationNotification.type, {
          settings: { tml: serverSettings() },
        });
      }
      if (event.affectsConfiguration('tml.detectMissions')) vscode.workspace.textDocuments.forEach(detect);
    }),
  );
  vscode.workspace.textDocuments.forEach(detect);
  await start();
}

function deactivate() {
  return stop();
}

module.exports = { activate, deactivate, rootElement };
