// SPDX-License-Identifier: MIT
// The web demo under ctest (samples/web/CMakeLists.txt): headless Chromium (Debian's, through
// puppeteer-core) plays the Phaser and the PixiJS page with the LÖVE sample's key script on the
// LÖVE test's asset, and checks for each page that
//   - the wasm runtime and the page reported no error (console, uncaught exceptions),
//   - its log of states ("tick T ..." lines) is the LÖVE run's, line for line: the native run,
//   - the character is in the expected mode and clip after each key (as run_test.sh checks LÖVE),
//   - the screenshot shows the character drawn on stage, inside the canvas;
// then has each page draw a made frame (an inbetween) of the demo's asset, baked with
// --inbetweens: the engine's texture of that frame on screen, the character drawn;
// then loads each page with bad assets (a 404, a page that is not an asset, an older format, a
// truncated file) and checks each is a clear error on the page and its console, the page running.
//
//   node browser_test.mjs --chromium PATH --package DIR --asset-dir DIR --native-log LOG
//                         --golden DIR --demo-dir DIR --out DIR
import { copyFileSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

import { makeServer } from "./serve.mjs";

const here = fileURLToPath(new URL(".", import.meta.url));
const puppeteerPath = resolve(here, "..", "..", "runtime", "web", "node_modules", "puppeteer-core",
                              "lib", "esm", "puppeteer", "puppeteer-core.js");
const { default: puppeteer } = await import(puppeteerPath);

function parseArgs(argv) {
  const options = {};
  for (let i = 0; i < argv.length; i += 2) {
    const name = argv[i].replace(/^--/, "").replace(/-([a-z])/g, (_, c) => c.toUpperCase());
    options[name] = argv[i + 1];
  }
  for (const name of ["chromium", "package", "assetDir", "nativeLog", "golden", "demoDir", "out"]) {
    if (!options[name]) throw new Error(`browser_test.mjs: --${name} is missing`);
  }
  return options;
}

const options = parseArgs(process.argv.slice(2));
mkdirSync(options.out, { recursive: true });
const failures = [];
let checks = 0;
function check(ok, what) {
  checks++;
  if (!ok) {
    failures.push(what);
    console.log(`FAIL: ${what}`);
  }
}

// Bad assets, served from the output folder under /bad/.
const bad = join(options.out, "bad");
mkdirSync(bad, { recursive: true });
copyFileSync(join(options.golden, "sprite_v4.ctex"), join(bad, "older.ctex"));
const good = readFileSync(join(options.assetDir, "sprite.ctex"));
writeFileSync(join(bad, "truncated.ctex"), good.subarray(0, good.length >> 1));

const server = makeServer({ packageDir: options.package, assetDir: options.assetDir,
                            extra: [["/bad/", bad], ["/demo/", options.demoDir]] });
await new Promise((done) => server.listen(0, "127.0.0.1", done));
const origin = `http://127.0.0.1:${server.address().port}`;

const browser = await puppeteer.launch({
  executablePath: options.chromium,
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--disable-quic", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
         "--window-size=800,600"],
  userDataDir: join(options.out, "profile"),
});

// Opens `path`, waits for window.ctexDemo.done; returns the demo's record and what the console
// and the page reported.
async function play(path, timeout = 120000) {
  const page = await browser.newPage();
  await page.setViewport({ width: 800, height: 600 });
  const consoleErrors = [], pageErrors = [];
  page.on("console", (message) => {
    if (message.type() === "error") consoleErrors.push(message.text());
  });
  page.on("pageerror", (error) => pageErrors.push(String(error)));
  await page.goto(`${origin}${path}`, { waitUntil: "load" });
  let demo;
  try {
    await page.waitForFunction(() => window.ctexDemo && window.ctexDemo.done, { timeout });
    demo = await page.evaluate(() => ({ log: window.ctexDemo.log, error: window.ctexDemo.error,
                                        text: document.body.innerText }));
  } catch (error) {
    demo = { log: [], error: `the page never finished: ${error.message}`, text: "" };
  }
  return { page, demo, consoleErrors, pageErrors };
}

