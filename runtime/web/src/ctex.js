// SPDX-License-Identifier: MIT
// ctex for the web: the ctex runtime compiled to WebAssembly (ctex_wasm.wasm, the same sources as
// libctex) behind a small JS API. This file only marshals: every verb is one call of the C API
// (include/ctex/ctex.h), and every rule (verification, paths, placement, events) is the runtime's.
//
//   import * as ctex from "ctex-web";
//   const asset = await ctex.load("hero.ctex");          // URL, file path (node) or bytes
//   const player = new ctex.Player(asset);
//   player.play(asset.findFrame("idle:0"));
//   player.gotoClip("Run");
//   const state = player.update(dt);                      // the same object every tick
//   for (const e of player.events()) console.log(e.type, e.frame);
//
// Frames [0, asset.frameCount) are the drawn ones (clips, names, paths, targets); an asset baked
// with inbetweens has asset.madeFrameCount made frames after them, which state.frame shows inside
// the steps they were made for: asset.sprite(state.frame) draws either from the atlas.
//
// Errors: a failed call throws (or load rejects with) a CtexError whose `status` is the runtime's
// status name ("corrupt asset", "not ready", ...), the same names ctex_status_name gives natively.
import createCtexWasm from "./ctex_wasm.mjs";

// ---- struct layouts of ctex.h on wasm32 (pointers are 4 bytes). Checked at start-up against
// ctex_web_layout (layout.c), which the compiler fills in: a drift fails init(), never misreads.
const FRAME_INFO = 72; // clip 0, index_in_clip 4, source_file 8, subimage 12, source w/h 16/20,
// centroid 24/28, velocity 32/36, pixel_volume 40, bounds 44..56, anchor 60/64, made 68
const CLIP_INFO = 28; // name 0, origin 4, first_frame 8, frame_count 12, fps 16, loops 20,
// draw_scale 24
const ATLAS_INFO = 24; // page_count 0, padding 4, extrude 8, premultiplied 12, pot 16, max 20
const ATLAS_PAGE = 24; // name 0, width 4, height 8, png 12, png_size 16 (uint64)
const SPRITE_RECT = 60; // page, x, y, width, height, trim_x, trim_y, source w/h, u0..v1, origin
const EVENT = 40; // type 0, frame 4, previous 8, cost 12, quality 16, target 20, request 24,
// clip 28, event 32, event_name 36
const SPRITE_STATE = 104; // 26 four-byte fields in ctex.h's order
const WANDER_OPTIONS = 24; // seed 0 (uint64), sigma_scale 8, future_discount 12, no_repeat 16,
// min_jump 20
const PLAYER_OPTIONS = 92; // resequence 0 (40 bytes), arrival 40, root_motion 44, speed 48,
// offset_half_life 52, scale_step 56, mix_time 60, transition_budget 64, max_targets 68,
// event_capacity 72, max_frames_per_update 76, callback 80, callback_user 84,
// goto_within_budget 88
const RESEQUENCE_OPTIONS = 40; // fill_skipped 0, fill_window 4, match_velocity 8,
// correct_scale 12, override_thresholds 16, good 20, abrupt 24, start offset 28/32, start_scale 36

// The order of layout.c's kLayout.
const LAYOUT = [
  FRAME_INFO, 0, 4, 24, 40, 56, 60, 68,
  CLIP_INFO, 0, 4, 8, 12, 16, 20, 24,
  ATLAS_INFO, 0, 12, 20,
  ATLAS_PAGE, 0, 4, 8, 12, 16,
  SPRITE_RECT, 0, 32, 36, 56,
  EVENT, 0, 12, 24, 28, 32, 36,
  SPRITE_STATE, 0, 16, 44, 52, 84, 100,
  WANDER_OPTIONS, 0, 8, 20,
  PLAYER_OPTIONS, 0, 40, 48, 60, 68, 80, 88,
  RESEQUENCE_OPTIONS, 4, 12, 20, 36,
];

/** Status names by code, as ctex_status_name gives them (filled from the wasm at init). */
const STATUS_NAMES = [];
const CTEX_OK = 0;
const CTEX_INVALID_ARGUMENT = 1;
const CTEX_IO_ERROR = 8;
const CTEX_OUT_OF_MEMORY = 9;
const CTEX_NOT_READY = 10;
const CTEX_NO_ATLAS = 12;
// The runtime's name of a status (before init, when the table is still empty, ctex.h's).
const FALLBACK_NAMES = {
  1: "invalid argument", 8: "i/o error", 9: "out of memory", 10: "not ready", 12: "no atlas",
};
function named(status) {
  return STATUS_NAMES[status] ?? FALLBACK_NAMES[status];
}

/** ctex_event_type's values, by name. */
export const EventType = Object.freeze({
  FRAME_CHANGED: "frame_changed",
  TRANSITION: "transition",
  ABRUPT_TRANSITION: "abrupt_transition",
  ARRIVED: "arrived",
  CLIP_LOOPED: "clip_looped",
  CLIP_ENDED: "clip_ended",
  FRAME_EVENT: "frame_event",
});
const EVENT_TYPE_NAMES = [
  "frame_changed", "transition", "abrupt_transition", "arrived", "clip_looped", "clip_ended",
  "frame_event",
];
const QUALITY_NAMES = ["good", "inspect", "abrupt"];
const ARRIVAL_MODES = { hold: 0, "loop-clip": 1, "play-on": 2 };
const ROOT_MOTIONS = { "in-place": 0, extract: 1 };
const VERIFICATIONS = { structure: 0, full: 1 };

