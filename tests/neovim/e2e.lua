-- The Neovim side of tests/editor_neovim.rs: a headless Neovim (0.7 or later) with the setup of
-- tests/neovim/tml.lua opens each mission, waits for the server's diagnostics, asks for code
-- actions at the diagnostics to fix, applies the preferred quick fix, waits for the new
-- diagnostics and writes the file; then makes the case's requests, and renames what is at the
-- case's position with vim.lsp.buf.rename, as a user does, and writes the file again. It judges
-- nothing: everything it sees goes to a JSON file for
-- the Rust test to check, and it quits with :qa! (done) or :cq (it could not go on).
--
-- Input: $TML_NVIM_SPEC, a JSON file:
--   { "setup": "…/tml.lua", "cmd": ["…/tmlc", "lsp"], "result": "…/result.json",
--     "timeout_ms": 20000, "quiet_ms": 100,
--     "cases": [ { "file": "…", "fixes": ["TML0113", …],
--                  "requests": [ { "name": "hover", "method": "textDocument/hover",
--                                  "position": { "line": 3, "character": 20 },
--                                  "context": null } ],
--                  "rename": { "position": { "line": 36, "character": 15 }, "new_name": "…" } } ],
--     "not_missions": ["…"] }

local started = vim.loop.hrtime()
local spec = vim.json.decode(table.concat(vim.fn.readfile(os.getenv("TML_NVIM_SPEC")), "\n"))
local result = { cases = {}, not_missions = {}, log = {} }

local function log(message)
  local ms = (vim.loop.hrtime() - started) / 1e6
  table.insert(result.log, string.format("%6.0f ms  %s", ms, message))
end

local function finish(err)
  result.error = err
  result.elapsed_ms = (vim.loop.hrtime() - started) / 1e6
  vim.fn.writefile({ vim.json.encode(result) }, spec.result)
  vim.cmd(err and "cq" or "qa!")
end

