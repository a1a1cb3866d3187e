// SPDX-License-Identifier: MIT
// The web runtime under node, against the native runtime on the same assets (tests/web/
// CMakeLists.txt runs it under ctest). Environment: CTEX_WEB_PACKAGE (the built npm package),
// CTEX_WEB_ASSET (an asset of the built-in set), CTEX_WEB_MADE_ASSET (the same set baked with
// made frames: --inbetweens), CTEX_WEB_SCRIPT (script.txt), CTEX_SCRIPT_NATIVE (script_native),
// CTEX_WEB_TMP (a scratch folder), CTEX_GOLDEN (tests/golden).
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { PerformanceObserver, performance } from "node:perf_hooks";
import { test } from "node:test";
import { pathToFileURL } from "node:url";
import v8 from "node:v8";
import { runInNewContext } from "node:vm";

import { runScript } from "./script.mjs";

const env = (name) => {
  const value = process.env[name];
  if (!value) throw new Error(`${name} is not set (run under ctest)`);
  return value;
};
const ctex = await import(pathToFileURL(join(env("CTEX_WEB_PACKAGE"), "ctex.js")).href);
const assetPath = env("CTEX_WEB_ASSET");
const native = env("CTEX_SCRIPT_NATIVE");
const tmp = env("CTEX_WEB_TMP");
mkdirSync(tmp, { recursive: true });
const assetBytes = new Uint8Array(readFileSync(assetPath));
const madePath = env("CTEX_WEB_MADE_ASSET");

test("the scripted run is the native run, tick by tick", async () => {
  const script = readFileSync(env("CTEX_WEB_SCRIPT"), "utf8");
  const asset = await ctex.load(assetBytes);
  const web = runScript(ctex, asset, script);
  asset.close();
  const nativeLog = execFileSync(native, [assetPath, env("CTEX_WEB_SCRIPT")], { encoding: "utf8" })
                        .trimEnd().split("\n");
  assert.ok(nativeLog.length > 1000, `the native log has only ${nativeLog.length} lines`);
  // The script exercises every verb: each must have succeeded at least once, and failed where
  // the script expects it to.
  for (const verb of ["play", "goto", "gotowithin", "queue", "gotoclip", "wander"]) {
    assert.ok(nativeLog.some((l) => l.includes(` ${verb} `) && l.includes("-> ok")),
              `no successful ${verb} in the native log`);
  }
  assert.ok(nativeLog.some((l) => l.startsWith("cmd 0 goto") && l.includes("not ready")));
  assert.ok(nativeLog.some((l) => l.startsWith("e ") && l.includes("type 1 ")), "no transition");
  for (let i = 0; i < Math.max(web.length, nativeLog.length); i++) {
    if (web[i] !== nativeLog[i]) {
      assert.fail(`line ${i + 1} differs:\n  native: ${nativeLog[i]}\n  web:    ${web[i]}`);
    }
  }
});

// Damaged copies of the asset, each opened natively (script_native --open) and by ctex.load:
// the same status and message, a rejected promise, never a crash.
function damaged() {
  const cases = [];
  const n = assetBytes.length;
  for (const size of [0, 3, 4, 8, 16, 100, n >> 1, n - 1]) {
    cases.push([`truncated-${size}`, assetBytes.slice(0, size)]);
  }
  const flip = (name, at, value) => {
    const copy = assetBytes.slice();
    copy[at] = value ?? copy[at] ^ 0xff;
    cases.push([name, copy]);
  };
  flip("identifier", 4, 0x41);
  flip("root-offset", 0, 0xff);
  flip("root-offset-high", 3, 0x7f);
  for (let k = 1; k <= 12; k++) flip(`byte-${k}`, Math.floor((n * k) / 13));
  let seed = 12345;
  const random = new Uint8Array(4096).map(() => (seed = (seed * 1103515245 + 12345) >>> 0) >>> 24);
  cases.push(["random", random]);
  cases.push(["older-format", new Uint8Array(readFileSync(join(env("CTEX_GOLDEN"),
                                                                 "sprite_v4.ctex")))]);
  cases.push(["text", new TextEncoder().encode("<html>404 Not Found</html>")]);
  return cases;
}