/** The error every failed call throws: `status` is the runtime's status name. */
export class CtexError extends Error {
  constructor(status, message) {
    super(message);
    this.name = "CtexError";
    this.status = status;
  }
}

const isNode =
  typeof process === "object" && process !== null && typeof process.versions === "object" &&
  typeof process.versions.node === "string";

// ---- the wasm instance: one per page (or node process), made by init() -------------------

let runtimePromise = null;
let runtime = null;

class Runtime {
  constructor(module) {
    this.module = module;
    // The raw wasm exports: called directly, without emscripten's per-call wrappers.
    this.c = module.asm;
    this.refreshViews();
    this.scratchSize = 1024;
    this.scratch = this.c.malloc(this.scratchSize);
    if (this.scratch === 0) throw new CtexError(named(CTEX_OUT_OF_MEMORY), "ctex: no memory for scratch");
    this.encoder = new TextEncoder();
    this.decoder = new TextDecoder();
  }

  refreshViews() {
    const buffer = this.c.memory.buffer;
    this.buffer = buffer;
    this.u8 = new Uint8Array(buffer);
    this.i32 = new Int32Array(buffer);
    this.u32 = new Uint32Array(buffer);
    this.f32 = new Float32Array(buffer);
  }

  // Views are replaced when the memory grows (a larger asset opened, a player made).
  views() {
    if (this.buffer !== this.c.memory.buffer) this.refreshViews();
    return this;
  }

  string(pointer) {
    if (pointer === 0) return "";
    const u8 = this.views().u8;
    let end = pointer;
    while (end < u8.length && u8[end] !== 0) end++;
    return this.decoder.decode(u8.subarray(pointer, end));
  }

  // `text` as a NUL-terminated string in wasm memory: the scratch area when it fits, else a new
  // allocation that `release` frees.
  cString(text) {
    const bytes = this.encoder.encode(String(text));
    const size = bytes.length + 1;
    const pointer = size <= this.scratchSize - 16 ? this.scratch + 16 : this.c.malloc(size);
    if (pointer === 0) throw new CtexError(named(CTEX_OUT_OF_MEMORY), "ctex: no memory for a string");
    const u8 = this.views().u8;
    u8.set(bytes, pointer);
    u8[pointer + bytes.length] = 0;
    return pointer;
  }

  release(pointer) {
    if (pointer !== this.scratch + 16) this.c.free(pointer);
  }

  statusName(status) {
    return named(status) ?? `status ${status}`;
  }

  check(status, what) {
    if (status !== CTEX_OK) {
      const name = this.statusName(status);
      throw new CtexError(name, `${what}: ${name}`);
    }
  }
}

async function readWasmInNode(url) {
  const { readFile } = await import("node:fs/promises");
  return readFile(url);
}

/**
 * Loads and starts the wasm runtime (once; later calls return the same promise). `load` calls it,
 * so calling it first is only needed to pass options: `wasmBinary` (the .wasm's bytes) or
 * `wasmUrl` (where to fetch it; default: beside this file).
 */
export function init(options = {}) {
  if (runtimePromise === null) {
    runtimePromise = (async () => {
      const wasmUrl = options.wasmUrl ?? new URL("./ctex_wasm.wasm", import.meta.url);
      const moduleOptions = {
        locateFile: (path) => (path.endsWith(".wasm") ? String(wasmUrl) : path),
        print: (text) => console.log(text),
        printErr: (text) => console.error(text),
      };
      if (options.wasmBinary) {
        moduleOptions.wasmBinary = options.wasmBinary;
      } else if (isNode && String(wasmUrl).startsWith("file:")) {
        // The generated loader cannot fetch a file: URL under node; it takes the bytes instead.
        moduleOptions.wasmBinary = await readWasmInNode(wasmUrl);
      }
      const module = await createCtexWasm(moduleOptions);
      const made = new Runtime(module);
      for (let i = 0; ; i++) {
        const value = made.c.ctex_web_layout(i);
        if (i === LAYOUT.length) {
          if (value !== -1) throw new Error("ctex: ctex_wasm.wasm has more layout entries");
          break;
        }
        if (value !== LAYOUT[i]) {
          throw new Error(`ctex: layout entry ${i} is ${value} in ctex_wasm.wasm, ` +
                          `${LAYOUT[i]} in ctex.js: ctex.js does not match this wasm build`);
        }
      }
      for (let status = 0; status < 32; status++) {
        STATUS_NAMES[status] = made.string(made.c.ctex_status_name(status));
      }
      runtime = made;
      return made;
    })();
    // A failed start can be retried (say, after a network error).
    runtimePromise.catch(() => { runtimePromise = null; });
  }
  return runtimePromise;
}

/** The runtime's version ("MAJOR.MINOR.PATCH") and the asset format it reads; after init. */
export function version() {
  const rt = started();
  return { library: rt.string(rt.c.ctex_version()), format: rt.c.ctex_format_version() >>> 0 };
}