// The screenshot's drawn pixels: decoded in the page (no image library here), every pixel that
// differs from the top-left (background) colour by more than 4 % counted, with their bounds.
async function drawnPixels(page, png) {
  return page.evaluate(async (base64) => {
    const image = new Image();
    image.src = `data:image/png;base64,${base64}`;
    await image.decode();
    const canvas = document.createElement("canvas");
    canvas.width = image.width;
    canvas.height = image.height;
    const context = canvas.getContext("2d");
    context.drawImage(image, 0, 0);
    const { data, width, height } = context.getImageData(0, 0, image.width, image.height);
    const [r0, g0, b0] = data;
    let count = 0, x0 = width, y0 = height, x1 = -1, y1 = -1;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const i = 4 * (y * width + x);
        const d = Math.max(Math.abs(data[i] - r0), Math.abs(data[i + 1] - g0),
                           Math.abs(data[i + 2] - b0));
        if (d > 10) {
          count++;
          x0 = Math.min(x0, x);
          y0 = Math.min(y0, y);
          x1 = Math.max(x1, x);
          y1 = Math.max(y1, y);
        }
      }
    }
    return { count, x0, y0, x1, y1, width, height };
  }, png.toString("base64"));
}

// ---- the scripted run on each engine ----
const nativeLog = readFileSync(options.nativeLog, "utf8").split("\n");
const nativeTicks = nativeLog.filter((line) => line.startsWith("tick "));
check(nativeTicks.length > 100, `the LÖVE log ${options.nativeLog} has ${nativeTicks.length} ticks`);

// The first tick at or after `from` whose line matches `pattern`, or -1 (run_test.sh's).
function firstAfter(log, from, pattern) {
  for (const line of log) {
    const words = line.split(" ");
    if (words[0] === "tick" && Number(words[1]) >= from && pattern.test(line)) return Number(words[1]);
  }
  return -1;
}

