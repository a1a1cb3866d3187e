// SPDX-License-Identifier: MIT
// Typings of ctex.js, written by hand (emscripten 3.1.6 emits none). The rules of every call are
// the C API's (include/ctex/ctex.h); these contracts say what the JS side adds.

/**
 * A frame by index or by name: "clip:index" (0-based within the clip) or "42". Names are drawn
 * frames' only: a made frame (an inbetween, index >= Asset.frameCount) goes by its index.
 */
export type FrameRef = number | string;
/** A clip by index or by exact name. */
export type ClipRef = number | string;

/** The runtime's status names, as ctex_status_name gives them. */
export type StatusName =
  | "invalid argument" | "buffer too small" | "unreachable" | "not a ctex asset"
  | "newer asset format" | "malformed asset" | "corrupt asset" | "i/o error" | "out of memory"
  | "not ready" | "older asset format" | "no atlas";

/** What every failed call throws and a failed load rejects with. */
export class CtexError extends Error {
  readonly name: "CtexError";
  /** The runtime's status name (the same as natively). */
  readonly status: StatusName;
}

export interface InitOptions {
  /** The .wasm's bytes, when the page already has them. */
  wasmBinary?: ArrayBuffer | Uint8Array;
  /** Where to fetch ctex_wasm.wasm; default: beside ctex.js (new URL("./ctex_wasm.wasm", ...)). */
  wasmUrl?: string | URL;
}

export interface LoadOptions extends InitOptions {
  /** "structure" (default, O(N + E)) or "full" (also every first move, O(N^2)). */
  verification?: "structure" | "full";
}

/** Starts the wasm runtime once (load calls it); later calls return the same promise. */
export function init(options?: InitOptions): Promise<unknown>;
/**
 * Opens an asset from a URL (fetched), a file path or file: URL (under node), or bytes (copied
 * into wasm memory). Rejects with a CtexError whose message is the runtime's ("asset bytes:
 * FlatBuffers verification failed ..."), never throws synchronously.
 */
export function load(source: string | URL | ArrayBuffer | ArrayBufferView,
                     options?: LoadOptions): Promise<Asset>;
/** The runtime's version and the asset format it reads (after init). */
export function version(): { library: string; format: number };

export interface Clip {
  readonly index: number;
  readonly name: string;
  /** Where the clip came from (a folder, a model's animation); may be "". */
  readonly origin: string;
  readonly firstFrame: number;
  readonly frameCount: number;
  readonly fps: number;
  /** The clip is a cycle: its last frame leads back to its first. */
  readonly loops: boolean;
  /** The scale its frames are drawn at, so a clip drawn at another size matches; usually 1. */
  readonly drawScale: number;
}

export interface AtlasInfo {
  /** 0: the asset has no atlas. */
  readonly pageCount: number;
  readonly padding: number;
  readonly extrude: number;
  /** Page colours are premultiplied by alpha. */
  readonly premultiplied: boolean;
  readonly powerOfTwo: boolean;
  readonly maxPageSize: number;
}

export interface AtlasPage {
  readonly index: number;
  /** The page's file name, beside the asset (resolve it against the asset's URL). */
  readonly name: string;
  readonly width: number;
  readonly height: number;
  /** The PNG's bytes when the page is embedded in the asset (--embed-atlas), else null. */
  readonly png: Uint8Array | null;
}

/**
 * Where a frame is drawn from: a rect of one atlas page. With a SpriteState s, the frame is one
 * quad in the object's source-pixel space (y down): top-left = (s.positionX - s.scale * originX,
 * s.positionY - s.scale * originY), size = s.scale * (width, height), texture = page `page` from
 * (u0, v0) to (u1, v1).
 */
export interface SpriteRect {
  readonly page: number;
  readonly x: number;
  readonly y: number;
  readonly width: number;
  readonly height: number;
  readonly trimX: number;
  readonly trimY: number;
  readonly sourceWidth: number;
  readonly sourceHeight: number;
  readonly u0: number;
  readonly v0: number;
  readonly u1: number;
  readonly v1: number;
  /** The frame's anchor relative to the rect's top-left corner. */
  readonly originX: number;
  readonly originY: number;
}

