// SPDX-License-Identifier: MIT
// ctex for PixiJS 8: an Assets load parser for .ctex files and CtexSprite, a Container that draws
// a ctex.Player's SpriteState. Importing this module registers the parser (extensions.add).
//
//   import { Assets } from "pixi.js";
//   import { CtexSprite } from "ctex-web/pixi";
//   const hero = await Assets.load("hero.ctex");        // a CtexAsset: asset, pages, frames
//   const sprite = new CtexSprite(hero, { startFrame: "idle:0" });
//   sprite.on("arrived", (e) => console.log("at", e.frame));
//   sprite.gotoClip("Run");                               // the ticker steps it from now on
//   app.stage.addChild(sprite);
//
// The container's local space is the asset's source pixels (y down) with the reference point (the
// mean anchor over the drawn frames) at 0,0: place and scale the container, not its children.
import {
  Container, ExtensionType, ImageSource, LoaderParserPriority, Rectangle, Sprite, Texture, Ticker,
  extensions,
} from "pixi.js";
import * as ctex from "./ctex.js";

const { CtexError } = ctex;

// ---- the asset: a ctex.Asset with its atlas pages and one texture per frame -----------------

/**
 * What Assets.load("x.ctex") resolves to: the ctex.Asset, its atlas pages as textures, one
 * texture per frame (a rect of its page; the drawn frames, then the made ones, which a
 * SpriteState shows inside their steps) and the reference point. Shared by every CtexSprite
 * made from it; Assets.unload frees it all.
 */
export class CtexAsset {
  /**
   * `asset`: an open ctex.Asset with an atlas; `pages`: its pages as textures, by page index
   * (size as the asset says, resolution 1); `options.label`: what error messages call it
   * (default asset.label). Throws a CtexError for an asset without an atlas.
   */
  constructor(asset, pages, options = {}) {
    this.asset = asset;
    this.label = options.label ?? asset.label;
    this.pages = Object.freeze([...pages]);
    if (asset.atlas.pageCount === 0) throw noAtlas(this.label);
    if (this.pages.length !== asset.atlas.pageCount) {
      throw new CtexError("invalid argument", `${this.label}: ${this.pages.length} page ` +
                          `textures for ${asset.atlas.pageCount} atlas pages`);
    }
    asset.atlasPages.forEach((page, i) => {
      const source = this.pages[i].source;
      if (source.pixelWidth !== page.width || source.pixelHeight !== page.height) {
        // A page file older or newer than the asset: the frames' rects would be off.
        console.warn(`ctex: ${this.label}: atlas page ${page.name} is ` +
                     `${source.pixelWidth}x${source.pixelHeight}, the asset says ` +
                     `${page.width}x${page.height} (rebake, or clear the cache)`);
      }
    });
    const n = asset.shownFrameCount; // made frames (inbetweens) too: state.frame may be one
    const frames = new Array(n);
    // Anchors as Sprite.anchor takes them (fractions of the rect), so a tick reads no rect.
    const anchors = new Float32Array(2 * n);
    for (let f = 0; f < n; f++) {
      const r = asset.sprite(f);
      frames[f] = new Texture({
        source: this.pages[r.page].source,
        frame: new Rectangle(r.x, r.y, r.width, r.height),
        label: `${this.label}#${f}`,
      });
      anchors[2 * f] = r.width > 0 ? r.originX / r.width : 0;
      anchors[2 * f + 1] = r.height > 0 ? r.originY / r.height : 0;
    }
    this.frames = Object.freeze(frames);
    this.anchors = anchors;
    // Where each clip's aligned anchors rest (Asset::ClipShift, over the drawn frames): the
    // point placed at 0,0.
    this.reference = asset.referencePoint;
    this._release = null;
    this._destroyed = false;
  }

