// SPDX-License-Identifier: MIT
// ctex for Phaser 3: a loader file type (this.load.ctex) that opens a .ctex asset and makes its
// atlas pages textures, and a game object (this.add.ctexSprite) that plays it. It does not import
// Phaser: installCtex(Phaser) extends the Phaser it is given, bundled or a global script.
//
//   import Phaser from "phaser";                   // or window.Phaser, or import * as Phaser
//   import { installCtex } from "ctex-web/phaser";
//   installCtex(Phaser);                           // before new Phaser.Game(...)
//   // in a scene:
//   preload() { this.load.ctex("hero", "hero.ctex"); }
//   create() {
//     const hero = this.add.ctexSprite(400, 480, "hero", { startFrame: "idle:0" });
//     hero.gotoClip("Run");
//     hero.on("arrived", (e) => console.log("at", e.frame));
//   }
//
// The asset goes into the custom cache "ctex" (scene.cache.custom.ctex.get(key)); page p is the
// texture `${key}:page${p}`, with one frame per ctex frame, named by its index ("0", "1", ...):
// the drawn frames and then the made ones (inbetweens, which a SpriteState shows too).
import * as ctex from "./ctex.js";

/** The name of the custom cache (game.cache.custom[CACHE_NAME]) that holds the opened assets. */
export const CACHE_NAME = "ctex";

/** The texture key of atlas page `page` of the asset loaded under `key`. */
export function pageTextureKey(key, page) {
  return `${key}:page${page}`;
}

// One set of classes per Phaser (a page may hold two builds of it).
const installs = new WeakMap();
// Per asset: its reference point, frame names (strings made once, not every tick).
const assetInfo = new WeakMap();
// Caches already wired to close what they drop.
const wiredCaches = new WeakSet();

const ABSOLUTE_URL = /^(?:blob:|data:|capacitor:\/\/|https?:\/\/|\/\/)/;
// Rounds of events() per step: a listener's verb may queue more, polled in the same step (as the
// LÖVE sample's poll loop does); the bound only stops a listener that never settles.
const EVENT_ROUNDS = 16;

function isCtexError(error) {
  return error instanceof ctex.CtexError || (error !== null && typeof error === "object" &&
                                              error.name === "CtexError");
}

function info(asset) {
  let entry = assetInfo.get(asset);
  if (entry === undefined) {
    entry = {
      reference: asset.referencePoint, // placed at the game object's position
      // Drawn and made frames: state.frame may be either.
      frameNames: Array.from({ length: asset.shownFrameCount }, (_, f) => String(f)),
      sprites: new Set(), // the live CtexSprites, told when the asset goes
    };
    assetInfo.set(asset, entry);
  }
  return entry;
}

// The custom cache of a game, made on first use; dropping an entry (cache.remove, the game's
// end) closes the asset, its players and its page textures.
function assetCache(Phaser, game) {
  const cache = game.cache.addCustom(CACHE_NAME);
  if (!wiredCaches.has(cache)) {
    wiredCaches.add(cache);
    // BaseCache's "remove" event passes no data (it reads entry.data of the data itself), so
    // the assets are tracked here.
    const assets = new Map();
    cache.events.on(Phaser.Cache.Events.ADD, (_cache, key, asset) => {
      if (asset instanceof ctex.Asset) assets.set(key, asset);
    });
    cache.events.on(Phaser.Cache.Events.REMOVE, (_cache, key) => {
      const asset = assets.get(key);
      assets.delete(key);
      if (asset) dropAsset(game.textures, key, asset);
    });
    game.events.once(Phaser.Core.Events.DESTROY, () => {
      for (const asset of assets.values()) asset.close();
      assets.clear();
    });
  }
  return cache;
}

function dropAsset(textures, key, asset) {
  for (const sprite of [...info(asset).sprites]) sprite._assetDropped();
  for (let p = 0; p < asset.atlas.pageCount; p++) {
    const page = pageTextureKey(key, p);
    if (textures && textures.exists(page)) textures.remove(page);
  }
  asset.close();
}