test("damaged and older assets are rejected with the native status and message", async () => {
  const cases = damaged();
  const files = cases.map(([name, bytes]) => {
    const file = join(tmp, `${name}.ctex`);
    writeFileSync(file, bytes);
    return file;
  });
  const lines = execFileSync(native, ["--open", ...files], { encoding: "utf8" }).trimEnd()
                    .split("\n");
  assert.equal(lines.length, cases.length);
  let rejected = 0;
  for (let i = 0; i < cases.length; i++) {
    const [file, status, message] = lines[i].split("\t");
    assert.equal(file, files[i]);
    const [name, bytes] = cases[i];
    if (status === "ok") {
      // A flipped byte the format does not check (padding, a cost): both open it.
      const asset = await ctex.load(bytes);
      asset.close();
      continue;
    }
    rejected++;
    await assert.rejects(ctex.load(bytes), (error) => {
      assert.ok(error instanceof ctex.CtexError, `${name}: ${error}`);
      assert.equal(error.status, status, `${name}: status`);
      assert.equal(error.message, `asset bytes: ${message}`, `${name}: message`);
      return true;
    });
  }
  // A flipped byte often lands in a value the format leaves unchecked (an embedding coordinate,
  // a path cost, a frame's bounds): those open in both. Every other damage is refused.
  const flips = cases.filter(([name]) => name.startsWith("byte-")).length;
  assert.ok(rejected >= cases.length - flips + 3,
            `only ${rejected} of ${cases.length} were rejected (${flips} flipped bytes)`);
  const older = lines[cases.findIndex(([name]) => name === "older-format")].split("\t")[1];
  assert.equal(older, "older asset format");
  // The runtime still works after all that.
  const asset = await ctex.load(assetBytes);
  assert.ok(asset.frameCount > 0);
  asset.close();
});

test("bad inputs get clear errors, not crashes", async () => {
  await assert.rejects(ctex.load(join(tmp, "no-such-file.ctex")),
                       (e) => e instanceof ctex.CtexError && e.status === "i/o error" &&
                              e.message.includes("no-such-file.ctex"));
  await assert.rejects(ctex.load(42), TypeError);
  await assert.rejects(ctex.load(assetBytes, { verification: "paranoid" }),
                       (e) => e.status === "invalid argument" && /verification/.test(e.message));
  const asset = await ctex.load(assetPath, { verification: "full" });
  const player = new ctex.Player(asset);
  for (const call of [() => player.goto("walk:3"), () => player.gotoClip("walk"),
                      () => player.wander("wave")]) {
    assert.throws(call, (e) => e.status === "not ready");
  }
  assert.throws(() => player.play("nosuch:0"), (e) => e.status === "invalid argument" &&
                                                       /nosuch:0/.test(e.message));
  assert.throws(() => new ctex.Player(asset, { speeed: 2 }), /unknown option speeed/);
  assert.throws(() => new ctex.Player(asset, { maxTargets: 0 }),
                (e) => e.status === "invalid argument");
  assert.throws(() => player.setArrivalMode("loop"), /hold, loop-clip, play-on/);
  player.play("walk:0");
  assert.throws(() => player.update(-1), (e) => e.status === "invalid argument");
  assert.throws(() => player.update(NaN), (e) => e.status === "invalid argument");
  assert.equal(player.update(0.1).frame > 0, true);
  asset.close();
  assert.throws(() => player.update(0.1), /destroyed/);
  assert.throws(() => asset.findFrame("walk:0"), /closed/);
});

