// SPDX-License-Identifier: MIT
// The web demo in Phaser 3 (phaser.html): the LÖVE sample (samples/love/main.lua) as one Phaser
// scene over ctex-web/phaser: the same window, ground, zoom and log, the game logic of
// character.js. With ?keys=SCRIPT it plays the key script at fixed 1/60 s ticks (no HUD), and
// with ?ticks=N it stops after N ticks; window.ctexDemo tells a test how it went.
import * as Phaser from "phaser";
import * as ctex from "ctex-web";
import { CACHE_NAME, installCtex } from "ctex-web/phaser";
import {
  Character, fetchKeyScript, frameLabel, madeNote, readDemoParams,
} from "./character.js";

const WIDTH = 800;
const HEIGHT = 600;
const GROUND = 0.8 * HEIGHT;
const KEY_NAMES = {
  ArrowLeft: "left", ArrowRight: "right", ShiftLeft: "lshift", ShiftRight: "rshift",
  Space: "space",
};
const HELP = "arrows walk, shift runs, space jumps, nothing: idle (wander)";

const demo = { log: [], done: false, error: null, engine: "phaser" };
window.ctexDemo = demo;

function log(line) {
  demo.log.push(line);
  console.log(line);
}

// Any error ends the run: it is kept for a test, logged, and shown over the canvas.
function fail(message) {
  if (demo.error === null) demo.error = message;
  console.error(`ctex phaser demo: ${message}`);
  const box = document.getElementById("error");
  box.textContent += (box.textContent ? "\n" : "") + message;
  box.hidden = false;
  demo.done = true;
}

window.addEventListener("error", (event) => fail(event.message || String(event.error)));
window.addEventListener("unhandledrejection", (event) => {
  fail(event.reason instanceof Error ? event.reason.message : String(event.reason));
});

class DemoScene extends Phaser.Scene {
  constructor(options, script) {
    super("ctex-demo");
    this.options = options;
    this.script = script;
    // As LÖVE under --ticks: fixed steps and no HUD; a key script replaces the keyboard.
    this.scripted = options.keys !== null || options.ticks !== null;
    this.running = false;
  }

  preload() {
    this.failedFiles = [];
    this.load.on(Phaser.Loader.Events.FILE_LOAD_ERROR, (file) => this.failedFiles.push(file));
    this.load.ctex("hero", this.options.asset);
  }

  create() {
    const asset = this.cache.custom[CACHE_NAME]?.get("hero");
    if (!asset) {
      fail(`cannot load the asset: ${this.loadError()}`);
      return;
    }
    try {
      this.start(asset);
    } catch (error) {
      fail(error instanceof Error ? error.message : String(error));
    }
  }

  // What the failed files say (ctex-web/phaser puts the error on each; read once loading is
  // over, since a "loaderror" listener may run before the one that sets it).
  loadError() {
    const file = this.failedFiles[0];
    if (!file) return `${this.options.asset} (see the console)`;
    const error = file.ctexError;
    if (!error) return `${file.type} "${file.key}" did not load (${file.src})`;
    return `${error.message}${error.status ? ` [${error.status}]` : ""}`;
  }

  start(asset) {
    let tall = 0; // how far the sprite reaches above its anchor
    for (let f = 0; f < asset.frameCount; f++) tall = Math.max(tall, asset.sprite(f).originY);
    // The character about half the window's height.
    this.zoom = Math.max(0.2, Math.min(3, 0.45 * HEIGHT / Math.max(tall, 1)));
    log(`ctex ${ctex.version().library}, ${this.options.asset}: ${asset.frameCount} frames in ` +
        `${asset.clips.length} clips, ${asset.atlas.pageCount} atlas pages${madeNote(asset)}`);

    if (!this.scripted) {
      this.add.graphics().lineStyle(1, 0x4d5766, 1).lineBetween(0, GROUND, WIDTH, GROUND);
    }
    const sprite = this.add.ctexSprite(WIDTH / 2, GROUND, "hero");
    demo.sprite = sprite; // for the tests: the verbs' errors on a live page
    sprite.autoUpdate = false; // Character.step steps it, once per tick
    sprite.on("error", (error) => {
      this.running = false;
      fail(`ctex: ${error.message}`);
    });
    this.sprite = sprite;
    // Character's constructor only reads the clips (and logs them, after the line above, as
    // LÖVE does); the first frame of its idle clip is played before the first step, as LÖVE's
    // love.load does.
    this.character = new Character(sprite, {
      log, width: WIDTH, seed: this.options.seed, keys: this.script,
    });
    sprite.player.play(asset.clips[this.character.clipOf.idle].firstFrame);
    this.place();

    if (!this.scripted) {
      this.hud = this.add.text(12, 12, "", {
        fontFamily: "sans-serif", fontSize: "13px", color: "#d9dee6", lineSpacing: 2,
      });
      this.listenToKeys();
    }
    this.running = true;
    if (this.options.ticks === 0) this.finish();
  }

  listenToKeys() {
    const keyboard = this.input.keyboard;
    const codes = Phaser.Input.Keyboard.KeyCodes;
    keyboard.addCapture([codes.LEFT, codes.RIGHT, codes.SHIFT, codes.SPACE]);
    const change = (down) => (event) => {
      const name = KEY_NAMES[event.code];
      if (name && !event.repeat) this.character.setKey(name, down);
    };
    keyboard.on("keydown", change(true));
    keyboard.on("keyup", change(false));
    // Keys released while the page had no focus would stay held.
    this.game.events.on(Phaser.Core.Events.BLUR, () => {
      for (const name of Object.values(KEY_NAMES)) this.character.setKey(name, false);
    });
  }

  update(_time, delta) {
    if (!this.running) return;
    try {
      // Scripted: exactly one 1/60 s tick per frame, the same run every time (LÖVE's --ticks).
      const dt = this.scripted ? 1 / 60 : Math.min(delta / 1000, 0.1);
      const s = this.character.step(dt);
      this.place();
      if (this.hud) this.showHud(s);
      if (this.options.ticks !== null && this.character.tick >= this.options.ticks) this.finish();
    } catch (error) {
      this.running = false;
      fail(error instanceof Error ? error.message : String(error));
    }
  }

  // The object at (x, ground) with the reference point on it, mirrored when facing left.
  place() {
    const { character, zoom } = this;
    this.sprite.setPosition(character.x, GROUND);
    this.sprite.setScale(character.facing * zoom, zoom);
  }

  showHud(s) {
    const where = s.frame >= 0 ? frameLabel(this.sprite.asset, s) : "";
    this.hud.setText(`${this.character.mode ?? ""}  ${where}  ` +
                     `${s.blendWeight > 0 ? "crossfade" : ""}\n${HELP}`);
  }

  finish() {
    this.running = false;
    demo.done = true;
  }
}

async function main() {
  installCtex(Phaser);
  const options = readDemoParams(location.search);
  const script = options.keys ? await fetchKeyScript(options.keys) : null;
  new Phaser.Game({
    type: Phaser.AUTO,
    width: WIDTH,
    height: HEIGHT,
    parent: "game",
    backgroundColor: "#292e38", // LÖVE's clear colour (0.16, 0.18, 0.22)
    banner: false,
    audio: { noAudio: true },
    scene: new DemoScene(options, script),
  });
}

main().catch((error) => fail(error instanceof Error ? error.message : String(error)));
