// SPDX-License-Identifier: MIT
// Typings of phaser.js (ctex for Phaser 3), written by hand. installCtex(Phaser) adds
// `this.load.ctex` to every scene's loader and `this.add.ctexSprite` to every scene's factory;
// importing this file also declares those two on Phaser's own types.
import type Phaser from "phaser";
import type {
  Asset, ArrivalMode, ClipRef, CtexError, EventTypeName, FrameRef, LoadOptions, PlayerEvent,
  Player, PlayerOptions, SpriteState, WanderOptions,
} from "./ctex";

/** The custom cache holding the opened assets: `scene.cache.custom[CACHE_NAME].get(key)`. */
export const CACHE_NAME: "ctex";

/** The texture key of atlas page `page` of the asset loaded under `key`: `${key}:page${page}`.
 *  Its frames are named by the ctex frame index ("0", "1", ...), each the frame's atlas rect:
 *  the drawn frames and the made ones (inbetweens, asset.frameCount .. shownFrameCount - 1). */
export function pageTextureKey(key: string, page: number): string;

/** What `this.load.ctex` takes besides the key and URL. */
export interface CtexLoadOptions extends LoadOptions {
  /** XHR settings of the atlas page images (the asset itself is fetched by ctex.load, which
   *  does not use Phaser's XHR settings). */
  textureXhrSettings?: Phaser.Types.Loader.XHRSettingsObject;
}

/** One entry of `this.load.ctex({ ... })`: `url` defaults to `${loader.path}${key}.ctex`. */
export interface CtexFileConfig extends CtexLoadOptions {
  key: string;
  url?: string;
}

/** What `this.add.ctexSprite` takes after the key. */
export interface CtexSpriteOptions {
  /** The player's options (new ctex.Player(asset, options.player)). */
  player?: PlayerOptions;
  /** When given, the sprite plays this frame at once (and draws it); else call play first. */
  startFrame?: FrameRef;
  /** Default true: the scene's update steps it by its delta; false: call step(dt) yourself. */
  autoUpdate?: boolean;
}

/**
 * A playing ctex asset: a Container whose local space is the asset's source pixels (y down)
 * with `reference` at (0, 0), so the container's position is where the character stands; scale
 * it to zoom, scale x by -1 to mirror. It holds two Images: `frameImage`, and above it
 * `blendImage` (the crossfade hint's from-frame). Never throws a CtexError from step or a verb:
 * it logs it (console.error) and emits "error" with it. When its asset leaves the cache, it
 * emits "error" once, hides its images and stops playing (destroy it).
 */
export interface CtexSprite extends Phaser.GameObjects.Container {
  /** The key the asset was loaded under (its cache entry and page textures). */
  readonly key: string;
  readonly asset: Asset;
  /** Made at construction with options.player; destroyed with the sprite. */
  readonly player: Player;
  /**
   * The last SpriteState (the player's one object, rewritten by every step). GameObject's
   * `state` field (number | string, which Phaser never reads) holds it, hence the intersection.
   */
  state: SpriteState & (number | string);
  /** The mean anchor over the drawn frames (mean of trimX + originX, trimY + originY): the
   *  point of source-pixel space placed at the container's position. */
  readonly reference: { readonly x: number; readonly y: number };
  /** True: preUpdate calls step(delta / 1000) every frame; false: the caller calls step. */
  autoUpdate: boolean;
  /** The frame being drawn. */
  readonly frameImage: Phaser.GameObjects.Image;
  /** The crossfade hint: blendFromFrame at alpha blendWeight, hidden when there is none. */
  readonly blendImage: Phaser.GameObjects.Image;

  /**
   * Advances `dt` seconds (player.update), draws the new state, then emits each queued event
   * `e` as `e.type` and as "ctexevent" (events a listener's verb queues are emitted in the same
   * step). Returns the SpriteState; on a CtexError, the last one.
   */
  step(dt: number): SpriteState;
  /** Draws `s` (the images only; step calls it). */
  draw(s: SpriteState): void;