test("findFrame and findClip: every frame's name, and names that are not frames", async () => {
  const asset = await ctex.load(assetBytes);
  for (let frame = 0; frame < asset.frameCount; frame++) {
    const name = asset.frameName(frame);
    assert.equal(asset.findFrame(name), frame, name);
    assert.equal(asset.findFrame(String(frame)), frame);
  }
  for (const clip of asset.clips) assert.equal(asset.findClip(clip.name), clip.index);
  const walk = asset.clips[asset.findClip("walk")];
  const bad = ["", "walk", "walk:", `walk:${walk.frameCount}`, "walk:-1", "walk:1.5", "nosuch:0",
               ":0", "42x", "-1", String(asset.frameCount), "walk:1 ", " walk:1", "WALK:1",
               "walk:０", "x".repeat(5000) + ":0", "walk:\u0000"];
  for (const name of bad) assert.equal(asset.findFrame(name), -1, JSON.stringify(name));
  for (const name of ["", "Walk", "walk ", "x".repeat(5000)]) assert.equal(asset.findClip(name), -1);
  assert.equal(asset.findFrame(1.5), -1);
  assert.throws(() => asset.sprite(asset.frameCount), (e) => e.status === "invalid argument");
  const rect = asset.sprite("walk:0");
  assert.ok(rect.width > 0 && rect.height > 0 && rect.page >= 0);
  assert.equal(asset.atlasPages.length, asset.atlas.pageCount);
  asset.close();
});

test("referencePoint is the mean anchor, the sprites' trim plus origin", async () => {
  const asset = await ctex.load(assetBytes);
  let x = 0, y = 0, sx = 0, sy = 0;
  for (let f = 0; f < asset.frameCount; f++) {
    const info = asset.frame(f), r = asset.sprite(f);
    x += info.anchorX;
    y += info.anchorY;
    sx += r.trimX + r.originX;
    sy += r.trimY + r.originY;
  }
  const n = asset.frameCount, ref = asset.referencePoint;
  assert.equal(ref.x, x / n);
  assert.equal(ref.y, y / n);
  assert.ok(Math.abs(ref.x - sx / n) < 1e-3 && Math.abs(ref.y - sy / n) < 1e-3);
  assert.equal(asset.referencePoint, ref); // computed once
  asset.close();
});

test("findPath is the native path", async () => {
  const asset = await ctex.load(assetBytes);
  const path = asset.findPath("walk:0", "jump:20");
  assert.equal(path[0], asset.findFrame("walk:0"));
  assert.equal(path[path.length - 1], asset.findFrame("jump:20"));
  asset.close();
});

// ---- made frames (inbetweens): frames N .. N + M - 1 of the asset baked with --inbetweens ----

// The made steps a -> m_1 .. m_n -> b, found through the C API alone: nextFrame chains a step's
// made frames, and transitionCost is finite only into m_1 from a and out of m_n into b.
function madeSteps(asset) {
  const n = asset.frameCount, steps = [];
  for (let m = n; m < asset.shownFrameCount; m++) {
    if (m > n && asset.nextFrame(m - 1) === m) continue; // not its step's first
    let last = m;
    while (asset.nextFrame(last) >= 0) last = asset.nextFrame(last);
    const from = [], to = [];
    for (let f = 0; f < n; f++) {
      if (Number.isFinite(asset.transitionCost(f, m))) from.push(f);
      if (Number.isFinite(asset.transitionCost(last, f))) to.push(f);
    }
    assert.equal(from.length, 1, `made frame ${m}: steps into it from ${from}`);
    assert.equal(to.length, 1, `made frame ${last}: steps out of it to ${to}`);
    steps.push({ from: from[0], to: to[0], first: m, last });
  }
  return steps;
}

