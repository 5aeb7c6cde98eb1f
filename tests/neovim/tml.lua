-- TML missions in Neovim 0.7 and later: `tmlc lsp` attached to the XML files whose root element
-- is <mission>, one server per project (the folder of the nearest tml.toml, else the file's own).
-- The filetype stays `xml`, so XML highlighting and indenting keep working.
--
-- Use: copy this file to ~/.config/nvim/lua/tml.lua and put in init.lua
--     require("tml").setup({ cmd = { "tmlc", "lsp" } })
-- Options: `cmd` (default { "tmlc", "lsp" }), `profile` (the `tml.profile` setting: a profile
-- used where no tml.toml names one), `client` (more fields for vim.lsp.start_client).
-- docs/editors.md describes the other editors; tests/editor_neovim.rs runs this very file.

local M = {}

-- The name of the buffer's first element, past a byte order mark, the XML declaration,
-- comments, a DOCTYPE and white space; nil when there is none yet.
function M.root_element(bufnr)
  local head = table.concat(vim.api.nvim_buf_get_lines(bufnr, 0, 100, false), "\n")
  head = head:gsub("^\239\187\191", ""):gsub("<!%-%-.-%-%->", ""):gsub("<[?!][^>]*>", "")
  return head:match("^%s*<([%w_:.-]+)")
end

-- The folder of the nearest tml.toml at or above `dir`, or nil.
local function project_of(dir)
  while true do
    if vim.loop.fs_stat(dir .. "/tml.toml") then
      return dir
    end
    local parent = vim.fn.fnamemodify(dir, ":h")
    if parent == dir then
      return nil
    end
    dir = parent
  end
end

function M.root_dir(bufnr)
  local dir = vim.fn.fnamemodify(vim.api.nvim_buf_get_name(bufnr), ":p:h")
  return project_of(dir) or dir
end

local clients = {} -- root directory -> client id

-- Attaches the buffer to its project's server (started on first use) if it is a mission.
function M.attach(bufnr, opts)
  opts = opts or M.options or {}
  bufnr = (bufnr == nil or bufnr == 0) and vim.api.nvim_get_current_buf() or bufnr
  if M.root_element(bufnr) ~= "mission" then
    return nil
  end
  local root = M.root_dir(bufnr)
  local id = clients[root]
  if not id or not vim.lsp.get_client_by_id(id) then
    local config = vim.tbl_extend("force", {
      name = "tmlc",
      cmd = opts.cmd or { "tmlc", "lsp" },
      root_dir = root,
      init_options = opts.profile and { profile = opts.profile } or nil,
    }, opts.client or {})
    id = vim.lsp.start_client(config)
    if not id then
      return nil
    end
    clients[root] = id
  end
  vim.lsp.buf_attach_client(bufnr, id)
  -- <C-x><C-o> completes from the server (instead of the XML filetype's tag completion).
  vim.bo[bufnr].omnifunc = "v:lua.vim.lsp.omnifunc"
  return id
end

function M.setup(opts)
  M.options = opts or {}
  local group = vim.api.nvim_create_augroup("tml", { clear = true })
  vim.api.nvim_create_autocmd("FileType", {
    group = group,
    pattern = "xml",
    callback = function(args)
      M.attach(args.buf, M.options)
    end,
  })
  -- For a mission typed into a new file: attach once it has its root element.
  vim.api.nvim_create_user_command("TmlAttach", function()
    M.attach(0, M.options)
  end, {})
end

return M
