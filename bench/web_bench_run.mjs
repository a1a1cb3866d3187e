// SPDX-License-Identifier: MIT
// Runs the web runtime's benchmarks natively (bench_web_native, Google Benchmark, median of 5
// repetitions), in node and in headless Chromium (web_bench.mjs) on one asset, one after the
// other in this one run, and prints the medians and each as a ratio to native (bench/web.sh).
//
//   node bench/web_bench_run.mjs --native build/bench/bench_web_native --asset A.ctex
//                                --package build/runtime/web/package [--chromium /usr/bin/chromium]
import { execFileSync } from "node:child_process";
import { readFileSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

import { makeServer } from "../samples/web/serve.mjs";
import { runWebBench } from "./web_bench.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const args = {};
for (let i = 2; i < process.argv.length; i += 2) {
  args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
}
for (const name of ["native", "asset", "package"]) {
  if (!args[name]) {
    console.error(`web_bench_run.mjs: --${name} is missing`);
    process.exit(2);
  }
}
const chromium = args.chromium ?? "/usr/bin/chromium";
const assetPath = resolve(args.asset);

// Native: Google Benchmark's median over 5 repetitions, in ns.
const json = JSON.parse(execFileSync(args.native, [
  "--benchmark_format=json", "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true",
], { env: { ...process.env, CTEX_BENCH_ASSET: assetPath }, encoding: "utf8",
     maxBuffer: 1 << 24 }));
const unit = { ns: 1, us: 1e3, ms: 1e6 };
const nativeNs = {};
const names = { BM_Open: "open", BM_FindPath: "find_path", BM_GoTo: "goto",
                BM_UpdateLooping: "update", BM_UpdateTravelling: "travel" };
for (const b of json.benchmarks) {
  if (b.aggregate_name !== "median") continue;
  nativeNs[names[b.run_name]] = b.real_time * unit[b.time_unit];
}

// Node, in this process.
const ctex = await import(pathToFileURL(join(resolve(args.package), "ctex.js")).href);
const bytes = new Uint8Array(readFileSync(assetPath));
const nodeNs = await runWebBench(ctex, bytes);

// Chromium: the same module in a page served from here.
const { default: puppeteer } = await import(join(here, "..", "runtime", "web", "node_modules",
                                                 "puppeteer-core", "lib", "esm", "puppeteer",
                                                 "puppeteer-core.js"));
const server = makeServer({ packageDir: resolve(args.package), assetDir: dirname(assetPath),
                            extra: [["/bench/", here]] });
await new Promise((done) => server.listen(0, "127.0.0.1", done));
const origin = `http://127.0.0.1:${server.address().port}`;
const browser = await puppeteer.launch({
  executablePath: chromium, headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"],
});
const page = await browser.newPage();
await page.goto(`${origin}/index.html`);
const assetName = assetPath.split("/").pop();
const chromeNs = await page.evaluate(async (name) => {
  const ctex = await import("/ctex/ctex.js");
  const { runWebBench } = await import("/bench/web_bench.mjs");
  const bytes = new Uint8Array(await (await fetch(`/asset/${name}`)).arrayBuffer());
  return runWebBench(ctex, bytes);
}, assetName);
const chromeVersion = await browser.version();
await browser.close();
server.close();

const cpu = readFileSync("/proc/cpuinfo", "utf8").match(/model name\s*:\s*(.*)/)?.[1] ?? "?";
console.log(`asset ${assetPath}; ${cpu}; node ${process.version}; ${chromeVersion}; ` +
            `${new Date().toISOString().slice(0, 10)}`);
console.log("| operation | native | node | node / native | Chromium | Chromium / native |");
console.log("| --- | --- | --- | --- | --- | --- |");
const format = (ns) => (ns >= 1e4 ? `${(ns / 1e3).toFixed(1)} us` : `${ns.toFixed(1)} ns`);
for (const op of ["update", "travel", "find_path", "goto", "open"]) {
  const n = nativeNs[op], a = nodeNs[op], c = chromeNs[op];
  console.log(`| ${op} | ${format(n)} | ${format(a)} | ${(a / n).toFixed(2)}x | ${format(c)} | ` +
              `${(c / n).toFixed(2)}x |`);
}