-- A failure of the run itself (not of the server's answers, which the Rust side judges).
local Abort = {}
local function abort(message)
  error(setmetatable({ message = message }, Abort), 0)
end

local exits = {}
local stopping = false

local function wait(what, condition, timeout)
  local exited
  local function done()
    if not stopping and next(exits) then
      exited = true
      return true
    end
    return condition()
  end
  local ok = vim.wait(timeout or spec.timeout_ms, done, 10)
  if exited then
    local id, exit = next(exits)
    abort(string.format("the server (client %d) exited with code %d, signal %d while waiting for %s",
      id, exit.code, exit.signal, what))
  end
  if not ok then
    abort("timed out after " .. (timeout or spec.timeout_ms) .. " ms waiting for " .. what)
  end
end

-- Every publishDiagnostics, by file name (URIs decoded, so equivalent spellings agree).
local published = {} -- fname -> { count, at (ns), version, diagnostics, uri }
local function on_publish(err, params, ctx, config)
  local fname = vim.uri_to_fname(params.uri)
  local entry = published[fname] or { count = 0 }
  entry.count = entry.count + 1
  entry.at = vim.loop.hrtime()
  entry.version = params.version
  entry.uri = params.uri
  entry.diagnostics = params.diagnostics
  published[fname] = entry
  log(string.format("publish %s version %s: %d", vim.fn.fnamemodify(fname, ":t"),
    tostring(params.version), #params.diagnostics))
  return vim.lsp.handlers["textDocument/publishDiagnostics"](err, params, ctx, config)
end

local tml = dofile(spec.setup)
tml.setup({
  cmd = spec.cmd,
  client = {
    handlers = { ["textDocument/publishDiagnostics"] = on_publish },
    flags = { debounce_text_changes = 20 },
    on_exit = function(code, signal, client_id)
      exits[client_id] = { code = code, signal = signal }
    end,
  },
})
vim.cmd("filetype on")

-- The client each buffer was attached to (buf_get_clients knows only initialized ones).
local attached = {}
local attach = tml.attach
tml.attach = function(bufnr, opts)
  local id = attach(bufnr, opts)
  attached[bufnr] = id
  return id
end

-- (Written for 0.7; later versions keep these calls. 0.11 renamed a response's `error` to `err`.)
local function client_of(bufnr)
  return attached[bufnr] and vim.lsp.get_client_by_id(attached[bufnr])
end

local function supports(client, method)
  if vim.fn.has("nvim-0.11") == 1 then
    return client:supports_method(method)
  end
  return client.supports_method(method)
end

-- Waits for the diagnostics of the buffer's current version: a publish that names this version
-- (or, from a server that sends no version, any publish after `count_before`), followed by a
-- quiet spell without another one, so that a later publish for the same version is not missed.
local function settled_diagnostics(bufnr, count_before)
  local fname = vim.api.nvim_buf_get_name(bufnr)
  local versions = vim.lsp.util.buf_versions
  local version = versions and versions[bufnr] or vim.b[bufnr].changedtick
  local what = "diagnostics of " .. vim.fn.fnamemodify(fname, ":t") .. " version " .. tostring(version)
  wait(what, function()
    local p = published[fname]
    if not p or p.count <= count_before then
      return false
    end
    if p.version ~= nil and p.version ~= version then
      return false
    end
    return (vim.loop.hrtime() - p.at) / 1e6 >= spec.quiet_ms
  end)
  local p = published[fname]
  local step = { version_sent = version, version_published = p.version, uri = p.uri,
    lsp = p.diagnostics, vim = {} }
  for _, d in ipairs(vim.diagnostic.get(bufnr)) do
    table.insert(step.vim, { lnum = d.lnum, col = d.col, end_lnum = d.end_lnum, end_col = d.end_col,
      severity = d.severity, code = d.code, source = d.source, message = d.message })
  end
  return step
end

local function summary(action)
  local codes = {}
  for _, d in ipairs(action.diagnostics or {}) do
    table.insert(codes, d.code)
  end
  local uris = {}
  if action.edit and action.edit.changes then
    for uri, edits in pairs(action.edit.changes) do
      table.insert(uris, { uri = uri, fname = vim.uri_to_fname(uri), edits = #edits })
    end
  end
  return { title = action.title, kind = action.kind, isPreferred = action.isPreferred == true,
    diagnostics = codes, has_edit = action.edit ~= nil, document_changes = action.edit ~= nil
      and action.edit.documentChanges ~= nil, changes = uris, command = action.command }
end

-- Asks for the code actions at the first diagnostic with `code` and applies the preferred one.
local function fix(bufnr, client, code, record)
  local fname = vim.api.nvim_buf_get_name(bufnr)
  local target
  for _, d in ipairs(published[fname].diagnostics) do
    if d.code == code then
      target = d
      break
    end
  end
  if not target then
    record.missing = true
    return false
  end
  if not supports(client, "textDocument/codeAction") then
    record.error = "the server does not offer textDocument/codeAction"
    return false
  end
  local params = { textDocument = { uri = vim.uri_from_bufnr(bufnr) }, range = target.range,
    context = { diagnostics = { target } } }
  local responses, err =
    vim.lsp.buf_request_sync(bufnr, "textDocument/codeAction", params, spec.timeout_ms)
  if not responses then
    abort("textDocument/codeAction for " .. code .. ": " .. tostring(err))
  end
  local response = responses[client.id] or {}
  record.error = response.err or response.error
  record.actions = {}
  local chosen
  for _, action in ipairs(response.result or {}) do
    table.insert(record.actions, summary(action))
    local for_code = action.diagnostics == nil
    for _, d in ipairs(action.diagnostics or {}) do
      for_code = for_code or d.code == code
    end
    if not chosen and action.isPreferred and action.edit and for_code then
      chosen = action
    end
  end
  if not chosen then
    return false
  end
  record.applied = chosen.title
  local before = published[fname].count
  vim.lsp.util.apply_workspace_edit(chosen.edit, client.offset_encoding)
  record.after = settled_diagnostics(bufnr, before)
  return true
end

-- Requests made after the fixes, recorded raw: { name, method, position (0-based line, UTF-16) }.
local function requests(bufnr, client, list, record)
  local uri = vim.uri_from_bufnr(bufnr)
  for _, r in ipairs(list) do
    local answer = { name = r.name }
    record[r.name] = answer
    if not supports(client, r.method) then
      answer.error = "the server does not offer " .. r.method
    else
      local params = { textDocument = { uri = uri }, position = r.position }
      if r.context ~= vim.NIL then
        params.context = r.context
      end
      local responses, err = vim.lsp.buf_request_sync(bufnr, r.method, params, spec.timeout_ms)
      if not responses then
        abort(r.method .. ": " .. tostring(err))
      end
      local response = responses[client.id] or {}
      answer.result = response.result
      answer.error = response.err or response.error
    end
  end
end

-- Renames what is at `r.position` to `r.new_name` through vim.lsp.buf.rename (which asks
-- prepareRename first, then applies the workspace edit), waits for the edit and the diagnostics
-- of the new version, and writes the file.
local function rename(bufnr, client, r, record)
  if not supports(client, "textDocument/rename") then
    record.error = "the server does not offer textDocument/rename"
    return
  end
  local fname = vim.api.nvim_buf_get_name(bufnr)
  local tick = vim.api.nvim_buf_get_changedtick(bufnr)
  local before = published[fname].count
  vim.api.nvim_win_set_cursor(0, { r.position.line + 1, r.position.character })
  vim.lsp.buf.rename(r.new_name)
  wait("the rename's edit", function()
    return vim.api.nvim_buf_get_changedtick(bufnr) > tick
  end)
  record.after = settled_diagnostics(bufnr, before)
  vim.api.nvim_buf_call(bufnr, function()
    vim.cmd("silent write")
  end)
  record.written = true
end

local function run_case(case)
  local record = { file = case.file, steps = {}, fixes = {} }
  table.insert(result.cases, record)
  vim.cmd("edit " .. vim.fn.fnameescape(case.file))
  local bufnr = vim.api.nvim_get_current_buf()
  record.filetype = vim.bo[bufnr].filetype
  local client = client_of(bufnr)
  if not client then
    record.attached = false
    return
  end
  record.attached = true
  record.client = client.id
  wait("the server to initialize", function()
    return client.initialized
  end)
  record.offset_encoding = client.offset_encoding
  record.steps[1] = settled_diagnostics(bufnr, 0)
  for _, code in ipairs(case.fixes) do
    local f = { code = code }
    table.insert(record.fixes, f)
    if not fix(bufnr, client, code, f) then
      break
    end
  end
  vim.api.nvim_buf_call(bufnr, function()
    vim.cmd("silent write")
  end)
  record.written = true
  record.requests = {}
  requests(bufnr, client, case.requests or {}, record.requests)
  -- (A JSON null is vim.NIL, which is true.)
  if case.rename and case.rename ~= vim.NIL then
    record.rename = {}
    rename(bufnr, client, case.rename, record.rename)
  end
end

local ok, err = xpcall(function()
  for _, case in ipairs(spec.cases) do
    log("case " .. case.file)
    run_case(case)
  end
  for _, file in ipairs(spec.not_missions) do
    vim.cmd("edit " .. vim.fn.fnameescape(file))
    table.insert(result.not_missions, { file = file, filetype = vim.bo.filetype,
      attached = client_of(vim.api.nvim_get_current_buf()) ~= nil })
  end
  -- shutdown and exit: every server must end, and with status 0.
  local ids = {}
  for _, client in pairs((vim.lsp.get_clients or vim.lsp.get_active_clients)()) do
    table.insert(ids, client.id)
  end
  result.clients = #ids
  stopping = true
  vim.lsp.stop_client(ids)
  wait("the servers to exit after shutdown", function()
    for _, id in ipairs(ids) do
      if not exits[id] then
        return false
      end
    end
    return true
  end)
  result.exits = {}
  for _, id in ipairs(ids) do
    table.insert(result.exits, exits[id])
  end
end, function(e)
  if getmetatable(e) == Abort then
    return e.message
  end
  return debug.traceback(tostring(e), 2)
end)
finish(not ok and err or nil)