function started() {
  if (runtime === null) {
    throw new CtexError(named(CTEX_NOT_READY), "ctex: the runtime is not started: await ctex.init() or " +
                                     "ctex.load() first");
  }
  return runtime;
}

function describeSource(source) {
  if (typeof source === "string") return source;
  if (source instanceof URL) return source.href;
  return "asset bytes";
}

async function fetchBytes(source) {
  const text = String(source instanceof URL ? source.href : source);
  if (isNode && !/^(https?|data|blob):/i.test(text)) {
    const { readFile } = await import("node:fs/promises");
    const path = text.startsWith("file:") ? new URL(text) : text;
    try {
      return new Uint8Array(await readFile(path));
    } catch (error) {
      throw new CtexError(named(CTEX_IO_ERROR), `${text}: ${error.message}`);
    }
  }
  let response;
  try {
    response = await fetch(source);
  } catch (error) {
    throw new CtexError(named(CTEX_IO_ERROR), `${text}: ${error.message}`);
  }
  if (!response.ok) {
    throw new CtexError(named(CTEX_IO_ERROR), `${text}: HTTP ${response.status} ${response.statusText}`);
  }
  return new Uint8Array(await response.arrayBuffer());
}

/**
 * Opens an asset: `source` is a URL or path (fetched; under node a file path is read), an
 * ArrayBuffer or a typed array (copied into wasm memory). Verified as ctex_asset_open verifies
 * (`options.verification`: "structure", the default, or "full"). Rejects with a CtexError carrying
 * the runtime's status and message; nothing of a rejected asset stays in memory.
 */
export async function load(source, options = {}) {
  const rt = await init(options);
  let bytes;
  if (source instanceof ArrayBuffer) {
    bytes = new Uint8Array(source);
  } else if (ArrayBuffer.isView(source)) {
    bytes = new Uint8Array(source.buffer, source.byteOffset, source.byteLength);
  } else if (typeof source === "string" || source instanceof URL) {
    bytes = await fetchBytes(source);
  } else {
    throw new TypeError("ctex.load: expected a URL, a path, an ArrayBuffer or a typed array");
  }
  return Asset.open(rt, bytes, describeSource(source), options);
}

// ---- assets ---------------------------------------------------------------------------------

/** A frame's atlas rect (ctex_sprite_rect); see ctex.d.ts for the drawing rule. */
class SpriteRect {
  constructor(rt, p) {
    const i = rt.i32, f = rt.f32, w = p >> 2;
    this.page = i[w];
    this.x = i[w + 1];
    this.y = i[w + 2];
    this.width = i[w + 3];
    this.height = i[w + 4];
    this.trimX = i[w + 5];
    this.trimY = i[w + 6];
    this.sourceWidth = i[w + 7];
    this.sourceHeight = i[w + 8];
    this.u0 = f[w + 9];
    this.v0 = f[w + 10];
    this.u1 = f[w + 11];
    this.v1 = f[w + 12];
    this.originX = f[w + 13];
    this.originY = f[w + 14];
    Object.freeze(this);
  }
}

export class Asset {
  /** Use ctex.load. */
  constructor(token) {
    if (token !== OPEN_TOKEN) throw new TypeError("use ctex.load() to open an asset");
  }

  static open(rt, bytes, label, options) {
    const verification = VERIFICATIONS[options.verification ?? "structure"];
    if (verification === undefined) {
      throw new CtexError(named(CTEX_INVALID_ARGUMENT), `ctex.load: verification must be "structure" or ` +
                                              `"full", not ${options.verification}`);
    }
    // The bytes live in wasm memory for the asset's life (the runtime reads them in place).
    const size = bytes.length;
    const data = rt.c.malloc(Math.max(size, 1));
    if (data === 0) throw new CtexError(named(CTEX_OUT_OF_MEMORY), `${label}: no memory for ${size} bytes`);
    rt.views().u8.set(bytes, data);
    const out = rt.scratch, message = rt.scratch + 4;
    const status = rt.c.ctex_asset_open(data, size, verification, out, message);
    if (status !== CTEX_OK) {
      const text = rt.string(rt.views().u32[message >> 2]);
      rt.c.free(data);
      throw new CtexError(rt.statusName(status), `${label}: ${text}`);
    }
    const asset = new Asset(OPEN_TOKEN);
    asset._rt = rt;
    asset._data = data;
    asset._handle = rt.views().u32[out >> 2];
    asset._players = new Set();
    asset.label = label;
    asset._readTables();
    return asset;
  }