function documentUrl() {
  return globalThis.document?.baseURI ?? globalThis.location?.href ?? "http://localhost/";
}

// PNG bytes as a data: URL, which Phaser's ImageFile loads through an <img>.
function pngDataUrl(bytes) {
  let text = "";
  for (let i = 0; i < bytes.length; i += 0x8000) {
    text += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  }
  return `data:image/png;base64,${btoa(text)}`;
}

function describe(error) {
  if (isCtexError(error)) return `${error.message} [${error.status}]`;
  return error instanceof Error ? error.message : String(error);
}

function makeClasses(Phaser) {
  const { Loader } = Phaser;
  const LoaderEvents = Loader.Events;

  /** The asset itself: fetched and opened by ctex.load, then checked for what a sprite needs. */
  class CtexAssetFile extends Loader.File {
    constructor(loader, key, url, options) {
      super(loader, {
        type: "ctexdata",
        cache: assetCache(Phaser, loader.systems.game),
        extension: "ctex",
        key,
        url,
      });
      this._loadOptions = options;
      /** The CtexError (or Error) the load failed with, for a "loaderror" listener. */
      this.ctexError = null;
      /** The asset's absolute URL, which page names resolve against. */
      this.href = "";
      /** Each atlas page's URL: beside the asset, or a data: URL of the embedded bytes. */
      this._pageUrls = [];
    }

    // ctex.load fetches (and verifies) the bytes itself, so Phaser's XHR is not used: its
    // xhrSettings do not apply; maxRetries does, for network errors.
    load() {
      this.state = Loader.FILE_LOADING;
      const url = String(this.url);
      this.src = ABSOLUTE_URL.test(url) ? url : this.loader.baseURL + url;
      let href;
      try {
        href = new URL(this.src, documentUrl()).href;
      } catch {
        href = this.src;
      }
      this.href = href;
      ctex.load(href, this._loadOptions).then(
          (asset) => this._opened(asset),
          (error) => this._failed(error));
    }

    _opened(asset) {
      if (!this.loader || !this.loader.inflight) {
        asset.close(); // the game or scene went away meanwhile
        return;
      }
      try {
        if (asset.atlas.pageCount === 0) {
          throw new ctex.CtexError("no atlas", `${this.href} has no atlas pages: a CtexSprite ` +
                                   "draws from them (bake without --no-atlas)");
        }
        const textures = this.loader.textureManager;
        this._pageUrls = asset.atlasPages.map((page) => {
          const key = pageTextureKey(this.key, page.index);
          if (textures.exists(key)) throw new Error(`the texture "${key}" exists already`);
          if (page.png) return pngDataUrl(page.png);
          return new URL(page.name, this.href).href;
        });
        info(asset);
      } catch (error) {
        asset.close();
        this._failed(error);
        return;
      }
      this.data = asset;
      this.state = Loader.FILE_LOADED;
      this.percentComplete = 1;
      this.loader.emit(LoaderEvents.FILE_PROGRESS, this, 1);
      this.loader.nextFile(this, true);
    }

    _failed(error) {
      if (!this.loader || !this.loader.inflight) return;
      // Retried as Phaser retries: a network error, not an HTTP error status.
      if (this.retryAttempts > 0 && isCtexError(error) && error.status === "i/o error" &&
          !/: HTTP \d{3}\b/.test(error.message)) {
        this.retryAttempts--;
        this.load();
        return;
      }
      this.ctexError = error;
      // The runtime's message usually starts with the URL already; name it once.
      const message = describe(error).replace(`${this.href}: `, "");
      console.error(`ctex: cannot load "${this.key}" from ${this.href}: ${message}`);
      this.loader.nextFile(this, false);
    }
  }

  /**
   * this.load.ctex: the asset, then its atlas pages as images; when all are in, the pages become
   * textures (one frame per ctex frame) and the asset goes into the "ctex" cache.
   */
  class CtexFile extends Loader.MultiFile {
    constructor(loader, key, url, options = {}) {
      const { textureXhrSettings, ...loadOptions } = options;
      const data = new CtexAssetFile(loader, key, url ?? `${key}.ctex`, loadOptions);
      super(loader, "ctex", key, [data]);
      this.dataFile = data;
      this.config.textureXhrSettings = textureXhrSettings;
      /** The opened asset (once its file is in), until it is cached or dropped. */
      this.asset = null;
      this._reported = new Set();
      // Phaser destroys a finished MultiFile (this.loader = null) before the loader's COMPLETE.
      this._ctexLoader = loader;
      loader.on(LoaderEvents.FILE_LOAD_ERROR, this._onLoadError, this);
      loader.once(LoaderEvents.COMPLETE, this._onLoaderComplete, this);
    }

    onFileComplete(file) {
      super.onFileComplete(file);
      if (file !== this.dataFile) return;
      this.asset = file.data;
      const loader = this.loader, prefix = loader.prefix;
      // The page keys are already final (the loader's prefix is in this.key).
      loader.setPrefix("");
      try {
        file._pageUrls.forEach((url, page) => {
          const image = new Loader.FileTypes.ImageFile(
              loader, pageTextureKey(this.key, page), url, this.config.textureXhrSettings);
          image.ctexPage = page;
          this.addToMultiFile(image);
          loader.addFile(image);
        });
      } finally {
        loader.setPrefix(prefix);
      }
    }

    // A page that did not load (HTTP error) or did not decode: named with its URL.
    _pageFailed(file, reason) {
      if (this._reported.has(file)) return;
      this._reported.add(file);
      const where = file.src?.startsWith("data:") ? "embedded in the asset" : file.src || file.url;
      file.ctexError =
          new Error(`atlas page ${file.ctexPage} of "${this.key}" (${where}): ${reason}`);
      console.error(`ctex: cannot load ${file.ctexError.message}`);
    }

    _onLoadError(file) {
      if (file.multiFile !== this || file === this.dataFile) return;
      const status = file.xhrLoader?.status;
      this._pageFailed(file, status ? `HTTP ${status}` : "it did not load");
    }

    onFileFailed(file) {
      // Phaser calls it twice for a file that fails to process.
      if (this._reported.has(file)) return;
      super.onFileFailed(file);
      if (file === this.dataFile) return;
      this._pageFailed(file, "not an image the browser decodes");
      // Phaser reports only download errors as loaderror; a bad page is a failed load too.
      this.loader.emit(LoaderEvents.FILE_LOAD_ERROR, file);
    }

    addToCache() {
      if (!this.isReadyToProcess()) return;
      const textures = this.loader.textureManager, game = this.loader.systems.game;
      const asset = this.asset, pages = [];
      for (const file of this.files) {
        if (file === this.dataFile) continue;
        const texture = textures.addImage(file.key, file.data);
        if (texture === null) {
          for (const added of pages) textures.remove(added);
          console.error(`ctex: cannot load "${this.key}": the texture "${file.key}" exists`);
          return;
        }
        pages[file.ctexPage] = texture;
      }
      // The made frames (inbetweens) after the drawn ones: state.frame shows both.
      for (let f = 0; f < asset.shownFrameCount; f++) {
        const r = asset.sprite(f);
        pages[r.page].add(String(f), 0, r.x, r.y, r.width, r.height);
      }
      if (asset.atlas.premultiplied) premultipliedPages(game, this.key, pages);
      assetCache(Phaser, game).add(this.key, asset);
      this.asset = null; // the cache owns it now
      this.complete = true;
    }

    _onLoaderComplete() {
      this._ctexLoader.off(LoaderEvents.FILE_LOAD_ERROR, this._onLoadError, this);
      // Something failed (already reported): nothing of the asset stays.
      if (this.asset) {
        this.asset.close();
        this.asset = null;
      }
    }
  }

  // Premultiplied pages: WebGL uploads them as they are (Phaser otherwise premultiplies on
  // upload) and its blend is the premultiplied one, so they draw right; canvas cannot.
  function premultipliedPages(game, key, pages) {
    let straight = false;
    for (const texture of pages) {
      const gl = texture.source[0].glTexture;
      if (!gl || typeof gl.update !== "function") {
        straight = true;
        continue;
      }
      gl.pma = false;
      gl.update(gl.pixels, gl.width, gl.height, gl.flipY, gl.wrapS, gl.wrapT, gl.minFilter,
                gl.magFilter, gl.format);
    }
    if (straight || game.renderer?.type !== Phaser.WEBGL) {
      console.warn(`ctex: "${key}" has premultiplied atlas pages, which Phaser's canvas ` +
                   "renderer draws as straight alpha (dark edges): use WebGL, or bake without " +
                   "--premultiplied");
    }
  }

  /**
   * A playing ctex asset: a Container (source pixels, the asset's reference point at 0, 0)
   * holding the frame image and, above it, the crossfade hint's from-frame image.
   */
  class CtexSprite extends Phaser.GameObjects.Container {
    constructor(scene, x, y, key, options = {}) {
      super(scene, x, y);
      this.type = "CtexSprite";
      const asset = scene.sys.cache.custom[CACHE_NAME]?.get(key);
      if (!(asset instanceof ctex.Asset)) {
        throw new Error(`ctex: no asset "${key}" in the cache: load it in preload with ` +
                        `this.load.ctex("${key}", url) (or its load failed: see the console)`);
      }
      /** The texture key the asset was loaded under. */
      this.key = key;
      this.asset = asset;
      const { reference, frameNames, sprites } = info(asset);
      this.reference = reference;
      this._frameNames = frameNames;
      this._dropped = false;
      this._pageKeys = asset.atlasPages.map((page) => pageTextureKey(key, page.index));
      this.player = new ctex.Player(asset, options.player);
      this.state = this.player.state;
      this.autoUpdate = options.autoUpdate ?? true;
      this.frameImage = new Phaser.GameObjects.Image(scene, 0, 0, this._pageKeys[0]);
      this.blendImage = new Phaser.GameObjects.Image(scene, 0, 0, this._pageKeys[0]);
      this.frameImage.setVisible(false);
      this.blendImage.setVisible(false);
      this.add([this.frameImage, this.blendImage]);
      sprites.add(this);
      if (options.startFrame !== undefined && this.play(options.startFrame) !== null) {
        this.draw(this.player.state);
      }
    }

    addedToScene() {
      super.addedToScene();
      this.scene.sys.updateList.add(this);
    }

    removedFromScene() {
      super.removedFromScene();
      this.scene.sys.updateList.remove(this);
    }

    preUpdate(_time, delta) {
      if (this.autoUpdate) this.step(delta / 1000);
    }

    /** Advances dt seconds, draws, emits the events; never throws a CtexError. */
    step(dt) {
      if (this._dropped) return this.state;
      try {
        this.state = this.player.update(dt);
        this.draw(this.state);
        for (let round = 0; round < EVENT_ROUNDS; round++) {
          const events = this.player.events();
          if (events.length === 0) break;
          for (const e of events) {
            this.emit(e.type, e);
            this.emit("ctexevent", e);
          }
        }
      } catch (error) {
        if (!isCtexError(error)) throw error;
        this._report(error);
      }
      return this.state;
    }

    // The drawing rule: each image is one frame's rect, its anchor (the frame's origin) placed
    // at the state's position less the reference point, scaled by the state's scale.
    draw(s) {
      if (s.frame < 0) {
        this.frameImage.setVisible(false);
        this.blendImage.setVisible(false);
        return;
      }
      this._show(this.frameImage, s.frame, s.positionX, s.positionY, s.scale, 1);
      if (s.blendWeight > 0 && s.blendFromFrame >= 0) {
        this._show(this.blendImage, s.blendFromFrame, s.blendFromPositionX, s.blendFromPositionY,
                   s.blendFromScale, s.blendWeight);
      } else {
        this.blendImage.setVisible(false);
      }
    }

    _show(image, frame, x, y, scale, alpha) {
      const r = this.asset.sprite(frame);
      if (r.width === 0 || r.height === 0) {
        image.setVisible(false); // a blank frame: nothing to draw
        return;
      }
      const texture = this._pageKeys[r.page], name = this._frameNames[frame];
      if (image.texture.key !== texture) image.setTexture(texture, name);
      else if (image.frame.name !== name) image.setFrame(name);
      image.setOrigin(r.originX / r.width, r.originY / r.height);
      image.setPosition(x - this.reference.x, y - this.reference.y);
      image.setScale(scale);
      image.setAlpha(alpha);
      image.setVisible(true);
    }

    // The runtime's message names the call already ("gotoClip: ...", "update(-1): ...").
    _report(error) {
      console.error(`ctex: CtexSprite "${this.key}": ${describe(error)}`);
      this.emit("error", error);
    }

    // A verb of the player: its result, or null (reported) when it throws a CtexError.
    _forward(call) {
      try {
        return call();
      } catch (error) {
        if (!isCtexError(error)) throw error;
        this._report(error);
        return null;
      }
    }

    play(frame) {
      return this._forward(() => this.player.play(frame));
    }

    goto(target) {
      return this._forward(() => this.player.goto(target));
    }

    gotoWithin(target, seconds) {
      return this._forward(() => this.player.gotoWithin(target, seconds));
    }

    gotoClip(clip) {
      return this._forward(() => this.player.gotoClip(clip));
    }

    queue(target) {
      return this._forward(() => this.player.queue(target));
    }

    wander(clipOrFrames, options) {
      return this._forward(() => this.player.wander(clipOrFrames, options));
    }

    setSpeed(speed) {
      return this._forward(() => this.player.setSpeed(speed));
    }

    setArrivalMode(mode) {
      return this._forward(() => this.player.setArrivalMode(mode));
    }

    // The asset left the cache (its textures and player are going): draw nothing from now on.
    _assetDropped() {
      this._dropped = true;
      for (const image of [this.frameImage, this.blendImage]) {
        image.setTexture("__MISSING");
        image.setVisible(false);
      }
      info(this.asset).sprites.delete(this);
      this._report(new ctex.CtexError("invalid argument", `the asset "${this.key}" was removed ` +
                                     "from the cache: this sprite no longer plays"));
    }

    preDestroy() {
      super.preDestroy();
      info(this.asset).sprites.delete(this);
      this.player.destroy();
    }
  }

  return { CtexSprite, CtexFile };
}

