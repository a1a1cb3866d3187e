// SPDX-License-Identifier: MIT
// The web demo's static server (node only, no packages): serves the demo pages, the built
// ctex-web package, Phaser's and PixiJS's builds from the package's node_modules, and a baked
// asset folder, on 127.0.0.1.
//
//   node samples/web/serve.mjs [--port 8080] [--package build/runtime/web/package]
//                              [--asset-dir build/samples/web/demo]
//
// URL layout (the pages' import maps use it):
//   /                 samples/web/ (index.html, phaser.html, pixi.html, their scripts)
//   /ctex/            the ctex-web package (ctex.js, phaser.js, pixi.js, ctex_wasm.*)
//   /vendor/phaser/   node_modules/phaser/dist/      /vendor/pixi/   node_modules/pixi.js/dist/
//   /asset/           the asset folder (sprite.ctex and its atlas pages)
//   /keys/love.txt    samples/love/keys.txt, the key script the tests play
import { createReadStream, statSync } from "node:fs";
import { createServer } from "node:http";
import { extname, join, normalize, resolve, sep } from "node:path";
import { fileURLToPath } from "node:url";

const here = resolve(fileURLToPath(new URL(".", import.meta.url)));
const root = resolve(here, "..", "..");

const TYPES = {
  ".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8", ".wasm": "application/wasm",
  ".json": "application/json", ".png": "image/png", ".txt": "text/plain; charset=utf-8",
  ".map": "application/json", ".ctex": "application/octet-stream", ".css": "text/css",
};

/** The folders the server maps, by URL prefix (longest first); `extra` routes come first. */
export function routes({ packageDir, assetDir, extra = [] }) {
  const modules = join(root, "runtime", "web", "node_modules");
  // Absolute targets: a relative one would never contain the absolute paths resolved under it.
  return [
    ...extra,
    ["/keys/love.txt", join(root, "samples", "love", "keys.txt")],
    ["/vendor/phaser/", join(modules, "phaser", "dist")],
    ["/vendor/pixi/", join(modules, "pixi.js", "dist")],
    ["/ctex/", packageDir],
    ["/asset/", assetDir],
    ["/", here],
  ].map(([prefix, target]) => [prefix, resolve(target)]);
}

function resolvePath(table, pathname) {
  for (const [prefix, target] of table) {
    if (pathname === prefix) return target;
    if (prefix.endsWith("/") && pathname.startsWith(prefix)) {
      const rest = normalize(decodeURIComponent(pathname.slice(prefix.length)));
      const path = resolve(target, rest);
      // Nothing outside the mapped folder ("/ctex/../../etc/passwd").
      if (path !== target && !path.startsWith(target + sep)) return null;
      return path;
    }
  }
  return null;
}

/** A server for the demo (not yet listening). */
export function makeServer(options) {
  const table = routes(options);
  return createServer((request, response) => {
    const url = new URL(request.url, "http://localhost");
    let path = resolvePath(table, url.pathname);
    let stat = null;
    try {
      if (path) stat = statSync(path);
      if (stat && stat.isDirectory()) {
        path = join(path, "index.html");
        stat = statSync(path);
      }
    } catch {
      stat = null;
    }
    if (!stat || !stat.isFile()) {
      response.writeHead(404, { "content-type": "text/plain" });
      response.end(`not found: ${url.pathname}\n`);
      return;
    }
    response.writeHead(200, {
      "content-type": TYPES[extname(path)] ?? "application/octet-stream",
      "content-length": stat.size,
      "cache-control": "no-store",
    });
    createReadStream(path).pipe(response);
  });
}

function parseArgs(argv) {
  const options = {
    port: 8080,
    packageDir: join(root, "build", "runtime", "web", "package"),
    assetDir: join(root, "build", "samples", "web", "demo"),
  };
  for (let i = 0; i < argv.length; i++) {
    const value = () => {
      if (i + 1 >= argv.length) throw new Error(`${argv[i]} needs a value`);
      return argv[++i];
    };
    if (argv[i] === "--port") options.port = Number(value());
    else if (argv[i] === "--package") options.packageDir = resolve(value());
    else if (argv[i] === "--asset-dir") options.assetDir = resolve(value());
    else throw new Error(`unknown option ${argv[i]} (--port N, --package DIR, --asset-dir DIR)`);
  }
  return options;
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  let options;
  try {
    options = parseArgs(process.argv.slice(2));
    for (const [what, dir] of [["package", options.packageDir], ["asset", options.assetDir]]) {
      if (!statSync(dir, { throwIfNoEntry: false })?.isDirectory()) {
        throw new Error(`the ${what} folder ${dir} does not exist: run scripts/demo-web first`);
      }
    }
  } catch (error) {
    console.error(`serve.mjs: ${error.message}`);
    process.exit(2);
  }
  makeServer(options).listen(options.port, "127.0.0.1", () => {
    console.log(`ctex web demo on http://127.0.0.1:${options.port}/ ` +
                `(phaser.html, pixi.html; Ctrl-C stops)`);
  });
}