  /** The texture of a frame (index, drawn or made, or "clip:index"). */
  texture(frame) {
    const index = typeof frame === "string" ? this.asset.findFrame(frame) : frame;
    const texture = Number.isInteger(index) ? this.frames[index] : undefined;
    if (texture === undefined) {
      throw new CtexError("invalid argument", `${this.label}: ${JSON.stringify(frame)} is not a ` +
                          `frame (${this.asset.frameCount} drawn frames, then ` +
                          `${this.asset.madeFrameCount} made)`);
    }
    return texture;
  }

  /**
   * Frees the frame textures and the asset with every player made from it, and the pages when
   * the loader made them (pages given to the constructor stay the caller's). Assets.unload
   * calls this; call it yourself only for a CtexAsset you made.
   */
  async destroy() {
    if (this._destroyed) return;
    this._destroyed = true;
    for (const texture of this.frames) texture.destroy(false);
    this.frames = Object.freeze([]);
    const release = this._release;
    this._release = null;
    if (release) await release();
    this.asset.close();
  }
}

// A page embedded in the asset (baked with --embed-atlas): decoded from its PNG bytes.
async function embeddedPage(page, label, alphaMode, textureOptions) {
  if (typeof createImageBitmap !== "function") {
    throw new Error("this environment has no createImageBitmap to decode embedded pages");
  }
  const blob = new Blob([page.png], { type: "image/png" });
  // Premultiplied pages are decoded as stored: the browser must not premultiply them again.
  const bitmap = alphaMode === "premultiplied-alpha"
    ? await createImageBitmap(blob, { premultiplyAlpha: "none" })
    : await createImageBitmap(blob);
  const name = `${label}#${page.name}`;
  const source = new ImageSource({
    ...textureOptions, resource: bitmap, alphaMode, resolution: 1, label: name,
  });
  return new Texture({ source, label: name });
}

/**
 * An asset's atlas pages as textures: embedded ones decoded, the others loaded by `loader`
 * from beside `url`. Resolves to { pages, release } (release frees them all), or frees what
 * loaded and rejects with a CtexError naming the asset, the page and why.
 */
async function loadPages(asset, url, loader, textureOptions) {
  const alphaMode = asset.atlas.premultiplied ? "premultiplied-alpha"
                                              : "premultiply-alpha-on-upload";
  const beside = [], embedded = [];
  const release = async () => {
    for (const texture of embedded) texture.destroy(true);
    embedded.length = 0;
    await Promise.all(beside.map((src) => loader.unload(src)));
  };
  const results = await Promise.allSettled(asset.atlasPages.map(async (page) => {
    try {
      if (page.png !== null) {
        const texture = await embeddedPage(page, url, alphaMode, textureOptions);
        embedded.push(texture);
        return texture;
      }
      const src = new URL(page.name, url).href;
      beside.push(src);
      // Through the same loader, so the page is a texture like any other Pixi loads.
      const texture = await loader.load({
        src, data: { ...textureOptions, alphaMode, resolution: 1 },
      });
      if (!texture || !texture.source) throw new Error(`${src} did not load as a texture`);
      return texture;
    } catch (error) {
      const why = String(error?.message ?? error).replace(/\s+/g, " ");
      throw new CtexError("i/o error", `${url}: atlas page ${page.index} (${page.name}): ${why}`);
    }
  }));
  const failed = results.find((r) => r.status === "rejected");
  if (failed) {
    await release().catch(() => {});
    throw failed.reason;
  }
  return { pages: results.map((r) => r.value), release };
}

function noAtlas(label) {
  return new CtexError("no atlas", `${label}: the asset has no atlas pages (baked with ` +
                                    "--no-atlas): rebake it with ctex-bake bake");
}

/**
 * The Assets load parser of .ctex files (registered when this module is imported). Options in
 * the asset's `data`: `verification` ("structure" or "full"), `wasmUrl`, `wasmBinary`
 * (ctex.load's), `textureOptions` (TextureSource options for the pages, e.g. scaleMode).
 */