// Asset.frame and Asset.sprite of every frame, drawn and made, as script_native --frames prints
// the C API's records.
function frameLines(asset) {
  const lines = [`frames ${asset.frameCount} made ${asset.madeFrameCount}`];
  const f32 = new Float32Array(1), u32 = new Uint32Array(f32.buffer);
  const hex = (value) => {
    f32[0] = value;
    return u32[0].toString(16).padStart(8, "0");
  };
  for (let f = 0; f < asset.shownFrameCount; f++) {
    const i = asset.frame(f), r = asset.sprite(f);
    lines.push(`f ${f} made ${i.made ? 1 : 0} clip ${i.clip} in ${i.indexInClip} ` +
               `src ${i.sourceFile} size ${i.sourceWidth}x${i.sourceHeight} ` +
               `anchor ${hex(i.anchorX)} ${hex(i.anchorY)} next ${asset.nextFrame(f)} ` +
               `page ${r.page} rect ${r.x} ${r.y} ${r.width} ${r.height} ` +
               `trim ${r.trimX} ${r.trimY} origin ${hex(r.originX)} ${hex(r.originY)}`);
  }
  lines.push("past invalid argument");
  return lines;
}

// A valid rect: non-empty, inside its page, its trimmed place inside the frame's canvas.
function checkRect(asset, frame) {
  const r = asset.sprite(frame), info = asset.frame(frame);
  const page = asset.atlasPages[r.page];
  assert.ok(page, `frame ${frame}: page ${r.page}`);
  assert.ok(r.width > 0 && r.height > 0, `frame ${frame}: an empty rect`);
  assert.ok(r.x >= 0 && r.y >= 0 && r.x + r.width <= page.width && r.y + r.height <= page.height,
            `frame ${frame}: rect outside its page`);
  assert.ok(r.trimX >= 0 && r.trimY >= 0 && r.trimX + r.width <= info.sourceWidth &&
            r.trimY + r.height <= info.sourceHeight, `frame ${frame}: trim outside its canvas`);
  assert.ok(r.u0 < r.u1 && r.v0 < r.v1, `frame ${frame}: uv`);
}

test("made frames: the counts, records and rects are the C API's", async () => {
  const asset = await ctex.load(madePath, { verification: "full" });
  const native = execFileSync(env("CTEX_SCRIPT_NATIVE"), ["--frames", madePath],
                              { encoding: "utf8" }).trimEnd().split("\n");
  assert.deepEqual(frameLines(asset), native);
  const n = asset.frameCount, m = asset.madeFrameCount;
  assert.ok(m > 0, "the asset baked with --inbetweens has no made frames");
  assert.equal(native[0], `frames ${n} made ${m}`);
  assert.equal(asset.shownFrameCount, n + m);
  assert.equal(asset.isMade(n - 1), false);
  assert.equal(asset.isMade(n), true);
  assert.equal(asset.isMade(n + m - 1), true);
  assert.equal(asset.isMade(n + m), false);
  assert.equal(asset.isMade(n + 0.5), false);
  for (let f = n; f < n + m; f++) {
    const info = asset.frame(f);
    assert.equal(info.made, true);
    assert.equal(info.indexInClip, -1);
    assert.equal(info.sourceFile, -1);
    assert.equal(asset.clipOf(f), info.clip);
    assert.ok(info.clip >= 0 && info.clip < asset.clips.length);
    checkRect(asset, f);
  }
  assert.equal(asset.frame(0).made, false);
  // Names, targets and paths are drawn frames only.
  assert.equal(asset.findFrame(n), -1);
  assert.equal(asset.findFrame(String(n)), -1);
  assert.throws(() => asset.frameName(n), (e) => e.status === "invalid argument" &&
                                                  /made frame/.test(e.message));
  assert.throws(() => asset.sprite(n + m), (e) => e.status === "invalid argument");
  assert.throws(() => asset.frame(n + m), (e) => e.status === "invalid argument");
  assert.throws(() => asset.findPath(0, n), (e) => e.status === "invalid argument");
  const player = new ctex.Player(asset);
  assert.throws(() => player.play(n), (e) => e.status === "invalid argument" &&
                                             /made frame/.test(e.message));
  player.play(0);
  assert.throws(() => player.goto(n + m - 1), /made frame/);
  assert.throws(() => player.wander([0, 1, n]), /made frame/);
  asset.close();
  // The asset without them.
  const plain = await ctex.load(assetBytes);
  assert.equal(plain.madeFrameCount, 0);
  assert.equal(plain.shownFrameCount, plain.frameCount);
  assert.equal(plain.isMade(plain.frameCount), false);
  assert.equal(plain.frame(0).made, false);
  plain.close();
});