for (const engine of ["phaser", "pixi"]) {
  const { page, demo, consoleErrors, pageErrors } =
      await play(`/${engine}.html?keys=/keys/love.txt&ticks=420`);
  const log = demo.log;
  writeFileSync(join(options.out, `${engine}-log.txt`), log.join("\n") + "\n");
  check(demo.error === null, `${engine}: the page reported ${demo.error}`);
  check(consoleErrors.length === 0, `${engine}: console errors: ${consoleErrors.join(" | ")}`);
  check(pageErrors.length === 0, `${engine}: uncaught: ${pageErrors.join(" | ")}`);

  // The native run, line for line.
  const ticks = log.filter((line) => line.startsWith("tick "));
  let first = -1;
  for (let i = 0; i < Math.max(ticks.length, nativeTicks.length); i++) {
    if (ticks[i] !== nativeTicks[i]) {
      first = i;
      break;
    }
  }
  check(first < 0, `${engine}: tick line ${first + 1} is "${ticks[first]}", ` +
                   `LÖVE's is "${nativeTicks[first]}"`);
  check(log.some((line) => /^ctex \d+\.\d+\.\d+, .*: 160 frames in 4 clips, 1 atlas pages$/
                               .test(line)), `${engine}: no start line`);

  // The expected clip after each key of keys.txt (the built-in set: idle wanders in wave, run is
  // walk played faster).
  const modeAt = (tick, mode, facing) =>
      check(log.includes(`tick ${tick} mode ${mode} facing ${facing}`),
            `${engine}: no "tick ${tick} mode ${mode} facing ${facing}"`);
  const clipBetween = (from, to, clip) => {
    const t = firstAfter(log, from, new RegExp(` clip ${clip} frame ${clip}:`));
    check(t >= 0 && t < to, `${engine}: no frame of clip ${clip} in ticks [${from}, ${to})`);
  };
  modeAt(0, "idle", "right");
  clipBetween(0, 30, "wave");
  modeAt(30, "walk", "right");
  clipBetween(30, 100, "walk");
  modeAt(100, "run", "right");
  modeAt(160, "jump", "right");
  clipBetween(160, 250, "jump");
  check(log.some((line) => / clip jump frame jump:0$/.test(line)), `${engine}: jump not from 0`);
  const landed = firstAfter(log, 160, / event clip_ended /);
  check(landed >= 0 && landed < 275, `${engine}: the jump never landed`);
  modeAt(280, "walk", "left");
  clipBetween(280, 340, "walk");
  modeAt(340, "idle", "left");
  const back = firstAfter(log, 340, / clip wave frame /);
  check(back >= 0, `${engine}: never back in wave after tick 340`);
  const strays = log.filter((line) => {
    const w = line.split(" ");
    return w[0] === "tick" && Number(w[1]) >= back && w[2] === "clip" && w[3] !== "wave";
  });
  check(strays.length === 0, `${engine}: the wander left wave: ${strays.slice(0, 3).join(" | ")}`);

  // The character on stage.
  const png = await page.screenshot({ type: "png" });
  writeFileSync(join(options.out, `${engine}.png`), png);
  const drawn = await drawnPixels(page, png);
  const w = drawn.x1 - drawn.x0 + 1, h = drawn.y1 - drawn.y0 + 1;
  console.log(`${engine}: ${ticks.length} tick lines (LÖVE ${nativeTicks.length}), ` +
              `${drawn.count} pixels drawn in ${w}x${h}+${drawn.x0}+${drawn.y0}`);
  check(drawn.count >= 1500, `${engine}: only ${drawn.count} pixels differ from the background`);
  check(h >= 60 && w >= 20, `${engine}: the drawing is ${w}x${h}: too small for a character`);
  check(drawn.x0 > 0 && drawn.y0 > 0 && drawn.x1 < drawn.width - 1 && drawn.y1 < drawn.height - 1,
        `${engine}: the drawing ${w}x${h}+${drawn.x0}+${drawn.y0} touches the edge`);
  // Bad calls on the live sprite (after the screenshot: the demo shows errors over the stage):
  // null, a console error naming the problem, the page running on.
  const before = consoleErrors.length;
  const bad = await page.evaluate(() => {
    const sprite = window.ctexDemo.sprite;
    // A second player of the page's asset, asked to move before play: "not ready", thrown.
    const fresh = new sprite.player.constructor(sprite.asset);
    let early = "no error";
    try {
      fresh.goto("walk:1");
    } catch (error) {
      early = error.status;
    }
    fresh.destroy();
    return [sprite.goto("nosuch:3"), sprite.gotoClip("NoSuchClip"), sprite.gotoWithin("walk:1", -1),
            sprite.setSpeed(-1), early];
  });
  const early = bad.pop();
  check(early === "not ready", `${engine}: goto before play gave ${early}`);
  check(bad.every((result) => result === null), `${engine}: bad verbs returned ${bad}`);
  const said = consoleErrors.slice(before).join(" | ");
  check(/nosuch:3/.test(said) && /NoSuchClip/.test(said) && /invalid argument/.test(said),
        `${engine}: the bad verbs' console errors do not name them: ${said}`);

  await page.close();
}