  _readTables() {
    const rt = this._rt, c = rt.c, h = this._handle, buffer = rt.scratch + 64;
    /** Drawn frames N: every clip, path, name and wander is over frames [0, N). */
    this.frameCount = c.ctex_asset_frame_count(h);
    /** Made frames M (inbetweens the bake drew, format 6): frames [N, N + M), shown only inside
     *  the steps they were made for, drawn from the atlas. */
    this.madeFrameCount = c.ctex_asset_made_frame_count(h);
    /** N + M: every frame a SpriteState shows is below this. */
    this.shownFrameCount = this.frameCount + this.madeFrameCount;
    /** The clips: name, origin, firstFrame, frameCount, fps, loops. */
    this.clips = [];
    for (let clip = 0, n = c.ctex_asset_clip_count(h); clip < n; clip++) {
      rt.check(c.ctex_asset_clip(h, clip, buffer), "ctex_asset_clip");
      const { i32, u32, f32 } = rt.views(), w = buffer >> 2;
      this.clips.push(Object.freeze({
        index: clip, name: rt.string(u32[w]), origin: rt.string(u32[w + 1]),
        firstFrame: i32[w + 2], frameCount: i32[w + 3], fps: f32[w + 4], loops: i32[w + 5] !== 0,
        drawScale: f32[w + 6],
      }));
    }
    Object.freeze(this.clips);
    // Made frames' clips (that of the frame their step leaves) are read on first use: -1 until.
    this._clipOfFrame = new Int32Array(this.shownFrameCount).fill(-1);
    for (const clip of this.clips) {
      this._clipOfFrame.fill(clip.index, clip.firstFrame, clip.firstFrame + clip.frameCount);
    }
    rt.check(c.ctex_asset_thresholds(h, buffer, buffer + 4), "ctex_asset_thresholds");
    /** The baked transition thresholds: cost < good is good, cost > abrupt is abrupt. */
    this.thresholds = Object.freeze({ good: rt.views().f32[buffer >> 2],
                                      abrupt: rt.f32[(buffer >> 2) + 1] });
    /** Authored event names, by index. */
    this.eventNames = [];
    for (let e = 0, n = c.ctex_asset_event_name_count(h); e < n; e++) {
      this.eventNames.push(rt.string(c.ctex_asset_event_name(h, e)));
    }
    Object.freeze(this.eventNames);

    rt.check(c.ctex_asset_atlas(h, buffer), "ctex_asset_atlas");
    let w = buffer >> 2;
    const i32 = rt.views().i32;
    /** How the pages were packed (pageCount 0: no atlas). */
    this.atlas = Object.freeze({
      pageCount: i32[w], padding: i32[w + 1], extrude: i32[w + 2],
      premultiplied: i32[w + 3] !== 0, powerOfTwo: i32[w + 4] !== 0, maxPageSize: i32[w + 5],
    });
    /** The atlas pages: name (a file beside the asset), width, height, png (bytes when embedded). */
    this.atlasPages = [];
    for (let page = 0; page < this.atlas.pageCount; page++) {
      rt.check(c.ctex_asset_atlas_page(h, page, buffer), "ctex_asset_atlas_page");
      const { u8, i32: i, u32 } = rt.views();
      w = buffer >> 2;
      const png = u32[w + 3], pngSize = u32[w + 4] + u32[w + 5] * 4294967296;
      this.atlasPages.push(Object.freeze({
        index: page, name: rt.string(u32[w]), width: i[w + 1], height: i[w + 2],
        png: png === 0 ? null : u8.slice(png, png + pngSize),
      }));
    }
    Object.freeze(this.atlasPages);
    // Read on first use: opening stays O(clips + pages), not O(frames). Made frames too.
    this._sprites = new Array(this.shownFrameCount).fill(null);
  }

  _live() {
    if (this._handle === 0) throw new CtexError(named(CTEX_INVALID_ARGUMENT), `${this.label}: closed`);
    return this._handle;
  }

  /** The frame a name gives: "clip:index" (0-based in the clip) or a frame index; -1 if none. */
  findFrame(name) {
    const h = this._live();
    if (typeof name === "number") return Number.isInteger(name) && name >= 0 &&
                                          name < this.frameCount ? name : -1;
    const rt = this._rt, text = rt.cString(name);
    const frame = rt.c.ctex_asset_find_frame(h, text);
    rt.release(text);
    return frame;
  }

  /** The clip of that name (exact); -1 if none. */
  findClip(name) {
    const h = this._live();
    if (typeof name === "number") return Number.isInteger(name) && name >= 0 &&
                                          name < this.clips.length ? name : -1;
    const rt = this._rt, text = rt.cString(name);
    const clip = rt.c.ctex_asset_find_clip(h, text);
    rt.release(text);
    return clip;
  }

  /** True when `frame` is a made frame (an inbetween), in [frameCount, shownFrameCount). */
  isMade(frame) {
    return Number.isInteger(frame) && frame >= this.frameCount && frame < this.shownFrameCount;
  }

  /** "clip:index" of a drawn frame (what findFrame reads back); made frames have no name. */
  frameName(frame) {
    const index = this._frame(frame, "frameName");
    const clip = this.clips[this._clipOfFrame[index]];
    return `${clip.name}:${index - clip.firstFrame}`;
  }

  /** The clip index of a frame; for a made frame, the clip of the frame its step leaves. */
  clipOf(frame) {
    const index = this._shown(frame, "clipOf");
    let clip = this._clipOfFrame[index];
    if (clip < 0) clip = this._clipOfFrame[index] = this.frame(index).clip;
    return clip;
  }

  /** Where frame `frame` (drawn or made) is drawn from (a frozen SpriteRect, the same object
   *  every call). */
  sprite(frame) {
    const h = this._live();
    const index = this._shown(frame, "sprite");
    if (this.atlas.pageCount === 0) {
      throw new CtexError(named(CTEX_NO_ATLAS),
                          `${this.label} has no atlas: bake it without --no-atlas`);
    }
    let rect = this._sprites[index];
    if (rect === null) {
      const rt = this._rt, buffer = rt.scratch + 64;
      rt.check(rt.c.ctex_asset_sprite(h, index, buffer), "ctex_asset_sprite");
      rect = this._sprites[index] = new SpriteRect(rt.views(), buffer);
    }
    return rect;
  }