export const ctexLoader = {
  id: "ctex",
  name: "ctex", // the older PixiJS 8 releases know parsers by name, not id
  extension: {
    type: ExtensionType.LoadParser,
    priority: LoaderParserPriority.High,
    name: "ctexLoader",
  },

  test(url) {
    return url.split(/[?#]/)[0].toLowerCase().endsWith(".ctex");
  },

  async load(url, resolvedAsset, loader) {
    const data = resolvedAsset?.data ?? {};
    // Rejects with a CtexError that names the URL and says the runtime's reason.
    const asset = await ctex.load(url, {
      verification: data.verification, wasmUrl: data.wasmUrl, wasmBinary: data.wasmBinary,
    });
    let release = null;
    try {
      if (asset.atlas.pageCount === 0) throw noAtlas(url);
      let pages;
      ({ pages, release } = await loadPages(asset, url, loader, data.textureOptions ?? {}));
      const loaded = new CtexAsset(asset, pages, { label: url });
      loaded._release = release;
      return loaded;
    } catch (error) {
      if (release) await release().catch(() => {});
      asset.close();
      throw error;
    }
  },

  async unload(loaded) {
    await loaded?.destroy?.();
  },
};

extensions.add(ctexLoader);

// ---- the sprite ---------------------------------------------------------------------------

// A refusal of `verb` (a CtexError, whose message already names the call) is logged and emitted;
// anything else is a bug and goes on up.
function report(sprite, verb, error) {
  if (!(error instanceof CtexError)) throw error;
  const text = error.message.startsWith(verb) ? error.message : `${verb}: ${error.message}`;
  console.error(`ctex: ${text}`);
  sprite.emit("error", error);
  return null;
}

/**
 * A Container that shows one ctex.Player: a Sprite for the frame and, above it, one for the
 * crossfade hint's from-frame. Each step updates the player, places both sprites and emits the
 * player's events (by type, and each as "ctexevent"); verbs forward to the player and turn a
 * CtexError into console.error + an "error" event + null, never a throw into the game.
 */
export class CtexSprite extends Container {
  /**
   * `loaded`: a CtexAsset (what Assets.load gives for a .ctex). `options`: `player` (ctex
   * PlayerOptions), `startFrame` (played at once when given), `autoUpdate` (default true),
   * `ticker` (default Ticker.shared), and Container options. Throws (a CtexError) for player
   * options out of range or a closed asset: construction is not in the game loop.
   */
  constructor(loaded, options = {}) {
    const { player, startFrame, autoUpdate = true, ticker, ...containerOptions } = options;
    super(containerOptions);
    if (!loaded || !loaded.asset || !loaded.frames) {
      throw new TypeError("new CtexSprite(loaded): expected what Assets.load gives for a .ctex " +
                          "file (a CtexAsset)");
    }
    this.loaded = loaded;
    this.asset = loaded.asset;
    this.reference = loaded.reference;
    this.player = new ctex.Player(this.asset, player);
    this.ticker = ticker ?? Ticker.shared;
    this._frames = loaded.frames;
    this._anchors = loaded.anchors;
    this._frameSprite = new Sprite();
    this._hintSprite = new Sprite();
    this._frameSprite.visible = false;
    this._hintSprite.visible = false;
    this._shownFrame = -1;
    this._hintFrame = -1;
    this.addChild(this._frameSprite, this._hintSprite);
    this._autoUpdate = false;
    if (startFrame !== undefined && startFrame !== null) {
      try {
        this.player.play(startFrame);
      } catch (error) {
        this.player.destroy();
        throw error;
      }
    }
    this.state = this.player.state;
    this._draw(this.state);
    this.autoUpdate = autoUpdate;
  }

  /** True: the ticker calls step(ticker.deltaMS / 1000) every frame. False: call step(dt). */
  get autoUpdate() {
    return this._autoUpdate;
  }

  set autoUpdate(on) {
    on = Boolean(on);
    if (on === this._autoUpdate || this.destroyed) return;
    if (on) this.ticker.add(this._tick, this);
    else this.ticker.remove(this._tick, this);
    this._autoUpdate = on;
  }

  _tick(ticker) {
    this.step(ticker.deltaMS / 1000);
  }

  /**
   * Advances `dt` seconds: player.update, draw, then emits each event (by its type, then
   * "ctexevent"). Returns the SpriteState (the player's one object, rewritten every update).
   */
  step(dt) {
    try {
      const s = this.player.update(dt);
      this.state = s;
      this._draw(s);
      const events = this.player.events();
      for (let i = 0; i < events.length; i++) {
        const e = events[i];
        this.emit(e.type, e);
        this.emit("ctexevent", e);
      }
      return s;
    } catch (error) {
      report(this, "step", error);
      return this.state;
    }
  }

  // The drawing rule of ctex.d.ts's SpriteRect, with the reference point at 0,0.
  _draw(s) {
    const main = this._frameSprite, hint = this._hintSprite;
    if (s.frame < 0) {
      main.visible = false;
      hint.visible = false;
      return;
    }
    if (this._shownFrame !== s.frame) {
      this._shownFrame = s.frame;
      this._show(main, s.frame);
    }
    main.position.set(s.positionX - this.reference.x, s.positionY - this.reference.y);
    main.scale.set(s.scale, s.scale);
    main.visible = true;
    if (s.blendWeight > 0 && s.blendFromFrame >= 0) {
      if (this._hintFrame !== s.blendFromFrame) {
        this._hintFrame = s.blendFromFrame;
        this._show(hint, s.blendFromFrame);
      }
      hint.position.set(s.blendFromPositionX - this.reference.x,
                        s.blendFromPositionY - this.reference.y);
      hint.scale.set(s.blendFromScale, s.blendFromScale);
      hint.alpha = s.blendWeight;
      hint.visible = true;
    } else {
      hint.visible = false;
    }
  }

  _show(sprite, frame) {
    sprite.texture = this._frames[frame];
    sprite.anchor.set(this._anchors[2 * frame], this._anchors[2 * frame + 1]);
  }

  /** player.play(frame): a cut. Null on failure (logged, "error" emitted). */
  play(frame) {
    try {
      return this.player.play(frame);
    } catch (error) {
      return report(this, "play", error);
    }
  }

  /** player.goto(target): the request id, or null on failure. */
  goto(target) {
    try {
      return this.player.goto(target);
    } catch (error) {
      return report(this, "goto", error);
    }
  }

  /** player.gotoWithin(target, seconds): the request id, or null on failure. */
  gotoWithin(target, seconds) {
    try {
      return this.player.gotoWithin(target, seconds);
    } catch (error) {
      return report(this, "gotoWithin", error);
    }
  }

  /** player.gotoClip(clip): the request id, or null on failure. */
  gotoClip(clip) {
    try {
      return this.player.gotoClip(clip);
    } catch (error) {
      return report(this, "gotoClip", error);
    }
  }

  /** player.queue(target): the request id, or null on failure. */
  queue(target) {
    try {
      return this.player.queue(target);
    } catch (error) {
      return report(this, "queue", error);
    }
  }

  /** player.wander(clipOrFrames, options): the request id, or null on failure. */
  wander(clipOrFrames, options) {
    try {
      return this.player.wander(clipOrFrames, options);
    } catch (error) {
      return report(this, "wander", error);
    }
  }

  /** player.setSpeed(speed). Null on failure. */
  setSpeed(speed) {
    try {
      return this.player.setSpeed(speed);
    } catch (error) {
      return report(this, "setSpeed", error);
    }
  }

  /** player.setArrivalMode(mode). Null on failure. */
  setArrivalMode(mode) {
    try {
      return this.player.setArrivalMode(mode);
    } catch (error) {
      return report(this, "setArrivalMode", error);
    }
  }

  /**
   * Leaves the ticker, destroys the player and the container (`options` as Container's). The
   * frame textures stay: they belong to the CtexAsset, which other sprites may share.
   */
  destroy(options) {
    if (this.destroyed) return;
    this.autoUpdate = false;
    this.player.destroy();
    // Our sprites never take the shared textures with them, whatever `options` says.
    for (const sprite of [this._frameSprite, this._hintSprite]) {
      this.removeChild(sprite);
      sprite.destroy(false);
    }
    super.destroy(options);
  }
}