export interface FrameInfo {
  /** For a made frame, the clip of the frame its step leaves (its fps, draw scale, alignment). */
  clip: number;
  /** -1 for a made frame. */
  indexInClip: number;
  /** -1 for a made frame: its pixels are only in the atlas. */
  sourceFile: number;
  subimage: number;
  sourceWidth: number;
  sourceHeight: number;
  centroidX: number;
  centroidY: number;
  velocityX: number;
  velocityY: number;
  pixelVolume: number;
  bounds: { x0: number; y0: number; x1: number; y1: number };
  /** The point held in place across jumps (centroid, ground point or pivot), source pixels. */
  anchorX: number;
  anchorY: number;
  /** A made frame (an inbetween the bake drew, ctex_frame_info.made), not a drawn one. */
  made: boolean;
}

export class Asset {
  private constructor();
  /** What the asset was opened from (a URL, a path, or "asset bytes"): the prefix of errors. */
  readonly label: string;
  /** Drawn frames N: frames [0, N). Every clip, path, name, target and wander is over these. */
  readonly frameCount: number;
  /** Made frames M (inbetweens the bake drew, `ctex-bake bake --inbetweens`): frames
   *  [N, N + M), in no clip, shown only inside the steps they were made for, drawn from the
   *  atlas like any frame. 0 for most assets. */
  readonly madeFrameCount: number;
  /** N + M: every SpriteState.frame is below this (sprite() takes all of them). */
  readonly shownFrameCount: number;
  readonly clips: readonly Clip[];
  readonly thresholds: { readonly good: number; readonly abrupt: number };
  /** Authored event names (frame_event's eventName), by index. */
  readonly eventNames: readonly string[];
  readonly atlas: AtlasInfo;
  readonly atlasPages: readonly AtlasPage[];
  /** The frame a name gives ("clip:index" or "42"); -1 when it names none. */
  findFrame(name: FrameRef): number;
  /** The clip of that exact name; -1 when none. */
  findClip(name: ClipRef): number;
  /** True for a made frame: an integer in [frameCount, shownFrameCount). */
  isMade(frame: number): boolean;
  /** "clip:index" of a drawn frame. Throws CtexError (invalid argument) out of range and for a
   *  made frame, which has no name. */
  frameName(frame: number): string;
  /** The clip index of a frame; for a made frame, the clip of the frame its step leaves. */
  clipOf(frame: FrameRef): number;
  /** Where a frame, drawn or made, is drawn from (the same frozen object each call). CtexError
   *  "no atlas" when the asset has no atlas, "invalid argument" for a frame not in it. */
  sprite(frame: FrameRef): SpriteRect;
  /** The frame's record (ctex_frame_info), drawn or made. */
  frame(frame: FrameRef): FrameInfo;
  /** The mean anchor over every drawn frame, source pixels: where every clip's aligned anchors
   *  rest (Asset::ClipShift's reference), the point to place at the game object's position. */
  readonly referencePoint: { readonly x: number; readonly y: number };
  /** The frame drawn after `frame` in its clip; -1 at the end of a clip that does not loop. For
   *  a made frame, the next made frame of its step; -1 after the last. */
  nextFrame(frame: FrameRef): number;
  /** The graph edge's cost; NaN when the frames are not joined. The stored cost for the steps
   *  into, within and out of a made step. */
  transitionCost(from: FrameRef, to: FrameRef): number;
  /** The shortest path from -> to, both included (a new array each call): drawn frames only. */
  findPath(from: FrameRef, to: FrameRef): Int32Array;
  /** Frees the asset and every player made from it; later calls throw. */
  close(): void;
}

export type ArrivalMode = "hold" | "loop-clip" | "play-on";
export type RootMotion = "in-place" | "extract";

/** ctex_player_options, camelCase; every field optional (ctex.h's defaults). */
export interface PlayerOptions {
  arrival?: ArrivalMode;
  rootMotion?: RootMotion;
  speed?: number;
  offsetHalfLife?: number;
  scaleStep?: number;
  mixTime?: number;
  transitionBudget?: number;
  maxTargets?: number;
  eventCapacity?: number;
  maxFramesPerUpdate?: number;
  gotoWithinBudget?: boolean;
  fillSkipped?: boolean;
  fillWindow?: number;
  matchVelocity?: boolean;
  correctScale?: boolean;
}

/** ctex_wander_options, camelCase. */
export interface WanderOptions {
  seed?: number | bigint;
  sigmaScale?: number;
  futureDiscount?: number;
  noRepeat?: number;
  minJump?: number;
}