  /** The frame's record (ctex_frame_info), drawn or made. */
  frame(frame) {
    const h = this._live(), rt = this._rt, buffer = rt.scratch + 64;
    rt.check(rt.c.ctex_asset_frame(h, this._shown(frame, "frame"), buffer), "ctex_asset_frame");
    const { i32, f32 } = rt.views(), w = buffer >> 2;
    return {
      clip: i32[w], indexInClip: i32[w + 1], sourceFile: i32[w + 2], subimage: i32[w + 3],
      sourceWidth: i32[w + 4], sourceHeight: i32[w + 5], centroidX: f32[w + 6],
      centroidY: f32[w + 7], velocityX: f32[w + 8], velocityY: f32[w + 9],
      pixelVolume: f32[w + 10], bounds: { x0: i32[w + 11], y0: i32[w + 12], x1: i32[w + 13],
                                          y1: i32[w + 14] },
      anchorX: f32[w + 15], anchorY: f32[w + 16], made: i32[w + 17] !== 0,
    };
  }

  /**
   * The mean anchor over every drawn frame, source pixels {x, y}: the point every clip's
   * aligned anchors rest on (Asset::ClipShift's reference), so the one to place at the game
   * object's position. Computed once; made frames are not in it (nor in ClipShift).
   */
  get referencePoint() {
    if (this._reference === undefined) {
      const h = this._live(), rt = this._rt, buffer = rt.scratch + 64;
      let x = 0, y = 0;
      for (let frame = 0; frame < this.frameCount; frame++) {
        rt.check(rt.c.ctex_asset_frame(h, frame, buffer), "ctex_asset_frame");
        const f32 = rt.views().f32, w = buffer >> 2;
        x += f32[w + 15];
        y += f32[w + 16];
      }
      const n = Math.max(this.frameCount, 1);
      this._reference = Object.freeze({ x: x / n, y: y / n });
    }
    return this._reference;
  }

  /**
   * The frame drawn after `frame` in its clip; -1 at the end of a clip that does not loop. For a
   * made frame the next made frame of its step, -1 after the last.
   */
  nextFrame(frame) {
    return this._rt.c.ctex_asset_next_frame(this._live(), this._shown(frame, "nextFrame"));
  }

  /**
   * The cost of the graph edge from -> to; NaN when they are not joined. For the steps into,
   * within and out of a made step, the cost the bake stored.
   */
  transitionCost(from, to) {
    return this._rt.c.ctex_asset_transition_cost(this._live(), this._shown(from, "transitionCost"),
                                                 this._shown(to, "transitionCost"));
  }

  /** The shortest path from -> to (both included) as an Int32Array (ctex_find_path). */
  findPath(from, to) {
    const h = this._live(), rt = this._rt, c = rt.c;
    const f = this._frame(from, "findPath"), t = this._frame(to, "findPath");
    if (this._pathBuffer === undefined) {
      this._pathCapacity = c.ctex_asset_max_path_frames(h);
      this._pathBuffer = c.malloc(Math.max(this._pathCapacity, 1) * 4);
      if (this._pathBuffer === 0) throw new CtexError(named(CTEX_OUT_OF_MEMORY), "findPath: no memory");
    }
    const count = rt.scratch + 8;
    rt.check(c.ctex_find_path(h, f, t, this._pathBuffer, this._pathCapacity, count),
             `findPath(${from}, ${to})`);
    const n = rt.views().u32[count >> 2], start = this._pathBuffer >> 2;
    return rt.i32.slice(start, start + n);
  }

  // A drawn frame given by index or name, as an index; throws for one that is not in the asset
  // (a made frame is no target, has no name and is in no clip).
  _frame(frame, what) {
    const index = typeof frame === "string" ? this.findFrame(frame) : frame;
    if (this.isMade(index)) {
      throw new CtexError(named(CTEX_INVALID_ARGUMENT),
                          `${what}: ${index} is a made frame (an inbetween) of ${this.label}, ` +
                          `not one of its ${this.frameCount} drawn frames`);
    }
    if (!Number.isInteger(index) || index < 0 || index >= this.frameCount) {
      throw new CtexError(named(CTEX_INVALID_ARGUMENT),
                          `${what}: ${JSON.stringify(frame)} is not a frame of ${this.label} ` +
                          `(${this.frameCount} frames; names are "clip:index")`);
    }
    return index;
  }

  // A frame a SpriteState may show: drawn (by index or name) or made (by index only).
  _shown(frame, what) {
    if (this.isMade(frame)) return frame;
    const index = typeof frame === "string" ? this.findFrame(frame) : frame;
    if (!Number.isInteger(index) || index < 0 || index >= this.frameCount) {
      throw new CtexError(named(CTEX_INVALID_ARGUMENT),
                          `${what}: ${JSON.stringify(frame)} is not a frame of ${this.label} ` +
                          `(${this.frameCount} drawn frames, then ${this.madeFrameCount} made; ` +
                          `names are "clip:index")`);
    }
    return index;
  }

