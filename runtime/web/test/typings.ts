// SPDX-License-Identifier: MIT
// A TypeScript consumer of the three typings (ctex.d.ts, phaser.d.ts, pixi.d.ts): `tsc -p
// runtime/web` type-checks it under ctest (ctex_web_typings), so a typing that drifts from how the
// API is used fails. Never run; only compiled.
import Phaser from "phaser";
import * as ctex from "../src/ctex.js";
import { installCtex, pageTextureKey, CACHE_NAME } from "../src/phaser.js";
import type { CtexSprite, CtexAssetFile } from "../src/phaser.js";

const { CtexSprite: SpriteClass } = installCtex(Phaser);

class PhaserDemo extends Phaser.Scene {
  hero?: CtexSprite;
  preload(): void {
    this.load.ctex("hero", "/asset/sprite.ctex", { verification: "full" });
    this.load.ctex({ key: "other", url: "other.ctex" }).ctex([{ key: "a" }, { key: "b" }]);
    this.load.on("loaderror", (file: Phaser.Loader.File) => {
      const error = (file as CtexAssetFile).ctexError;
      if (error instanceof ctex.CtexError) console.log(error.status);
    });
  }
  create(): void {
    const asset: ctex.Asset | undefined = this.cache.custom[CACHE_NAME].get("hero");
    if (!asset) return;
    const hero = this.add.ctexSprite(400, 480, "hero", { autoUpdate: false, player: { speed: 1 } });
    hero.on("arrived", (e) => console.log(e.frame, e.target));
    hero.on("ctexevent", (e) => console.log(e.type));
    hero.on("error", (error) => console.log(error.status));
    hero.once("clip_ended", (e) => console.log(e.clip));
    const id: number | null = hero.gotoClip("walk");
    hero.wander(["walk:0", 3], { seed: 2n });
    hero.play("wave:0");
    hero.setArrivalMode("loop-clip");
    const s: ctex.SpriteState = hero.step(1 / 60);
    const frame: number = hero.state.frame;
    console.log(id, s.blendWeight, frame, hero.reference.x, hero.player.pendingTargets,
                hero.asset.frameCount, pageTextureKey("hero", 0), hero.frameImage.alpha);
    hero.setScale(-2, 2);
    const container: Phaser.GameObjects.Container = hero;
    const other = new SpriteClass(this, 0, 0, "hero", { startFrame: 0 });
    this.add.existing(other);
    this.cameras.main.startFollow(container);
    this.hero = hero;
  }
}
new Phaser.Game({ type: Phaser.AUTO, width: 800, height: 600, scene: PhaserDemo });

import { Application, Assets, Ticker } from "pixi.js";
import { CtexAsset, CtexSprite as PixiCtexSprite, ctexLoader } from "../src/pixi.js";

async function pixiDemo(): Promise<void> {
  const app = new Application();
  await app.init({ width: 800, height: 600, preference: "webgl" });
  const hero: CtexAsset = await Assets.load<CtexAsset>("hero.ctex");
  const again = await Assets.load<CtexAsset>({ src: "hero.ctex", data: { verification: "full" } });
  const sprite = new PixiCtexSprite(hero, { startFrame: "idle:0", player: { mixTime: 0.1 },
                                        ticker: Ticker.shared, x: 10 });
  sprite.on("arrived", (e) => console.log(e.frame, e.request));
  sprite.on("error", (err) => console.log(err.status));
  sprite.on("ctexevent", (e: ctex.PlayerEvent) => console.log(e.type));
  sprite.once("clip_ended", (e) => console.log(e.clipName));
  sprite.on("added", () => {});
  const id: number | null = sprite.gotoClip("Run");
  const w: number | null = sprite.wander(0, { seed: 3n });
  sprite.setArrivalMode("play-on");
  sprite.autoUpdate = false;
  const s: ctex.SpriteState = sprite.step(1 / 60);
  console.log(id, w, s.frame, sprite.reference.x, sprite.player.pendingTargets,
              hero.frames.length, hero.texture("idle:0").width, again.asset.frameCount,
              ctexLoader.test("a.ctex"));
  app.stage.addChild(sprite);
  sprite.destroy({ children: true });
  await Assets.unload("hero.ctex");
  const own = new CtexAsset(hero.asset, hero.pages);
  await own.destroy();
}
void pixiDemo();
import { extensions } from "pixi.js";
extensions.add(ctexLoader);

// The core API alone.
async function core(): Promise<void> {
  await ctex.init({ wasmUrl: "/ctex/ctex_wasm.wasm" });
  const asset: ctex.Asset = await ctex.load(new Uint8Array(16), { verification: "structure" });
  const player = new ctex.Player(asset, { arrival: "loop-clip", mixTime: 0.1, gotoWithinBudget: true });
  player.play(asset.findFrame("walk:0"));
  const request: number = player.gotoWithin("run:3", 0.4);
  const state: ctex.SpriteState = player.update(1 / 60);
  const rect: ctex.SpriteRect = asset.sprite(state.frame);
  // A made frame (an inbetween) on screen: drawn from the atlas like any frame.
  const made: boolean = asset.isMade(state.frame) && asset.frame(state.frame).made;
  const counts: number = asset.frameCount + asset.madeFrameCount - asset.shownFrameCount;
  const path: Int32Array = asset.findPath(0, 1);
  for (const e of player.events()) {
    const type: ctex.EventTypeName = e.type;
    if (type === ctex.EventType.FRAME_EVENT) console.log(e.eventName);
  }
  try {
    player.goto("nosuch:0");
  } catch (error) {
    if (error instanceof ctex.CtexError) {
      const status: ctex.StatusName = error.status;
      console.log(status);
    }
  }
  console.log(request, rect.originX, path.length, asset.atlasPages[0]?.png, ctex.version().format,
              made, counts);
  player.destroy();
  asset.close();
}
void core();
