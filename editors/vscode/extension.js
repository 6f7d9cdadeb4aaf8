// The client of the polesynth language server: starts `polesynth lsp` (stdio) for .spec files.
// Everything else (diagnostics, hover, completion, code lenses and their commands, formatting)
// comes from the server.
const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function serverOptions() {
  const settings = vscode.workspace.getConfiguration("polesynth.server");
  const command = settings.get("command") || "polesynth";
  const lib = settings.get("lib") || [];
  const args = ["lsp", ...lib.flatMap((directory) => ["--lib", directory])];
  return { command, args, transport: TransportKind.stdio };
}

function activate(context) {
  client = new LanguageClient("polesynth", "polesynth", serverOptions(), {
    documentSelector: [{ scheme: "file", language: "spec" }],
  });
  context.subscriptions.push(
    vscode.workspace.onDidChangeConfiguration(async (change) => {
      if (change.affectsConfiguration("polesynth.server") && client) {
        await client.stop();
        client = new LanguageClient("polesynth", "polesynth", serverOptions(), {
          documentSelector: [{ scheme: "file", language: "spec" }],
        });
        await client.start();
      }
    })
  );
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
