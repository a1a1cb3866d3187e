-- SPDX-License-Identifier: MIT
-- ctex in LÖVE 11: a playable character from a .ctex asset, through LuaJIT's FFI over libctex.so.
--
--   love samples/love SPRITE.ctex [--lib PATH/libctex.so] [--ticks N --screenshot OUT.png]
--                                 [--keys SCRIPT] [--seed N]
--
-- Arrow keys walk (left/right), holding shift runs, space jumps, nothing pressed goes back to
-- idle, which plays without end by random jumps (ctex_player_wander over the Idle clip). Escape
-- quits. samples/love/README.md has the key script format and what is printed.
local ffi = require("ffi")

-- The subset of include/ctex/ctex.h this sample uses. Keep in sync with ctex.h: struct layouts
-- are checked against the sizes tests/runtime/c_api_test.c pins (see CheckLayout below). Enums
-- are int32_t-sized, so they are declared as int32_t here.
ffi.cdef [[
typedef int32_t ctex_status;
typedef struct ctex_asset ctex_asset;
typedef struct ctex_player ctex_player;

typedef struct ctex_frame_info {
  int32_t clip, index_in_clip, source_file, subimage, source_width, source_height;
  float centroid_x, centroid_y, velocity_x, velocity_y, pixel_volume;
  int32_t bounds_x0, bounds_y0, bounds_x1, bounds_y1;
  float anchor_x, anchor_y;
  int32_t made;
} ctex_frame_info;

typedef struct ctex_clip_info {
  const char* name;
  const char* origin;
  int32_t first_frame, frame_count;
  float fps;
  int32_t loops;
  float draw_scale;
} ctex_clip_info;

typedef struct ctex_atlas_info {
  int32_t page_count, padding, extrude, premultiplied, power_of_two, max_page_size;
} ctex_atlas_info;

typedef struct ctex_atlas_page {
  const char* name;
  int32_t width, height;
  const void* png;
  uint64_t png_size;
} ctex_atlas_page;

typedef struct ctex_sprite_rect {
  int32_t page, x, y, width, height, trim_x, trim_y, source_width, source_height;
  float u0, v0, u1, v1, origin_x, origin_y;
} ctex_sprite_rect;

typedef struct ctex_event {
  int32_t type, frame, previous_frame;
  float cost;
  int32_t quality, target;
  uint32_t request;
  int32_t clip, event;
  const char* event_name;
} ctex_event;

typedef struct ctex_sprite_state {
  int32_t frame, clip, source_file, subimage;
  float anchor_x, anchor_y, offset_x, offset_y, scale, root_delta_x, root_delta_y;
  int32_t travelling, deadline_missed, blend_from_frame, blend_from_source_file,
      blend_from_subimage;
  float blend_from_anchor_x, blend_from_anchor_y, blend_from_offset_x, blend_from_offset_y,
      blend_from_scale, blend_weight, position_x, position_y, blend_from_position_x,
      blend_from_position_y;
} ctex_sprite_state;

typedef struct ctex_wander_options {
  uint64_t seed;
  float sigma_scale, future_discount;
  int32_t no_repeat, min_jump;
} ctex_wander_options;

const char* ctex_status_name(ctex_status status);
const char* ctex_version(void);
uint32_t ctex_format_version(void);
ctex_status ctex_asset_open_file(const char* path, int verification, ctex_asset** out,
                                 const char** message);
void ctex_asset_close(ctex_asset* asset);
int32_t ctex_asset_frame_count(const ctex_asset* asset);
int32_t ctex_asset_made_frame_count(const ctex_asset* asset);
int32_t ctex_asset_clip_count(const ctex_asset* asset);
ctex_status ctex_asset_frame(const ctex_asset* asset, int32_t frame, ctex_frame_info* out);
ctex_status ctex_asset_clip(const ctex_asset* asset, int32_t clip, ctex_clip_info* out);
int32_t ctex_asset_find_clip(const ctex_asset* asset, const char* name);
ctex_status ctex_asset_atlas(const ctex_asset* asset, ctex_atlas_info* out);
ctex_status ctex_asset_atlas_page(const ctex_asset* asset, int32_t page, ctex_atlas_page* out);
ctex_status ctex_asset_sprite(const ctex_asset* asset, int32_t frame, ctex_sprite_rect* out);
ctex_status ctex_player_create(const ctex_asset* asset, const void* options, ctex_player** out);
void ctex_player_destroy(ctex_player* player);
ctex_status ctex_player_play(ctex_player* player, int32_t frame);
ctex_status ctex_player_goto(ctex_player* player, int32_t target, uint32_t* request);
ctex_status ctex_player_goto_clip(ctex_player* player, int32_t clip, uint32_t* request);
ctex_status ctex_player_set_arrival_mode(ctex_player* player, int32_t mode);
ctex_status ctex_player_update(ctex_player* player, float seconds, ctex_sprite_state* state);
size_t ctex_player_poll_events(ctex_player* player, ctex_event* out, size_t capacity);
ctex_status ctex_player_set_speed(ctex_player* player, float speed);
void ctex_wander_options_default(ctex_wander_options* options);
ctex_status ctex_player_wander(ctex_player* player, int32_t clip,
                               const ctex_wander_options* options, uint32_t* request);
]]