test("the player shows a made step's frames between its ends, each with a valid rect", async () => {
  const asset = await ctex.load(madePath);
  // The made steps the planned tables take straight from a to b (most of them: a path may still
  // find a cheaper way round a made step, which is then shown inside that path only).
  const steps = madeSteps(asset).filter((step) => {
    const path = asset.findPath(step.from, step.to);
    return path.length === 2 && path[0] === step.from && path[1] === step.to;
  });
  assert.ok(steps.length > 0);
  assert.ok(2 * steps.length > madeSteps(asset).length, "most made steps are first moves");
  const player = new ctex.Player(asset);
  let shown = 0, costly = 0;
  for (const step of steps) {
    // A step of it above good would start a crossfade hint at a drawn jump; here none may.
    const costs = [asset.transitionCost(step.from, step.first), asset.transitionCost(step.last, step.to)];
    for (let f = step.first; f < step.last; f++) costs.push(asset.transitionCost(f, f + 1));
    if (costs.some((c) => !(c < asset.thresholds.good))) costly++;
    player.play(step.from);
    const request = player.goto(step.to);
    const frames = [step.from];
    let transitions = 0, arrived = false;
    for (let tick = 0; tick < 600 && !arrived; tick++) {
      const s = player.update(1 / 60);
      if (s.frame !== frames[frames.length - 1]) frames.push(s.frame);
      assert.equal(s.blendFromFrame, -1, `${step.from} -> ${step.to}: a crossfade over made frames`);
      assert.equal(s.blendWeight, 0);
      if (asset.isMade(s.frame)) {
        shown++;
        // Drawn as any frame: its clip's (the step's first frame's) fps and placement.
        assert.equal(s.clip, asset.clipOf(step.from));
        assert.equal(s.sourceFile, -1);
        assert.ok(Number.isFinite(s.positionX) && Number.isFinite(s.positionY) && s.scale > 0);
        checkRect(asset, s.frame);
      }
      for (const e of player.events()) {
        if (e.type === "transition") {
          transitions++;
          assert.equal(e.frame, step.first, "a made step's transition is reported at m_1");
        }
        if (e.type === "arrived" && e.request === request) arrived = true;
      }
    }
    assert.ok(arrived, `${step.from} -> ${step.to} never arrived`);
    const expected = [step.from];
    for (let f = step.first; f <= step.last; f++) expected.push(f);
    expected.push(step.to);
    assert.deepEqual(frames, expected, `the frames shown for ${step.from} -> ${step.to}`);
    assert.equal(transitions, 1, `${step.from} -> ${step.to}: one transition`);
  }
  assert.ok(shown >= steps.length);
  assert.ok(costly > 0, "no made step has a step above good: the crossfade check is empty");
  asset.close();
});

test("the scripted run on the asset with made frames is the native run", async () => {
  const asset = await ctex.load(madePath);
  // script.txt, then each made step taken (and one cut short by a request, which the player
  // finishes before it plans anew).
  const lines = [readFileSync(env("CTEX_WEB_SCRIPT"), "utf8")];
  const steps = madeSteps(asset);
  for (const step of steps) lines.push(`play ${step.from}`, `goto ${step.to}`, "tick 12");
  const longest = steps.reduce((a, b) => (b.last - b.first > a.last - a.first ? b : a));
  lines.push(`play ${longest.from}`, `goto ${longest.to}`, "tick 6", "gotoclip jump", "tick 60",
             `play ${longest.from}`, `goto ${longest.to}`, "tick 6", "wander wave 99", "tick 60");
  const scriptPath = join(tmp, "made-script.txt");
  writeFileSync(scriptPath, lines.join("\n") + "\n");
  const web = runScript(ctex, asset, lines.join("\n"));
  const n = asset.frameCount;
  asset.close();
  const nativeLog = execFileSync(native, [madePath, scriptPath], { encoding: "utf8" })
                        .trimEnd().split("\n");
  const madeTicks = nativeLog.filter((l) => l.startsWith("t ") && Number(l.split(" ")[3]) >= n);
  assert.ok(madeTicks.length >= steps.length, `only ${madeTicks.length} ticks show made frames`);
  for (let i = 0; i < Math.max(web.length, nativeLog.length); i++) {
    if (web[i] !== nativeLog[i]) {
      assert.fail(`line ${i + 1} differs:\n  native: ${nativeLog[i]}\n  web:    ${web[i]}`);
    }
  }
});

