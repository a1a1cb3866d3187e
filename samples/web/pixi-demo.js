// SPDX-License-Identifier: MIT
// The PixiJS page of the web demo (pixi.html): loads a .ctex with Assets.load, shows it as a
// CtexSprite and plays the LÖVE sample's character (character.js) on it, as samples/love/main.lua
// draws it: 800x600, the ground at 0.8 of the height, the character about half as tall.
// window.ctexDemo is what a test reads: log (the Character's lines), done, error, engine.
import * as ctex from "ctex-web";
import { CtexSprite } from "ctex-web/pixi";
import { Application, Assets, Graphics, Text } from "pixi.js";
import {
  Character, fetchKeyScript, frameLabel, madeNote, readDemoParams,
} from "./character.js";

const WIDTH = 800, HEIGHT = 600;
const GROUND = 0.8 * HEIGHT;
const STEP = 1 / 60; // scripted runs: fixed steps, the same run every time (as LÖVE's --ticks)
const HELP = "arrows walk, shift runs, space jumps, nothing: idle (wander)";
const KEYS = {
  ArrowLeft: "left", ArrowRight: "right", ShiftLeft: "lshift", ShiftRight: "rshift",
  Space: "space",
};

const demo = { log: [], done: false, error: null, engine: "pixi" };
window.ctexDemo = demo;

function log(line) {
  demo.log.push(line);
  console.log(line);
}

// The first error stays (the cause); each is printed and shown over the stage.
function fail(error) {
  const text = error instanceof Error ? error.message : String(error);
  if (demo.error === null) demo.error = text;
  console.error(`ctex pixi demo: ${text}`);
  const box = document.getElementById("error");
  box.textContent = box.hidden ? text : `${box.textContent}\n${text}`;
  box.hidden = false;
  demo.done = true;
}

window.addEventListener("error", (event) => fail(event.error ?? event.message));
window.addEventListener("unhandledrejection", (event) => fail(event.reason));

async function main() {
  const options = readDemoParams(location.search);
  const scripted = options.keys !== null || options.ticks !== null;
  const app = new Application();
  // WebGL first; the canvas renderer when the browser has none (headless, no GPU).
  await app.init({
    width: WIDTH, height: HEIGHT, background: [0.16, 0.18, 0.22], antialias: true,
    preference: ["webgl", "canvas"],
  });
  document.getElementById("stage").append(app.canvas);
  demo.renderer = app.renderer.name; // which one the browser gave ("webgl", "canvas")

  const keys = options.keys !== null ? await fetchKeyScript(options.keys) : null;
  // The parser named: a URL not ending in .ctex is still read (and refused) as an asset.
  const loaded = await Assets.load({ alias: options.asset, src: options.asset, parser: "ctex" });
  if (!loaded?.asset) throw new Error(`${options.asset}: did not load as a ctex asset`);
  const asset = loaded.asset;
  log(`ctex ${ctex.version().library}, ${options.asset}: ${asset.frameCount} frames in ` +
      `${asset.clips.length} clips, ${asset.atlas.pageCount} atlas pages${madeNote(asset)}`);

  // The character about half the window's height: `tall` is how far a frame reaches above its
  // anchor.
  let tall = 0;
  for (let f = 0; f < asset.frameCount; f++) tall = Math.max(tall, asset.sprite(f).originY);
  const zoom = Math.max(0.2, Math.min(3, 0.45 * HEIGHT / Math.max(tall, 1)));

  const sprite = new CtexSprite(loaded);
  demo.sprite = sprite; // for the tests: the verbs' errors on a live page
  sprite.autoUpdate = false; // one Character.step per frame drives it
  sprite.on("error", (error) => fail(error));
  const character = new Character(sprite, { log, width: WIDTH, seed: options.seed, keys });
  // As LÖVE: the first idle frame before the first step.
  sprite.player.play(asset.clips[character.clipOf.idle].firstFrame);

  if (!scripted) {
    const ground = new Graphics().moveTo(0, GROUND).lineTo(WIDTH, GROUND)
      .stroke({ width: 1, color: [0.3, 0.34, 0.4] });
    app.stage.addChild(ground);
  }
  app.stage.addChild(sprite);
  let hud = null;
  if (!scripted) {
    hud = new Text({
      text: "", x: 12, y: 12,
      style: { fill: [0.85, 0.87, 0.9], fontFamily: "sans-serif", fontSize: 14 },
    });
    app.stage.addChild(hud);
    listenToKeys(character);
  }

  const place = () => {
    sprite.position.set(character.x, GROUND);
    sprite.scale.set(character.facing * zoom, zoom);
  };
  place();
  let stopped = false;
  app.ticker.add((ticker) => {
    if (stopped) return;
    try {
      if (scripted) {
        character.step(STEP);
        if (options.ticks !== null && character.tick >= options.ticks) {
          stopped = true;
          demo.done = true;
        }
      } else {
        character.step(Math.min(ticker.deltaMS / 1000, 0.1));
      }
      place();
      if (hud) {
        const s = sprite.state;
        const text = `${character.mode ?? ""}  ${frameLabel(asset, s)}  ` +
                     `${s.blendWeight > 0 ? "crossfade" : ""}\n${HELP}`;
        if (hud.text !== text) hud.text = text;
      }
    } catch (error) {
      stopped = true;
      fail(error);
    }
  });
}

function listenToKeys(character) {
  const held = new Set();
  const change = (event, down) => {
    const key = KEYS[event.code];
    if (key === undefined) return;
    event.preventDefault(); // no page scroll on space and arrows
    if (down && event.repeat) return; // as LÖVE: no key repeat
    if (down) held.add(key);
    else held.delete(key);
    character.setKey(key, down);
  };
  window.addEventListener("keydown", (event) => change(event, true));
  window.addEventListener("keyup", (event) => change(event, false));
  // Keys let go outside the page would stay held.
  window.addEventListener("blur", () => {
    for (const key of held) character.setKey(key, false);
    held.clear();
  });
}

main().catch(fail);
