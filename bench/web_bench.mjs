// SPDX-License-Identifier: MIT
// The web runtime's benchmarks, run the same way in node and in Chromium (bench/web.sh): the
// operations of bench_web_native.cpp through ctex.js, on the same asset and the same pairs.
// Each is timed in batches of at least `batchSeconds`, `repetitions` times; the result is the
// median nanoseconds per operation.

// bench_web_native.cpp's pair generator (a 32-bit LCG).
function pairs(frames, count) {
  let state = 12345;
  const next = () => {
    state = (Math.imul(state, 1103515245) + 12345) >>> 0;
    return (state >>> 8) % frames;
  };
  const out = [];
  for (let i = 0; i < count; i++) {
    const a = next();
    out.push([a, next()]);
  }
  return out;
}

function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[sorted.length >> 1];
}

// Nanoseconds per call of `batch(n)` (which does n operations), the median of `repetitions`.
function time(batch, { batchSeconds, repetitions }) {
  let n = 16;
  for (;;) { // grow the batch until it lasts batchSeconds
    const t0 = performance.now();
    batch(n);
    const ms = performance.now() - t0;
    if (ms >= batchSeconds * 1000) break;
    n *= ms < 1 ? 8 : Math.min(8, Math.ceil((batchSeconds * 1000 * 1.2) / ms));
  }
  const each = [];
  for (let r = 0; r < repetitions; r++) {
    const t0 = performance.now();
    batch(n);
    each.push(((performance.now() - t0) * 1e6) / n);
  }
  return median(each);
}

/** { open, find_path, goto, update, travel }: median ns per operation. */
export async function runWebBench(ctex, bytes, options = {}) {
  const settings = { batchSeconds: options.batchSeconds ?? 0.2,
                     repetitions: options.repetitions ?? 5 };
  const asset = await ctex.load(bytes);
  const list = pairs(asset.frameCount, 4096);
  const results = {};
  // Open: ctex.load over bytes already in memory (the copy into wasm memory included).
  const openEach = [];
  for (let r = 0; r < settings.repetitions; r++) {
    const n = 200, t0 = performance.now();
    const made = [];
    for (let i = 0; i < n; i++) made.push(await ctex.load(bytes));
    openEach.push(((performance.now() - t0) * 1e6) / n);
    made.forEach((a) => a.close());
  }
  results.open = median(openEach);

  let k = 0;
  results.find_path = time((n) => {
    for (let i = 0; i < n; i++) {
      const [a, b] = list[k++ & 4095];
      asset.findPath(a, b);
    }
  }, settings);

  const player = new ctex.Player(asset);
  player.play(0);
  results.goto = time((n) => {
    for (let i = 0; i < n; i++) player.goto(list[k++ & 4095][1]);
  }, settings);
  player.destroy();

  const looping = new ctex.Player(asset, { arrival: "loop-clip" });
  looping.play(0);
  results.update = time((n) => {
    for (let i = 0; i < n; i++) {
      looping.update(1 / 60);
      looping.events();
    }
  }, settings);
  looping.destroy();

  const travelling = new ctex.Player(asset);
  travelling.play(0);
  results.travel = time((n) => {
    for (let i = 0; i < n; i++) {
      if (!travelling.update(1 / 60).travelling) travelling.goto(list[k++ & 4095][1]);
      travelling.events();
    }
  }, settings);
  travelling.destroy();
  asset.close();
  return results;
}