// Allocation: with a young generation of a few MiB, a tick that allocated even 16 bytes would
// set off scavenges within 300000 ticks; the same loop that also polls events() (which makes an
// array per call) is the control that shows the observer sees them.
// A full collection on demand, so each measurement starts with an empty young generation: a
// scavenge during it is then the loop's own doing, not garbage left by the tests before.
v8.setFlagsFromString("--expose-gc");
const collectGarbage = runInNewContext("gc");

// `work` returns its sum, kept in a local: a double stored in a closure's variable would box.
// `work` runs twice after the collection: once to have the JIT compile it again (a full
// collection may drop compiled code, whose recompiling grows the heap), then measured.
// Only collections that start while `work` runs count: the observer's entries arrive later, and
// in the 50 ms it waits for them the runner or a timer may collect for reasons of its own.
function collectionsDuring(work) {
  collectGarbage();
  work();
  let count = 0, start = 0, end = 0;
  const observer = new PerformanceObserver((list) => {
    for (const e of list.getEntries()) if (e.startTime >= start && e.startTime <= end) count++;
  });
  observer.observe({ entryTypes: ["gc"] });
  const before = process.memoryUsage().heapUsed;
  start = performance.now();
  const sum = work();
  end = performance.now();
  const after = process.memoryUsage().heapUsed;
  return new Promise((resolve) => setTimeout(() => {
    observer.disconnect();
    resolve({ count, grown: after - before, sum });
  }, 50));
}

test("update allocates nothing on the JS side", async (t) => {
  const asset = await ctex.load(assetBytes);
  const player = new ctex.Player(asset);
  player.play("wave:0");
  player.wander("wave", { seed: 3 });
  const ticks = 300000;
  // The loop reads float fields as a game would, but counts in an integer: a running sum of
  // doubles would allocate a heap number per tick in this very loop.
  const loop = (n) => {
    let count = 0;
    for (let i = 0; i < n; i++) {
      const s = player.update(1 / 60);
      if (s.positionX + s.scale > s.blendWeight) count++;
    }
    return count;
  };
  loop(100000); // warm up the JIT
  const quiet = await collectionsDuring(() => loop(ticks));
  const control = await collectionsDuring(() => {
    let count = 0;
    for (let i = 0; i < ticks; i++) {
      const s = player.update(1 / 60);
      if (s.positionX + s.scale > s.blendWeight) count++;
      count += player.events().length;
    }
    return count;
  });
  assert.equal(quiet.sum, ticks, "a state with a non-finite position or scale");
  t.diagnostic(`${ticks} updates: ${quiet.count} collections, heap +${quiet.grown} bytes; ` +
               `control: ${control.count} collections`);
  assert.ok(control.count > 0, "the control loop allocated but no collection was seen");
  assert.equal(quiet.count, 0, `${quiet.count} collections during ${ticks} updates`);
  // The JIT's own code and feedback may grow the heap a little; the smallest object a tick
  // could allocate (16 bytes) would grow it by 4.8 MB.
  assert.ok(quiet.grown < 1024 * 1024, `the heap grew by ${quiet.grown} bytes in ${ticks} updates`);
  asset.close();
});
