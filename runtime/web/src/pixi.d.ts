// SPDX-License-Identifier: MIT
// Typings of pixi.js (ctex-web/pixi), written by hand: the .ctex Assets load parser and
// CtexSprite for PixiJS 8. The player's rules are ctex.d.ts's; these contracts say what the
// PixiJS side adds.
import type {
  Container, ContainerOptions, DestroyOptions, ExtensionMetadata, Loader, ResolvedAsset, Texture,
  TextureSourceOptions, Ticker,
} from "pixi.js";
import type {
  ArrivalMode, Asset, ClipRef, CtexError, FrameRef, LoadOptions, Player, PlayerEvent,
  PlayerOptions, SpriteState, WanderOptions,
} from "./ctex";

/** The mean anchor over the drawn frames, source pixels: the point placed at the object's 0,0. */
export interface Reference {
  readonly x: number;
  readonly y: number;
}

/** What a .ctex asset's `data` may carry: `Assets.load({ src: "hero.ctex", data: { ... } })`. */
export interface CtexAssetData {
  /** ctex.load's verification: "structure" (default) or "full". */
  verification?: LoadOptions["verification"];
  /** Where to fetch ctex_wasm.wasm (only the first load starts the runtime). */
  wasmUrl?: LoadOptions["wasmUrl"];
  /** The .wasm's bytes (only the first load starts the runtime). */
  wasmBinary?: LoadOptions["wasmBinary"];
  /** TextureSource options for the atlas pages (scaleMode, ...); alphaMode and resolution are
   *  the asset's. */
  textureOptions?: TextureSourceOptions;
}

/**
 * What Assets.load("hero.ctex") resolves to: the asset, its pages, a texture per frame. Shared
 * by every CtexSprite made from it; Assets.unload("hero.ctex") frees it (and closes the asset,
 * so every player of it).
 */
export class CtexAsset {
  /**
   * Wraps an open asset and its atlas pages as textures (by page index, sized as the asset says,
   * resolution 1): one texture per frame on them. Throws a CtexError ("not ready") for an asset
   * without an atlas. Pages given here stay the caller's: destroy leaves them.
   */
  constructor(asset: Asset, pages: readonly Texture[], options?: { label?: string });
  /** The ctex asset (clips, frames, graph); closed by destroy. */
  readonly asset: Asset;
  /** What error messages call it: the URL when loaded by Assets. */
  readonly label: string;
  /** The atlas pages, by page index (premultiplied atlases: alphaMode "premultiplied-alpha"). */
  readonly pages: readonly Texture[];
  /** One texture per frame, by frame index: its rect on its page (asset.sprite(f)'s x/y/w/h);
   *  asset.shownFrameCount of them, the made frames (inbetweens) after the drawn ones. */
  readonly frames: readonly Texture[];
  /** Sprite.anchor of each frame, interleaved: (originX / width, originY / height) at 2f, 2f+1. */
  readonly anchors: Float32Array;
  /** The mean of (trimX + originX, trimY + originY) over the drawn frames. */
  readonly reference: Reference;
  /** The texture of a frame by index (drawn or made) or "clip:index"; CtexError for one not in
   *  the asset. */
  texture(frame: FrameRef): Texture;
  /** Frees the frame textures, the pages the loader made, and closes the asset. Once only. */
  destroy(): Promise<void>;
}

/**
 * The .ctex load parser, registered (extensions.add) when this module is imported; exported to
 * register again elsewhere or to name (`parser: "ctex"`). Pages beside the asset are loaded
 * through the same loader (resolved against the asset's URL); embedded pages are decoded from
 * their bytes. Rejects with a CtexError naming the URL: the runtime's message for an asset that
 * will not open, the page and the reason for a page that will not load.
 */
export const ctexLoader: {
  readonly id: "ctex";
  readonly name: "ctex";
  readonly extension: ExtensionMetadata;
  test(url: string): boolean;
  load(url: string, resolvedAsset?: ResolvedAsset<CtexAssetData>,
       loader?: Loader): Promise<CtexAsset>;
  unload(loaded: CtexAsset): Promise<void>;
};