local CTEX_OK = 0
local EVENT_NAMES = {
  [0] = "frame_changed", "transition", "abrupt_transition", "arrived", "clip_looped",
  "clip_ended", "frame_event",
}

local app = {}

local function fail(message)
  io.stderr:write("ctex love sample: ", message, "\n")
  io.stderr:flush()
  love.event.quit(1)
  app.failed = true
end

local function log(fmt, ...)
  io.stdout:write(string.format(fmt, ...), "\n")
  io.stdout:flush()
end

-- The struct sizes of ctex.h on 64-bit platforms (pinned by tests/runtime/c_api_test.c): a
-- mismatch means this cdef no longer mirrors the header.
local function CheckLayout()
  local sizes = {
    ctex_frame_info = 72, ctex_clip_info = 40, ctex_atlas_info = 24, ctex_atlas_page = 32,
    ctex_sprite_rect = 60, ctex_event = 48, ctex_sprite_state = 104, ctex_wander_options = 24,
  }
  if ffi.abi("64bit") then
    for name, size in pairs(sizes) do
      if ffi.sizeof(name) ~= size then
        return string.format("%s is %d bytes here, %d in ctex.h", name, ffi.sizeof(name), size)
      end
    end
  end
  return nil
end

local function ParseArgs(args)
  local o = { ticks = nil, seed = 1 }
  local i = 1
  while i <= #args do
    local a = args[i]
    local function value()
      i = i + 1
      if args[i] == nil then error(a .. " needs a value") end
      return args[i]
    end
    if a == "--lib" then
      o.lib = value()
    elseif a == "--ticks" then
      o.ticks = tonumber(value())
    elseif a == "--screenshot" then
      o.screenshot = value()
    elseif a == "--keys" then
      o.keys = value()
    elseif a == "--seed" then
      o.seed = tonumber(value())
    elseif a:sub(1, 2) == "--" then
      error("unknown option " .. a)
    elseif not o.asset then
      o.asset = a
    else
      error("one asset only: " .. a)
    end
    i = i + 1
  end
  if not o.asset then error("usage: love samples/love SPRITE.ctex [--lib PATH/libctex.so] " ..
                            "[--ticks N --screenshot OUT.png] [--keys SCRIPT] [--seed N]") end
  if o.screenshot and not o.ticks then error("--screenshot needs --ticks N") end
  return o
end

