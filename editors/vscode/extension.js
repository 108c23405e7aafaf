// The VS Code client of `phd lsp`: starts the server over stdio for .phd
// files (diagnostics as you type, hover, formatting, symbols, definition,
// quick fixes). The binary is the `phd.server.path` setting, `phd` on PATH
// by default.
"use strict";
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration("phd").get("server.path", "phd");
  const server = { command, args: ["lsp"] };
  client = new LanguageClient(
    "phd",
    "phd language server",
    { run: server, debug: server },
    { documentSelector: [{ scheme: "file", language: "phd" }, { scheme: "untitled", language: "phd" }] }
  );
  context.subscriptions.push({ dispose: () => client && client.stop() });
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
