// SPDX-License-Identifier: MIT
// The playable character of the web demo, for either engine: the LÖVE sample's game logic
// (samples/love/main.lua) over a CtexSprite of ctex-web/phaser or ctex-web/pixi. Arrows walk,
// shift runs, space jumps, nothing pressed idles without end (Player.wander over the Idle clip).
// It writes the LÖVE sample's log lines ("tick T mode M facing F", "tick T event E A->B",
// "tick T clip C frame C:I", or "tick T clip C frame made:K" for made frame N + K, an inbetween),
// so a scripted run can be compared with the native one line by line.

/** The key script: one "TICK KEY down|up" per line ('#' starts a comment), ticks ascending. */
export function parseKeyScript(text) {
  const script = [];
  text.split("\n").forEach((raw, n) => {
    const line = raw.replace(/#.*/, "");
    if (!/\S/.test(line)) return;
    const match = /^\s*(\d+)\s+(\S+)\s+(down|up)\s*$/.exec(line);
    if (!match) throw new Error(`key script line ${n + 1}: expected "TICK KEY down|up"`);
    script.push({ tick: Number(match[1]), key: match[2], down: match[3] === "down" });
  });
  return script;
}

/**
 * The demo's URL parameters (samples/web/README.md): asset (default /asset/sprite.ctex), keys
 * (a key script URL, or null), ticks (null when not given) and seed (default 1). Throws for a
 * ticks or seed that is not a whole number >= 0.
 */
export function readDemoParams(search) {
  const params = new URLSearchParams(search);
  const number = (name, fallback) => {
    if (!params.has(name)) return fallback;
    const value = Number(params.get(name));
    if (!Number.isInteger(value) || value < 0) {
      throw new Error(`?${name}= must be a whole number >= 0, not "${params.get(name)}"`);
    }
    return value;
  };
  return {
    asset: params.get("asset") ?? "/asset/sprite.ctex",
    keys: params.get("keys"),
    ticks: number("ticks", null),
    seed: number("seed", 1),
  };
}

/** Fetches and parses the key script at `url`; throws naming the URL and what went wrong. */
export async function fetchKeyScript(url) {
  let response;
  try {
    response = await fetch(url);
  } catch (error) {
    throw new Error(`cannot read the key script ${url}: ${error.message}`);
  }
  if (!response.ok) {
    throw new Error(`cannot read the key script ${url}: HTTP ${response.status}`);
  }
  try {
    return parseKeyScript(await response.text());
  } catch (error) {
    throw new Error(`${url}: ${error.message}`);
  }
}

/**
 * What the log and the HUD call the frame on screen: "clip:index", or "made:K" for made frame
 * N + K (an inbetween the bake drew: in no clip; s.clip is the clip its step leaves).
 */
export function frameLabel(asset, s) {
  if (asset.isMade(s.frame)) return `made:${s.frame - asset.frameCount}`;
  const clip = asset.clips[s.clip];
  return `${clip.name}:${s.frame - clip.firstFrame}`;
}

/** The start line's tail (as the LÖVE sample's): the made frames, when the asset has any. */
export function madeNote(asset) {
  return asset.madeFrameCount > 0 ? `, ${asset.madeFrameCount} made frames` : "";
}

const ARRIVAL_LOOP_CLIP = "loop-clip";
const ARRIVAL_PLAY_ON = "play-on";
const PACE = { walk: 120, run: 260 }; // the game object's speed, pixels per second

export class Character {
  /**
   * `sprite`: a CtexSprite (either engine) whose player has been told to play; `options.log`
   * receives each log line; `options.width` is the stage's width (the walk is kept inside it);
   * `options.seed` seeds the idle wander; `options.keys` a parsed key script (else live keys).
   */
  constructor(sprite, options) {
    this.sprite = sprite;
    this.asset = sprite.asset;
    this.log = options.log;
    this.width = options.width;
    this.script = options.keys ?? null;
    this.scriptPosition = 0;
    this.seed = options.seed ?? 1;
    this.held = new Set();
    this.tick = 0;
    this.mode = null;
    this.modeClip = -1;
    this.facing = 1;
    this.x = this.width * 0.5;
    this.jumpPending = false;
    this.jumpDone = false;
    // As the LÖVE sample's zeroed first state: a first frame 0 of clip 0 is not logged.
    this.lastFrame = 0;
    this.lastClip = 0;
    this.clipOf = {
      idle: this.findClip(["Idle", "Stand", "Wave"]),
      walk: this.findClip(["Walk"]),
      run: this.findClip(["Run"]),
      jump: this.findClip(["Jump"]),
    };
    if (this.clipOf.idle < 0) this.clipOf.idle = 0;
    if (this.clipOf.walk < 0) throw new Error("the asset has no Walk clip");
    for (const name of ["idle", "walk", "run", "jump"]) {
      const c = this.clipOf[name];
      this.log(`clip ${name} = ${c >= 0 ? this.asset.clips[c].name : "(none: walk, faster)"}`);
    }
    sprite.on("ctexevent", (event) => this.onEvent(event));
  }

  // Clip lookup by name: exact, then case-insensitive ("Walk" or "walk").
  findClip(names) {
    for (const name of names) {
      const exact = this.asset.findClip(name);
      if (exact >= 0) return exact;
      const loose = this.asset.clips.find((c) => c.name.toLowerCase() === name.toLowerCase());
      if (loose) return loose.index;
    }
    return -1;
  }

  /** A live key change (keyboard); ignored while a key script plays. */
  setKey(key, down) {
    if (this.script) return;
    if (down) this.held.add(key);
    else this.held.delete(key);
    if (key === "space" && down) this.jumpPending = true;
  }

  wanted() {
    const left = this.held.has("left"), right = this.held.has("right");
    const shift = this.held.has("lshift") || this.held.has("rshift");
    if (this.jumpPending) {
      this.jumpPending = false;
      if (this.clipOf.jump >= 0) return "jump";
    }
    if (this.mode === "jump" && !this.jumpDone) return "jump";
    if (left !== right) {
      this.facing = left ? -1 : 1;
      return shift ? "run" : "walk";
    }
    return "idle";
  }

  enter(mode) {
    const sprite = this.sprite;
    let ok;
    this.modeClip = -1;
    try {
      if (mode === "idle") {
        // Endless variation inside the Idle clip (Video Textures' random jumps).
        sprite.player.setSpeed(1);
        sprite.player.wander(this.clipOf.idle, { seed: this.seed });
      } else if (mode === "jump") {
        // A jump plays from its first frame to its last, then holds there (clip_ended).
        sprite.player.setSpeed(1);
        sprite.player.setArrivalMode(ARRIVAL_PLAY_ON);
        sprite.player.goto(this.asset.clips[this.clipOf.jump].firstFrame);
      } else {
        // Travel to the clip as to a state: it enters at its cheapest frame and loops when the
        // clip is a cycle. A clip baked as not looping plays to its end; onEvent starts it over.
        let clip = this.clipOf[mode], speed = 1;
        if (mode === "run" && clip < 0) [clip, speed] = [this.clipOf.walk, 1.6];
        sprite.player.setSpeed(speed);
        sprite.player.gotoClip(clip);
        this.modeClip = clip;
      }
      ok = true;
    } catch (error) {
      this.log(`tick ${this.tick} cannot enter ${mode}: ${error.status ?? error.message}`);
      ok = false;
    }
    if (!ok) return;
    if (mode === "jump") this.jumpDone = false;
    this.mode = mode;
    this.log(`tick ${this.tick} mode ${mode} facing ${this.facing < 0 ? "left" : "right"}`);
  }

  onEvent(e) {
    if (e.type === "clip_ended") {
      if (this.mode === "jump") {
        this.jumpDone = true; // landed
      } else if (this.modeClip >= 0 && e.clip === this.modeClip) {
        // A walk not baked as a cycle: from its first frame again, looping from there on.
        this.sprite.player.setArrivalMode(ARRIVAL_LOOP_CLIP);
        this.sprite.player.goto(this.asset.clips[e.clip].firstFrame);
      }
    }
    if (e.type !== "frame_changed") {
      this.log(`tick ${this.tick} event ${e.type} ${e.previousFrame}->${e.frame}`);
    }
  }

  /** One tick of `dt` seconds: keys, mode, the sprite's update (events), the walk. */
  step(dt) {
    while (this.script && this.scriptPosition < this.script.length &&
           this.script[this.scriptPosition].tick <= this.tick) {
      const k = this.script[this.scriptPosition++];
      if (k.down) this.held.add(k.key);
      else this.held.delete(k.key);
      if (k.key === "space" && k.down) this.jumpPending = true;
    }
    const wanted = this.wanted();
    if (wanted !== this.mode) this.enter(wanted);
    const s = this.sprite.step(dt);
    if (s.frame !== this.lastFrame || s.clip !== this.lastClip) {
      const clip = this.asset.clips[s.clip].name;
      this.log(`tick ${this.tick} clip ${clip} frame ${frameLabel(this.asset, s)}`);
    }
    this.lastFrame = s.frame;
    this.lastClip = s.clip;
    // The game object moves; the drawn motion stays in the sprite (root motion in place).
    const pace = PACE[this.mode] ?? 0;
    this.x = Math.max(0.2 * this.width, Math.min(0.8 * this.width, this.x + this.facing * pace * dt));
    this.tick++;
    return s;
  }
}