// ---- made frames: each page draws one (the demo's asset has inbetweens) ----
// The page loads the demo's asset and stops at once (ticks=0); then, in the page, a made step
// a -> m_1 .. m_n -> b is found through the asset's API (nextFrame chains made frames,
// transitionCost is finite only into m_1 from a and out of m_n into b), the sprite plays a and
// goes to b, and is stepped until m_1 is on screen.
for (const engine of ["phaser", "pixi"]) {
  const { page, demo, consoleErrors, pageErrors } =
      await play(`/${engine}.html?asset=/demo/sprite.ctex&ticks=0`);
  check(demo.error === null, `${engine} made: the page reported ${demo.error}`);
  check(demo.log.some((line) => / 480 frames in 4 clips, 1 atlas pages, \d+ made frames$/
                                    .test(line)), `${engine} made: no start line with made frames`);
  const shown = await page.evaluate(async () => {
    const sprite = window.ctexDemo.sprite, asset = sprite.asset, n = asset.frameCount;
    if (asset.madeFrameCount === 0) return { error: "the demo's asset has no made frames" };
    const first = n;
    let last = first;
    while (asset.nextFrame(last) >= 0) last = asset.nextFrame(last);
    let from = -1, to = -1;
    for (let f = 0; f < n; f++) {
      if (Number.isFinite(asset.transitionCost(f, first))) from = f;
      if (Number.isFinite(asset.transitionCost(last, f))) to = f;
    }
    if (from < 0 || to < 0) return { error: `made frame ${first}: no step found (${from}, ${to})` };
    sprite.player.play(from);
    sprite.goto(to);
    let s = sprite.step(0);
    for (let tick = 0; tick < 120 && s.frame !== first; tick++) s = sprite.step(1 / 60);
    // Two animation frames: the engine renders the state step drew.
    await new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)));
    // The image on screen shows that frame's texture: Phaser's frame "f" of its page, PixiJS's
    // CtexAsset.frames[f].
    const image = sprite.frameImage ?? sprite.children[0];
    const texture = sprite.frameImage ? image.frame.name
                                      : (image.texture === sprite.loaded.frames[s.frame] ?
                                         String(s.frame) : image.texture.label);
    const r = asset.sprite(s.frame);
    return { from, to, first, last, frame: s.frame, made: asset.isMade(s.frame),
             texture, visible: image.visible, width: r.width, height: r.height };
  });
  console.log(`${engine} made: ${JSON.stringify(shown)}`);
  check(!shown.error, `${engine} made: ${shown.error}`);
  check(shown.made && shown.frame === shown.first,
        `${engine} made: frame ${shown.frame} on screen, not made frame ${shown.first}`);
  check(shown.visible && shown.texture === String(shown.frame),
        `${engine} made: the image shows ${shown.texture}, not frame ${shown.frame}`);
  const png = await page.screenshot({ type: "png" });
  writeFileSync(join(options.out, `${engine}-made.png`), png);
  const drawn = await drawnPixels(page, png);
  const w = drawn.x1 - drawn.x0 + 1, h = drawn.y1 - drawn.y0 + 1;
  console.log(`${engine} made: ${drawn.count} pixels drawn in ${w}x${h}+${drawn.x0}+${drawn.y0}`);
  check(drawn.count >= 1500 && h >= 60 && w >= 20,
        `${engine} made: the made frame drawn as ${drawn.count} pixels in ${w}x${h}`);
  check(consoleErrors.length === 0, `${engine} made: console errors: ${consoleErrors.join(" | ")}`);
  check(pageErrors.length === 0, `${engine} made: uncaught: ${pageErrors.join(" | ")}`);
  await page.close();
}

// ---- bad assets: a clear error on the page and in its console, never an uncaught one ----
const badCases = [
  ["/asset/missing.ctex", /404/],
  ["/index.html", /not a \.ctex asset/],
  ["/bad/older.ctex", /older than this runtime reads.*ctex-bake upgrade/],
  ["/bad/truncated.ctex", /malformed asset|corrupt asset/],
];
for (const engine of ["phaser", "pixi"]) {
  for (const [asset, expected] of badCases) {
    const { page, demo, consoleErrors, pageErrors } =
        await play(`/${engine}.html?asset=${encodeURIComponent(asset)}`, 30000);
    const what = `${engine} ${asset}`;
    check(typeof demo.error === "string" && expected.test(demo.error) && demo.error.includes(asset),
          `${what}: error ${JSON.stringify(demo.error)} does not name the file and ${expected}`);
    check(consoleErrors.some((text) => expected.test(text)),
          `${what}: no console error matching ${expected} (${consoleErrors.join(" | ")})`);
    check(expected.test(demo.text), `${what}: the page does not show the error`);
    check(pageErrors.length === 0, `${what}: uncaught: ${pageErrors.join(" | ")}`);
    // Still running: the page answers and draws frames.
    const alive = await page.evaluate(() => new Promise((done) => {
      requestAnimationFrame(() => requestAnimationFrame(() => done(true)));
    }));
    check(alive === true, `${what}: the page stopped`);
    await page.close();
  }
}

await browser.close();
server.close();
console.log(`${checks - failures.length} passed, ${failures.length} failed`);
process.exit(failures.length === 0 ? 0 : 1);