  _clip(clip, what) {
    const index = typeof clip === "string" ? this.findClip(clip) : clip;
    if (!Number.isInteger(index) || index < 0 || index >= this.clips.length) {
      const names = this.clips.map((c) => c.name).join(", ");
      throw new CtexError(named(CTEX_INVALID_ARGUMENT),
                          `${what}: ${JSON.stringify(clip)} is not a clip of ${this.label} ` +
                          `(clips: ${names})`);
    }
    return index;
  }

  /** Frees the asset and every player made from it. Later calls throw; closing twice is a no-op. */
  close() {
    if (this._handle === 0) return;
    for (const player of [...this._players]) player.destroy();
    const c = this._rt.c;
    c.ctex_asset_close(this._handle);
    if (this._pathBuffer) c.free(this._pathBuffer);
    c.free(this._data);
    this._handle = 0;
  }
}
const OPEN_TOKEN = Symbol("ctex.Asset.open");

// ---- the player -----------------------------------------------------------------------------

/**
 * What to draw now (ctex_sprite_state), the same object every update: read it, do not keep it.
 * Field names are ctex.h's in camelCase.
 */
export class SpriteState {
  constructor() {
    this.frame = -1;
    this.clip = -1;
    this.sourceFile = -1;
    this.subimage = 0;
    this.anchorX = 0;
    this.anchorY = 0;
    this.offsetX = 0;
    this.offsetY = 0;
    this.scale = 1;
    this.rootDeltaX = 0;
    this.rootDeltaY = 0;
    this.travelling = false;
    this.deadlineMissed = false;
    this.blendFromFrame = -1;
    this.blendFromSourceFile = -1;
    this.blendFromSubimage = 0;
    this.blendFromAnchorX = 0;
    this.blendFromAnchorY = 0;
    this.blendFromOffsetX = 0;
    this.blendFromOffsetY = 0;
    this.blendFromScale = 1;
    this.blendWeight = 0;
    this.positionX = 0;
    this.positionY = 0;
    this.blendFromPositionX = 0;
    this.blendFromPositionY = 0;
  }

  // From ctex_sprite_state at byte `p` of wasm memory: numbers only, nothing allocated.
  read(i, f, p) {
    const w = p >> 2;
    this.frame = i[w];
    this.clip = i[w + 1];
    this.sourceFile = i[w + 2];
    this.subimage = i[w + 3];
    this.anchorX = f[w + 4];
    this.anchorY = f[w + 5];
    this.offsetX = f[w + 6];
    this.offsetY = f[w + 7];
    this.scale = f[w + 8];
    this.rootDeltaX = f[w + 9];
    this.rootDeltaY = f[w + 10];
    this.travelling = i[w + 11] !== 0;
    this.deadlineMissed = i[w + 12] !== 0;
    this.blendFromFrame = i[w + 13];
    this.blendFromSourceFile = i[w + 14];
    this.blendFromSubimage = i[w + 15];
    this.blendFromAnchorX = f[w + 16];
    this.blendFromAnchorY = f[w + 17];
    this.blendFromOffsetX = f[w + 18];
    this.blendFromOffsetY = f[w + 19];
    this.blendFromScale = f[w + 20];
    this.blendWeight = f[w + 21];
    this.positionX = f[w + 22];
    this.positionY = f[w + 23];
    this.blendFromPositionX = f[w + 24];
    this.blendFromPositionY = f[w + 25];
  }
}

const PLAYER_OPTION_FIELDS = {
  // name: [byte offset, kind]
  fillSkipped: [0, "bool"], fillWindow: [4, "int"], matchVelocity: [8, "bool"],
  correctScale: [12, "bool"], speed: [48, "float"], offsetHalfLife: [52, "float"],
  scaleStep: [56, "float"], mixTime: [60, "float"], transitionBudget: [64, "float"],
  maxTargets: [68, "int"], eventCapacity: [72, "int"], maxFramesPerUpdate: [76, "int"],
  gotoWithinBudget: [88, "bool"],
};
const EVENT_BATCH = 64;
const NO_EVENTS = Object.freeze([]);

function enumValue(table, value, what) {
  if (typeof value === "number") return value;
  const code = table[value];
  if (code === undefined) {
    throw new CtexError(named(CTEX_INVALID_ARGUMENT), `${what}: ${JSON.stringify(value)} is not one of ` +
                                            Object.keys(table).join(", "));
  }
  return code;
}

export class Player {
  /**
   * A player for `asset` (ctex_player_create). `options` (all optional): arrival ("hold",
   * "loop-clip", "play-on"), rootMotion ("in-place", "extract"), speed, offsetHalfLife,
   * scaleStep, mixTime, transitionBudget, maxTargets, eventCapacity, maxFramesPerUpdate,
   * gotoWithinBudget, fillSkipped, fillWindow, matchVelocity, correctScale: ctex_player_options'.
   */
  constructor(asset, options = {}) {
    if (!(asset instanceof Asset)) throw new TypeError("new ctex.Player(asset): not an Asset");
    const h = asset._live(), rt = asset._rt, c = rt.c;
    // One block for everything a tick touches: options, state, events, wander options, outputs.
    this._size = PLAYER_OPTIONS + SPRITE_STATE + EVENT * EVENT_BATCH + WANDER_OPTIONS + 16;
    const block = c.malloc(this._size);
    if (block === 0) throw new CtexError(named(CTEX_OUT_OF_MEMORY), "new ctex.Player: no memory");
    this._block = block;
    this._options = block;
    this._statePointer = block + PLAYER_OPTIONS;
    this._events = this._statePointer + SPRITE_STATE;
    this._wander = this._events + EVENT * EVENT_BATCH;
    this._out = this._wander + WANDER_OPTIONS;
    c.ctex_player_options_default(this._options);
    try {
      this._writeOptions(rt, options);
    } catch (error) {
      c.free(block);
      throw error;
    }
    const status = c.ctex_player_create(h, this._options, this._out);
    if (status !== CTEX_OK) {
      c.free(block);
      const name = rt.statusName(status);
      throw new CtexError(name, `new ctex.Player: ${name} (check the options)`);
    }
    this._handle = rt.views().u32[this._out >> 2];
    this._rt = rt;
    this._c = c;
    /** The asset this player plays. */
    this.asset = asset;
    this._state = new SpriteState();
    asset._players.add(this);
  }