-- The key script: one "TICK KEY down|up" per line ('#' starts a comment), ticks ascending.
local function ReadKeys(path)
  local f, err = io.open(path, "r")
  if not f then error("cannot read the key script: " .. tostring(err)) end
  local script, n = {}, 0
  for line in f:lines() do
    n = n + 1
    line = line:gsub("#.*", "")
    if line:match("%S") then
      local tick, key, what = line:match("^%s*(%d+)%s+(%S+)%s+(%S+)%s*$")
      if not tick or (what ~= "down" and what ~= "up") then
        f:close()
        error(string.format("%s:%d: expected \"TICK KEY down|up\"", path, n))
      end
      script[#script + 1] = { tick = tonumber(tick), key = key, down = what == "down" }
    end
  end
  f:close()
  return script
end

local function LoadLibrary(path)
  local candidates = {}
  if path then candidates[#candidates + 1] = path end
  if os.getenv("CTEX_LIB") then candidates[#candidates + 1] = os.getenv("CTEX_LIB") end
  candidates[#candidates + 1] = "ctex"  -- installed: libctex.so on the library path
  local errors = {}
  for _, c in ipairs(candidates) do
    local ok, lib = pcall(ffi.load, c)
    if ok then return lib end
    errors[#errors + 1] = tostring(lib)
  end
  error("cannot load libctex.so (give --lib PATH): " .. table.concat(errors, "; "))
end

local function ReadFile(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local data = f:read("*a")
  f:close()
  return data
end

-- Clip lookup by name: exact, then case-insensitive ("Walk" or "walk").
local function FindClip(names)
  for _, name in ipairs(names) do
    local c = app.ctex.ctex_asset_find_clip(app.asset, name)
    if c >= 0 then return c end
    for i = 0, app.clip_count - 1 do
      if app.clips[i].name:lower() == name:lower() then return i end
    end
  end
  return -1
end

local function Check(status, what)
  if status ~= CTEX_OK then
    error(what .. ": " .. ffi.string(app.ctex.ctex_status_name(status)))
  end
end

function love.load(args)
  local ok, err = pcall(function()
    app.options = ParseArgs(args)
    local layout = CheckLayout()
    if layout then error("ffi.cdef out of date: " .. layout) end
    app.ctex = LoadLibrary(app.options.lib)
    local C = app.ctex
    if C.ctex_format_version() ~= 6 then
      error("libctex reads format " .. C.ctex_format_version() .. ", this sample knows 6")
    end
    app.script = app.options.keys and ReadKeys(app.options.keys) or {}
    app.script_pos = 1

    local out, message = ffi.new("ctex_asset*[1]"), ffi.new("const char*[1]")
    local status = C.ctex_asset_open_file(app.options.asset, 0, out, message)
    if status ~= CTEX_OK then
      error(app.options.asset .. ": " .. ffi.string(message[0]))
    end
    app.asset = out[0]
    -- Drawn frames 0 .. N-1, then the made frames (inbetweens the bake drew) N .. N+M-1, which
    -- the player shows inside the steps they were made for. Made frames are only in the atlas.
    app.frame_count = C.ctex_asset_frame_count(app.asset)
    app.made_count = C.ctex_asset_made_frame_count(app.asset)
    app.shown_count = app.frame_count + app.made_count
    app.clip_count = C.ctex_asset_clip_count(app.asset)
    app.clips = {}
    for c = 0, app.clip_count - 1 do
      local info = ffi.new("ctex_clip_info")
      Check(C.ctex_asset_clip(app.asset, c, info), "clip")
      app.clips[c] = { name = ffi.string(info.name), first = info.first_frame,
                       count = info.frame_count, loops = info.loops ~= 0 }
    end

    -- Atlas pages: embedded, or files beside the asset (read with io, since love.filesystem
    -- cannot read outside its sandbox).
    local atlas = ffi.new("ctex_atlas_info")
    Check(C.ctex_asset_atlas(app.asset, atlas), "atlas")
    if atlas.page_count == 0 then
      -- (The bake refuses --inbetweens without an atlas: made frames always have one.)
      error(app.options.asset .. " has no atlas pages: rebake it with ctex-bake bake")
    end
    app.premultiplied = atlas.premultiplied ~= 0
    local folder = app.options.asset:match("^(.*)/[^/]*$") or "."
    app.pages = {}
    for p = 0, atlas.page_count - 1 do
      local page = ffi.new("ctex_atlas_page")
      Check(C.ctex_asset_atlas_page(app.asset, p, page), "atlas page")
      local name = ffi.string(page.name)
      local bytes
      if page.png ~= nil then
        bytes = ffi.string(page.png, tonumber(page.png_size))
      else
        bytes = ReadFile(folder .. "/" .. name)
        if not bytes then error("cannot read the atlas page " .. folder .. "/" .. name) end
      end
      local data = love.image.newImageData(love.filesystem.newFileData(bytes, name))
      local image = love.graphics.newImage(data)
      image:setFilter("linear", "linear")  -- the pages are padded and extruded
      app.pages[p] = image
    end

    -- One quad per frame, drawn and made, and the reference point R: the mean anchor (origin +
    -- trim) over every drawn frame, where each clip's aligned anchors rest (Asset::ClipShift).
    app.sprites, app.quads = {}, {}
    local rx, ry, tall = 0, 0, 0
    local info = ffi.new("ctex_frame_info")
    for f = 0, app.shown_count - 1 do
      local r = ffi.new("ctex_sprite_rect")
      Check(C.ctex_asset_sprite(app.asset, f, r), "sprite")
      app.sprites[f] = r
      local image = app.pages[r.page]
      app.quads[f] = love.graphics.newQuad(r.x, r.y, r.width, r.height, image:getWidth(),
                                           image:getHeight())
      if f < app.frame_count then
        rx = rx + r.origin_x + r.trim_x
        ry = ry + r.origin_y + r.trim_y
        tall = math.max(tall, r.origin_y)  -- how far the sprite reaches above its anchor
      else
        -- ctex_frame_info.made is the field format 6 appended: read back, it checks the cdef.
        Check(C.ctex_asset_frame(app.asset, f, info), "frame")
        if info.made ~= 1 or info.source_file ~= -1 then
          error(string.format("frame %d: made %d, source file %d: ffi.cdef out of date", f,
                              info.made, info.source_file))
        end
      end
    end
    app.ref_x, app.ref_y = rx / app.frame_count, ry / app.frame_count
    -- The character about half the window's height.
    app.zoom = math.max(0.2, math.min(3.0, 0.45 * love.graphics.getHeight() / math.max(tall, 1)))

    app.clip_of = {
      idle = FindClip({ "Idle", "Stand", "Wave" }),
      walk = FindClip({ "Walk" }),
      run = FindClip({ "Run" }),
      jump = FindClip({ "Jump" }),
    }
    if app.clip_of.idle < 0 then app.clip_of.idle = 0 end
    if app.clip_of.walk < 0 then error("the asset has no Walk clip") end

    local player = ffi.new("ctex_player*[1]")
    Check(C.ctex_player_create(app.asset, nil, player), "player")
    app.player = ffi.gc(player[0], C.ctex_player_destroy)
    Check(C.ctex_player_play(app.player, app.clips[app.clip_of.idle].first), "play")
    app.state = ffi.new("ctex_sprite_state")
    app.events = ffi.new("ctex_event[16]")
    app.wander = ffi.new("ctex_wander_options")
    C.ctex_wander_options_default(app.wander)
    app.wander.seed = app.options.seed or 1

    app.tick = 0
    app.keys = {}
    app.mode = nil
    app.facing = 1
    app.x = love.graphics.getWidth() * 0.5
    app.ground = love.graphics.getHeight() * 0.8
    log("ctex %s, %s: %d frames in %d clips, %d atlas pages%s", ffi.string(C.ctex_version()),
        app.options.asset, app.frame_count, app.clip_count, atlas.page_count,
        app.made_count > 0 and string.format(", %d made frames", app.made_count) or "")
    for _, name in ipairs({ "idle", "walk", "run", "jump" }) do
      local c = app.clip_of[name]
      log("clip %s = %s", name, c >= 0 and app.clips[c].name or "(none: walk, faster)")
    end
  end)
  if not ok then fail(tostring(err)) end
end

-- The frame on screen as the log and the HUD name it: "clip:index", or "made:K" for made frame
-- N + K (an inbetween: in no clip; the state's clip is that of the frame its step leaves).
local function FrameLabel(s)
  if s.frame >= app.frame_count then return string.format("made:%d", s.frame - app.frame_count) end
  local clip = app.clips[s.clip]
  return string.format("%s:%d", clip.name, s.frame - clip.first)
end

local function Held(key)
  if app.options.keys then return app.keys[key] == true end
  return love.keyboard.isDown(key)
end

-- What the keys ask for: idle, walk, run or jump (a jump plays once, then the keys decide).
local function Wanted()
  local left, right = Held("left"), Held("right")
  local shift = Held("lshift") or Held("rshift")
  if app.jump_pending then
    app.jump_pending = false
    if app.clip_of.jump >= 0 then return "jump" end
  end
  if app.mode == "jump" and not app.jump_done then return "jump" end
  if left ~= right then
    app.facing = left and -1 or 1
    return shift and "run" or "walk"
  end
  return "idle"
end

local ARRIVAL_LOOP_CLIP, ARRIVAL_PLAY_ON = 1, 2

local function Enter(mode)
  local C = app.ctex
  local status
  app.mode_clip = -1
  if mode == "idle" then
    -- Endless variation inside the Idle clip (Video Textures' random jumps).
    C.ctex_player_set_speed(app.player, 1.0)
    status = C.ctex_player_wander(app.player, app.clip_of.idle, app.wander, nil)
  elseif mode == "jump" then
    -- A jump plays from its first frame to its last, then holds there (CLIP_ENDED).
    C.ctex_player_set_speed(app.player, 1.0)
    C.ctex_player_set_arrival_mode(app.player, ARRIVAL_PLAY_ON)
    status = C.ctex_player_goto(app.player, app.clips[app.clip_of.jump].first, nil)
  else
    -- Travel to the clip as to a state: it enters at its cheapest frame and loops when the clip
    -- is a cycle. A clip baked as not looping plays to its end; Step then starts it over.
    local clip = app.clip_of[mode]
    local speed = 1.0
    if mode == "run" and clip < 0 then clip, speed = app.clip_of.walk, 1.6 end
    C.ctex_player_set_speed(app.player, speed)
    status = C.ctex_player_goto_clip(app.player, clip, nil)
    app.mode_clip = clip
  end
  if status ~= CTEX_OK then
    log("tick %d cannot enter %s: %s", app.tick, mode, ffi.string(C.ctex_status_name(status)))
    return
  end
  if mode == "jump" then app.jump_done = false end
  app.mode = mode
  log("tick %d mode %s facing %s", app.tick, mode, app.facing < 0 and "left" or "right")
end

local function Step(dt)
  local C = app.ctex
  -- The key script's changes for this tick.
  while app.script[app.script_pos] and app.script[app.script_pos].tick <= app.tick do
    local k = app.script[app.script_pos]
    app.keys[k.key] = k.down
    if k.key == "space" and k.down then app.jump_pending = true end
    app.script_pos = app.script_pos + 1
  end
  local wanted = Wanted()
  if wanted ~= app.mode then Enter(wanted) end

  -- A fresh struct each tick, compared with the last one: reading one struct's fields before
  -- and after the C call that rewrites it lost frame changes once LuaJIT 2.1.0-beta3 compiled
  -- this loop (never with jit.off()).
  local previous = app.state
  app.state = ffi.new("ctex_sprite_state")
  Check(C.ctex_player_update(app.player, dt, app.state), "update")
  while true do
    local n = tonumber(C.ctex_player_poll_events(app.player, app.events, 16))
    if n == 0 then break end
    for i = 0, n - 1 do
      local e = app.events[i]
      if e.type == 5 then  -- CLIP_ENDED
        if app.mode == "jump" then
          app.jump_done = true  -- landed
        elseif app.mode_clip >= 0 and e.clip == app.mode_clip then
          -- A walk not baked as a cycle: from its first frame again, looping from there on.
          C.ctex_player_set_arrival_mode(app.player, ARRIVAL_LOOP_CLIP)
          C.ctex_player_goto(app.player, app.clips[e.clip].first, nil)
        end
      end
      if e.type ~= 0 then
        log("tick %d event %s %d->%d", app.tick, EVENT_NAMES[e.type] or tostring(e.type),
            e.previous_frame, e.frame)
      end
    end
  end
  local s = app.state
  if s.frame ~= previous.frame or s.clip ~= previous.clip then
    log("tick %d clip %s frame %s", app.tick, app.clips[s.clip].name, FrameLabel(s))
  end
  -- The game object moves; the drawn motion stays in the sprite (root motion in place).
  local pace = ({ walk = 120, run = 260 })[app.mode] or 0
  local w = love.graphics.getWidth()
  app.x = math.max(0.2 * w, math.min(0.8 * w, app.x + app.facing * pace * dt))
end

function love.update(dt)
  if app.failed then return end
  local ok, err = pcall(function()
    if app.options.ticks then dt = 1 / 60 end  -- fixed steps: the same run every time
    Step(dt)
    app.tick = app.tick + 1
    if app.options.ticks and app.tick >= app.options.ticks and not app.capturing then
      app.capturing = true
      if app.options.screenshot then
        love.graphics.captureScreenshot(function(data)
          local png = data:encode("png")
          local f = io.open(app.options.screenshot, "wb")
          if not f then
            fail("cannot write " .. app.options.screenshot)
            return
          end
          f:write(png:getString())
          f:close()
          log("screenshot %s %dx%d", app.options.screenshot, data:getWidth(), data:getHeight())
          love.event.quit(0)
        end)
      else
        love.event.quit(0)
      end
    end
  end)
  if not ok then fail(tostring(err)) end
end

function love.keypressed(key)
  if key == "escape" then love.event.quit(0) end
  if key == "space" and not (app.options and app.options.keys) then app.jump_pending = true end
end

-- One frame as one quad: top-left = position - scale * origin, size = scale * (width, height)
-- (include/ctex/asset.h, SpriteRect), in the object's source pixels; the object is at (app.x,
-- ground) with R on it, mirrored when facing left.
local function DrawFrame(frame, px, py, scale, alpha)
  local r = app.sprites[frame]
  local left = px - scale * r.origin_x - app.ref_x
  local top = py - scale * r.origin_y - app.ref_y
  local z, flip = app.zoom, app.facing
  if app.premultiplied then
    love.graphics.setColor(alpha, alpha, alpha, alpha)
  else
    love.graphics.setColor(1, 1, 1, alpha)
  end
  love.graphics.draw(app.pages[r.page], app.quads[frame], app.x + flip * z * left,
                     app.ground + z * top, 0, flip * z * scale, z * scale)
end

function love.draw()
  love.graphics.clear(0.16, 0.18, 0.22, 1)
  if app.failed or not app.state or app.state.frame < 0 then return end
  local s = app.state
  local hud = not app.options.ticks
  if hud then
    love.graphics.setColor(0.3, 0.34, 0.4, 1)
    love.graphics.line(0, app.ground, love.graphics.getWidth(), app.ground)
  end
  love.graphics.setBlendMode("alpha", app.premultiplied and "premultiplied" or "alphamultiply")
  DrawFrame(s.frame, s.position_x, s.position_y, s.scale, 1)
  -- Crossfade hint: the from-frame over the frame with alpha blend_weight.
  if s.blend_weight > 0 and s.blend_from_frame >= 0 then
    DrawFrame(s.blend_from_frame, s.blend_from_position_x, s.blend_from_position_y,
              s.blend_from_scale, s.blend_weight)
  end
  love.graphics.setBlendMode("alpha")
  if hud then
    love.graphics.setColor(0.85, 0.87, 0.9, 1)
    love.graphics.print(string.format(
        "%s  %s  %s\narrows walk, shift runs, space jumps, nothing: idle (wander)",
        app.mode or "", FrameLabel(s), s.blend_weight > 0 and "crossfade" or ""), 12, 12)
  end
end