/**
 * Extends `Phaser` (the namespace: `import Phaser from "phaser"`, `import * as Phaser`, or
 * window.Phaser) with this.load.ctex and this.add.ctexSprite; returns its classes. Call it
 * before new Phaser.Game; calling it again with the same Phaser returns the same classes.
 */
export function installCtex(Phaser) {
  if (!Phaser || !Phaser.Loader || !Phaser.GameObjects || !Phaser.Loader.MultiFile) {
    throw new TypeError("installCtex(Phaser): expected the Phaser 3 namespace");
  }
  let classes = installs.get(Phaser);
  if (classes !== undefined) return classes;
  classes = makeClasses(Phaser);
  const { CtexSprite, CtexFile } = classes;

  // load.ctex(key, url?, options?), or load.ctex({ key, url, ...options }), or an array of those.
  function loadCtex(key, url, options = {}) {
    const entries = Array.isArray(key) ? key : [typeof key === "object" ? key : { key, url }];
    for (const { key: k, url: u, ...rest } of entries) {
      const file = new CtexFile(this, k, u, { ...options, ...rest });
      this.addFile(file.files);
    }
    return this;
  }
  Phaser.Loader.FileTypesManager.register("ctex", loadCtex);
  // Loaders made before this call did not get it from the FileTypesManager.
  const loaderPrototype = Phaser.Loader.LoaderPlugin.prototype;
  if (!Object.prototype.hasOwnProperty.call(loaderPrototype, "ctex")) {
    loaderPrototype.ctex = loadCtex;
  }

  Phaser.GameObjects.GameObjectFactory.register("ctexSprite", function (x, y, key, options) {
    return this.displayList.add(new CtexSprite(this.scene, x, y, key, options));
  });
  installs.set(Phaser, classes);
  return classes;
}