  _writeOptions(rt, options) {
    const { i32, f32 } = rt.views(), base = this._options;
    for (const [name, value] of Object.entries(options)) {
      if (name === "arrival") {
        i32[(base + 40) >> 2] = enumValue(ARRIVAL_MODES, value, "arrival");
        continue;
      }
      if (name === "rootMotion") {
        i32[(base + 44) >> 2] = enumValue(ROOT_MOTIONS, value, "rootMotion");
        continue;
      }
      const field = PLAYER_OPTION_FIELDS[name];
      if (field === undefined) {
        throw new CtexError(named(CTEX_INVALID_ARGUMENT), `new ctex.Player: unknown option ${name} (known: ` +
                            ["arrival", "rootMotion", ...Object.keys(PLAYER_OPTION_FIELDS)]
                                .join(", ") + ")");
      }
      const [offset, kind] = field;
      if (kind === "float") f32[(base + offset) >> 2] = value;
      else if (kind === "bool") i32[(base + offset) >> 2] = value ? 1 : 0;
      else i32[(base + offset) >> 2] = value;
    }
  }

  _live() {
    if (this._handle === 0) throw new CtexError(named(CTEX_INVALID_ARGUMENT), "the player is destroyed");
    return this._handle;
  }

  _request(status, what) {
    this._rt.check(status, what);
    return this._rt.views().u32[this._out >> 2];
  }

  /** A cut to `frame` (index or "clip:index"); then behaves as on arrival. */
  play(frame) {
    const h = this._live();
    const f = this.asset._frame(frame, "play");
    this._rt.check(this._c.ctex_player_play(h, f), `play(${JSON.stringify(frame)})`);
  }

  /** Plans to `target` (ctex_player_goto); returns the request id ARRIVED carries. */
  goto(target) {
    const h = this._live();
    const f = this.asset._frame(target, "goto");
    return this._request(this._c.ctex_player_goto(h, f, this._out),
                         `goto(${JSON.stringify(target)})`);
  }

  /** As goto, arriving within `seconds` of animation time (ctex_player_goto_within). */
  gotoWithin(target, seconds) {
    const h = this._live();
    const f = this.asset._frame(target, "gotoWithin");
    return this._request(this._c.ctex_player_goto_within(h, f, seconds, this._out),
                         `gotoWithin(${JSON.stringify(target)}, ${seconds})`);
  }

  /** Goes to a clip (index or name) as a state machine's travel (ctex_player_goto_clip). */
  gotoClip(clip) {
    const h = this._live();
    const c = this.asset._clip(clip, "gotoClip");
    return this._request(this._c.ctex_player_goto_clip(h, c, this._out),
                         `gotoClip(${JSON.stringify(clip)})`);
  }

  /** Appends `target` after the pending targets (ctex_player_queue). */
  queue(target) {
    const h = this._live();
    const f = this.asset._frame(target, "queue");
    return this._request(this._c.ctex_player_queue(h, f, this._out),
                         `queue(${JSON.stringify(target)})`);
  }

  /**
   * Plays without end inside a clip (index or name) or a list of frames, by Video Textures'
   * random jumps (ctex_player_wander). `options`: seed (number or BigInt), sigmaScale,
   * futureDiscount, noRepeat, minJump.
   */
  wander(clipOrFrames, options = {}) {
    const h = this._live(), rt = this._rt, c = this._c, p = this._wander;
    c.ctex_wander_options_default(p);
    const { i32, u32, f32 } = rt.views(), w = p >> 2;
    for (const [name, value] of Object.entries(options)) {
      if (name === "seed") {
        const seed = BigInt.asUintN(64, BigInt(value));
        u32[w] = Number(seed & 0xffffffffn);
        u32[w + 1] = Number(seed >> 32n);
      } else if (name === "sigmaScale") f32[w + 2] = value;
      else if (name === "futureDiscount") f32[w + 3] = value;
      else if (name === "noRepeat") i32[w + 4] = value;
      else if (name === "minJump") i32[w + 5] = value;
      else {
        throw new CtexError(named(CTEX_INVALID_ARGUMENT), `wander: unknown option ${name} (known: seed, ` +
                                                "sigmaScale, futureDiscount, noRepeat, minJump)");
      }
    }
    if (Array.isArray(clipOrFrames) || ArrayBuffer.isView(clipOrFrames)) {
      const frames = Array.from(clipOrFrames, (f) => this.asset._frame(f, "wander"));
      const list = c.malloc(Math.max(frames.length, 1) * 4);
      if (list === 0) throw new CtexError(named(CTEX_OUT_OF_MEMORY), "wander: no memory");
      rt.views().i32.set(frames, list >> 2);
      const status = c.ctex_player_wander_frames(h, list, frames.length, p, this._out);
      c.free(list);
      return this._request(status, `wander([${frames.length} frames])`);
    }
    const clip = this.asset._clip(clipOrFrames, "wander");
    return this._request(c.ctex_player_wander(h, clip, p, this._out),
                         `wander(${JSON.stringify(clipOrFrames)})`);
  }