/** What to draw (ctex_sprite_state); the player's one object, rewritten by every update. */
export class SpriteState {
  /** -1 before play. May be a made frame (>= Asset.frameCount, Asset.isMade) while the player
   *  shows an inbetween: draw it from the atlas (Asset.sprite) like any frame. */
  frame: number;
  /** For a made frame, the clip of the frame its step leaves. */
  clip: number;
  /** -1 for a made frame. */
  sourceFile: number;
  subimage: number;
  anchorX: number;
  anchorY: number;
  offsetX: number;
  offsetY: number;
  scale: number;
  rootDeltaX: number;
  rootDeltaY: number;
  travelling: boolean;
  deadlineMissed: boolean;
  /** The frame to crossfade from, -1 when none. */
  blendFromFrame: number;
  blendFromSourceFile: number;
  blendFromSubimage: number;
  blendFromAnchorX: number;
  blendFromAnchorY: number;
  blendFromOffsetX: number;
  blendFromOffsetY: number;
  blendFromScale: number;
  /** (0, 1] while a crossfade hint is on: draw blendFromFrame over the frame at this alpha. */
  blendWeight: number;
  /** Where the frame's anchor lands, relative to the object, source pixels. */
  positionX: number;
  positionY: number;
  blendFromPositionX: number;
  blendFromPositionY: number;
}

export type EventTypeName =
  | "frame_changed" | "transition" | "abrupt_transition" | "arrived" | "clip_looped"
  | "clip_ended" | "frame_event";

export const EventType: {
  readonly FRAME_CHANGED: "frame_changed";
  readonly TRANSITION: "transition";
  readonly ABRUPT_TRANSITION: "abrupt_transition";
  readonly ARRIVED: "arrived";
  readonly CLIP_LOOPED: "clip_looped";
  readonly CLIP_ENDED: "clip_ended";
  readonly FRAME_EVENT: "frame_event";
};

/** ctex_event; the rules of each type are ctex::PlayerEventType's. */
export interface PlayerEvent {
  type: EventTypeName;
  frame: number;
  previousFrame: number;
  cost: number;
  quality: "good" | "inspect" | "abrupt";
  /** arrived: the target frame, else -1. */
  target: number;
  /** arrived: the id the verb returned; clip_ended: the request that led there; else 0. */
  request: number;
  clip: number;
  clipName: string;
  /** frame_event: the authored name's index, else -1. */
  event: number;
  /** frame_event: the authored name, else "". */
  eventName: string;
}

export class Player {
  /** A player for `asset` (ctex_player_create). Throws CtexError for options out of range. */
  constructor(asset: Asset, options?: PlayerOptions);
  readonly asset: Asset;
  /** A cut to `frame`; then behaves as on arrival. */
  play(frame: FrameRef): void;
  /** Plans to `target`; the request id ARRIVED carries. "not ready" before play. */
  goto(target: FrameRef): number;
  /** As goto, arriving within `seconds` of animation time (deadlineMissed when it cannot). */
  gotoWithin(target: FrameRef, seconds: number): number;
  /** Travels to a clip as to a state: enters at its cheapest frame, loops it or plays it out. */
  gotoClip(clip: ClipRef): number;
  /** Appends a target after the pending ones. */
  queue(target: FrameRef): number;
  /** Endless variation inside a clip or a set of frames (Video Textures); deterministic per seed. */
  wander(clipOrFrames: ClipRef | readonly FrameRef[], options?: WanderOptions): number;
  setSpeed(speed: number): void;
  setArrivalMode(mode: ArrivalMode | 0 | 1 | 2): void;
  setRootMotion(mode: RootMotion | 0 | 1): void;
  setOffsetHalfLife(seconds: number): void;
  /** Advances `seconds` and returns the player's SpriteState (the same object every call). */
  update(seconds: number): SpriteState;
  /** What to draw now. */
  readonly state: SpriteState;
  /** The events queued since the last call, oldest first (new objects). */
  events(): PlayerEvent[];
  readonly droppedEvents: number;
  readonly planFramesLeft: number;
  readonly secondsToArrival: number;
  readonly pendingTargets: number;
  readonly wandering: boolean;
  /** Frees the player; later calls throw. */
  destroy(): void;
}