  // Verbs: the player's, returning its result, or null after reporting a CtexError.
  /** A cut to `frame`; undefined, or null when it failed. */
  play(frame: FrameRef): undefined | null;
  /** The request id ARRIVED carries, or null. */
  goto(target: FrameRef): number | null;
  gotoWithin(target: FrameRef, seconds: number): number | null;
  gotoClip(clip: ClipRef): number | null;
  queue(target: FrameRef): number | null;
  wander(clipOrFrames: ClipRef | readonly FrameRef[], options?: WanderOptions): number | null;
  /** undefined, or null when it failed. */
  setSpeed(speed: number): undefined | null;
  setArrivalMode(mode: ArrivalMode | 0 | 1 | 2): undefined | null;

  on(event: EventTypeName | "ctexevent", fn: (event: PlayerEvent) => void, context?: any): this;
  on(event: "error", fn: (error: CtexError) => void, context?: any): this;
  on(event: string | symbol, fn: Function, context?: any): this;
  once(event: EventTypeName | "ctexevent", fn: (event: PlayerEvent) => void,
       context?: any): this;
  once(event: "error", fn: (error: CtexError) => void, context?: any): this;
  once(event: string | symbol, fn: Function, context?: any): this;
  /** Destroys the player, then the container and its images. */
  destroy(fromScene?: boolean): void;
}

export interface CtexSpriteConstructor {
  /** Throws an Error when `key` is not in the "ctex" cache (not loaded, or its load failed),
   *  a CtexError for options.player out of range (new ctex.Player's). */
  new (scene: Phaser.Scene, x: number, y: number, key: string,
       options?: CtexSpriteOptions): CtexSprite;
}

/** The loader's file of `this.load.ctex`: the asset, then its atlas pages as images. */
export interface CtexFile extends Phaser.Loader.MultiFile {
  /** The file ctex.load opens; a "loaderror" for it carries `ctexError`. */
  readonly dataFile: CtexAssetFile;
}

/**
 * The asset's file (type "ctexdata"). Its "loaderror" (404, not an asset, an older format, a
 * corrupt asset, no atlas pages) has been logged with console.error naming the URL and the
 * runtime's message; `ctexError` is the error.
 */
export interface CtexAssetFile extends Phaser.Loader.File {
  ctexError: CtexError | Error | null;
  /** The asset's absolute URL. */
  readonly href: string;
}

export interface CtexFileConstructor {
  new (loader: Phaser.Loader.LoaderPlugin, key: string, url?: string,
       options?: CtexLoadOptions): CtexFile;
}

/** What installCtex returns: the classes made for that Phaser. */
export interface CtexPhaser {
  readonly CtexSprite: CtexSpriteConstructor;
  readonly CtexFile: CtexFileConstructor;
}

/**
 * Extends `phaser` (`import Phaser from "phaser"`, `import * as Phaser from "phaser"` for its ESM
 * build, or window.Phaser from a script tag) with the "ctex" loader file type and the
 * "ctexSprite" factory, and returns the classes made for it. Call it before new Phaser.Game;
 * again with the same Phaser, it returns the same classes. The cache owns each asset: removing
 * its key from the "ctex" cache (or destroying the game) closes it, its players and its page
 * textures.
 *
 * A "loaderror" of an atlas page (its file's `ctexError` says which page and URL) is logged too;
 * a failed asset leaves nothing in the cache, and the scene goes on to create.
 */
export function installCtex(phaser: typeof Phaser): CtexPhaser;

declare global {
  namespace Phaser.Loader {
    interface LoaderPlugin {
      /**
       * Loads a .ctex asset (ctex.load) and its atlas pages (beside it, resolved against its
       * URL, or embedded in it) into the "ctex" cache and the textures `${key}:page${p}`.
       * A key already in the cache is not loaded again. Needs installCtex(Phaser).
       */
      ctex(key: string | CtexFileConfig | CtexFileConfig[], url?: string,
           options?: CtexLoadOptions): this;
    }
  }
  namespace Phaser.GameObjects {
    interface GameObjectFactory {
      /** A CtexSprite of the loaded asset `key`, added to the scene (it throws as
       *  CtexSpriteConstructor does). Needs installCtex. */
      ctexSprite(x: number, y: number, key: string, options?: CtexSpriteOptions): CtexSprite;
    }
  }
}