  /** Multiplies every clip's fps (>= 0). */
  setSpeed(speed) {
    this._rt.check(this._c.ctex_player_set_speed(this._live(), speed), `setSpeed(${speed})`);
  }

  /** "hold", "loop-clip" or "play-on" (ctex_arrival_mode). */
  setArrivalMode(mode) {
    const code = enumValue(ARRIVAL_MODES, mode, "setArrivalMode");
    this._rt.check(this._c.ctex_player_set_arrival_mode(this._live(), code),
                   `setArrivalMode(${JSON.stringify(mode)})`);
  }

  /** "in-place" or "extract" (ctex_root_motion). */
  setRootMotion(mode) {
    const code = enumValue(ROOT_MOTIONS, mode, "setRootMotion");
    this._rt.check(this._c.ctex_player_set_root_motion(this._live(), code),
                   `setRootMotion(${JSON.stringify(mode)})`);
  }

  /** Seconds in which the velocity-matching offset halves (>= 0). */
  setOffsetHalfLife(seconds) {
    this._rt.check(this._c.ctex_player_set_offset_half_life(this._live(), seconds),
                   `setOffsetHalfLife(${seconds})`);
  }

  /**
   * Advances `seconds` (finite, >= 0) and returns what to draw: the player's one SpriteState,
   * rewritten in place (nothing is allocated per tick). Events are queued for events().
   */
  update(seconds) {
    const status = this._c.ctex_player_update(this._live(), seconds, this._statePointer);
    if (status !== CTEX_OK) this._rt.check(status, `update(${seconds})`);
    const rt = this._rt.views();
    this._state.read(rt.i32, rt.f32, this._statePointer);
    return this._state;
  }

  /** What to draw now (as the last update left it, or after play/goto/...). */
  get state() {
    this._rt.check(this._c.ctex_player_state(this._live(), this._statePointer), "state");
    const rt = this._rt.views();
    this._state.read(rt.i32, rt.f32, this._statePointer);
    return this._state;
  }

  /**
   * The events queued since the last call, oldest first, as new objects (an empty frozen array,
   * the same every time, when there are none): type (EventType),
   * frame, previousFrame, cost, quality ("good", "inspect", "abrupt"), target, request, clip,
   * clipName, event (authored name index or -1), eventName ("" unless frame_event).
   */
  events() {
    const h = this._live();
    let n = this._c.ctex_player_poll_events(h, this._events, EVENT_BATCH);
    // Most ticks have no event: polling them allocates nothing either.
    if (n === 0) return NO_EVENTS;
    const out = [];
    for (;;) {
      const { i32, u32, f32 } = this._rt.views();
      for (let k = 0; k < n; k++) {
        const w = (this._events >> 2) + k * (EVENT >> 2);
        const clip = i32[w + 7], event = i32[w + 8];
        out.push({
          type: EVENT_TYPE_NAMES[i32[w]] ?? `type ${i32[w]}`, frame: i32[w + 1],
          previousFrame: i32[w + 2], cost: f32[w + 3], quality: QUALITY_NAMES[i32[w + 4]],
          target: i32[w + 5], request: u32[w + 6], clip,
          clipName: clip >= 0 && clip < this.asset.clips.length ? this.asset.clips[clip].name : "",
          event, eventName: event >= 0 ? (this.asset.eventNames[event] ?? "") : "",
        });
      }
      if (n < EVENT_BATCH) return out;
      n = this._c.ctex_player_poll_events(h, this._events, EVENT_BATCH);
    }
  }

  /** Events dropped because the queue was full (raise eventCapacity, or poll every tick). */
  get droppedEvents() {
    // A uint64 returned through wasm's legalised i64: its low 32 bits, ample for a counter.
    return this._c.ctex_player_dropped_events(this._live()) >>> 0;
  }

  /** Frames still to be shown up to the last pending target; 0 when not travelling. */
  get planFramesLeft() {
    return this._c.ctex_player_plan_frames_left(this._live());
  }

  /** Seconds until the last pending target is on screen; 0 when not travelling. */
  get secondsToArrival() {
    return this._c.ctex_player_seconds_to_arrival(this._live());
  }

  /** Targets not yet arrived at. */
  get pendingTargets() {
    return this._c.ctex_player_pending_targets(this._live());
  }

  /** True while a wander is on. */
  get wandering() {
    return this._c.ctex_player_wandering(this._live()) !== 0;
  }

  /** Frees the player; later calls throw, destroying twice is a no-op. */
  destroy() {
    if (this._handle === 0) return;
    this._c.ctex_player_destroy(this._handle);
    this._c.free(this._block);
    this._handle = 0;
    this.asset._players.delete(this);
  }
}