export interface CtexSpriteOptions extends ContainerOptions {
  /** The player's options (ctex_player_options). */
  player?: PlayerOptions;
  /** When given, player.play(startFrame) at construction; else the caller plays. */
  startFrame?: FrameRef;
  /** Default true: the ticker steps the sprite every frame. */
  autoUpdate?: boolean;
  /** The ticker of autoUpdate; default Ticker.shared. */
  ticker?: Ticker;
}

/** The events a CtexSprite emits: each player event by its type and as "ctexevent". */
export interface CtexSpriteEvents {
  frame_changed: [event: PlayerEvent];
  transition: [event: PlayerEvent];
  abrupt_transition: [event: PlayerEvent];
  arrived: [event: PlayerEvent];
  clip_looped: [event: PlayerEvent];
  clip_ended: [event: PlayerEvent];
  frame_event: [event: PlayerEvent];
  /** Every player event, after its typed one. */
  ctexevent: [event: PlayerEvent];
  /** A verb or a step the runtime refused (also console.error'ed). */
  error: [error: CtexError];
}

/**
 * A Container showing one ctex.Player: a Sprite for the frame and above it one for the
 * crossfade hint's from-frame. Its local space is source pixels with `reference` at 0,0: place,
 * scale and mirror the container. Verbs and step never throw a CtexError into the game: they
 * console.error it, emit "error" and return null (step: the last state).
 */
export class CtexSprite extends Container {
  /**
   * A sprite of `loaded` with its own player (options.player). Throws for player options out of
   * range or a closed asset (construction is not in the game loop).
   */
  constructor(loaded: CtexAsset, options?: CtexSpriteOptions);
  /** What it was made from. */
  readonly loaded: CtexAsset;
  /** loaded.asset. */
  readonly asset: Asset;
  /** Its player, made at construction; destroyed with the sprite. */
  readonly player: Player;
  /** The last SpriteState (the player's one object, rewritten by every update). */
  readonly state: SpriteState;
  /** loaded.reference: the source point placed at the container's position. */
  readonly reference: Reference;
  /** The ticker autoUpdate uses. */
  readonly ticker: Ticker;
  /** True: the ticker calls step(ticker.deltaMS / 1000) every frame; false: call step(dt). */
  autoUpdate: boolean;
  /**
   * player.update(dt), then places the sprites, then emits each event by its type and as
   * "ctexevent". Returns the SpriteState. Allocates nothing but the events array.
   */
  step(dt: number): SpriteState;
  /** player.play: a cut to `frame`. Undefined, or null when refused. */
  play(frame: FrameRef): undefined | null;
  /** player.goto: the request id ARRIVED carries, or null when refused. */
  goto(target: FrameRef): number | null;
  /** player.gotoWithin: the request id, or null when refused. */
  gotoWithin(target: FrameRef, seconds: number): number | null;
  /** player.gotoClip: the request id, or null when refused. */
  gotoClip(clip: ClipRef): number | null;
  /** player.queue: the request id, or null when refused. */
  queue(target: FrameRef): number | null;
  /** player.wander: the request id, or null when refused. */
  wander(clipOrFrames: ClipRef | readonly FrameRef[], options?: WanderOptions): number | null;
  /** player.setSpeed. Undefined, or null when refused. */
  setSpeed(speed: number): undefined | null;
  /** player.setArrivalMode. Undefined, or null when refused. */
  setArrivalMode(mode: ArrivalMode | 0 | 1 | 2): undefined | null;
  /** Typed listeners for the player's events and "error". */
  on<K extends keyof CtexSpriteEvents>(event: K, fn: (...args: CtexSpriteEvents[K]) => void,
                                       context?: any): this;
  on(event: string | symbol, fn: (...args: any[]) => void, context?: any): this;
  /** As `on`, once. */
  once<K extends keyof CtexSpriteEvents>(event: K, fn: (...args: CtexSpriteEvents[K]) => void,
                                         context?: any): this;
  once(event: string | symbol, fn: (...args: any[]) => void, context?: any): this;
  /**
   * Leaves the ticker, destroys the player, then the container (`options` as Container's; the
   * frame textures are the CtexAsset's and are never destroyed here).
   */
  destroy(options?: DestroyOptions): void;
}
