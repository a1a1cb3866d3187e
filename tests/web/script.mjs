// SPDX-License-Identifier: MIT
// The web side of tests/web/script_native.c: plays the same script of player verbs through the
// web runtime's JS API (ctex.js) and prints the same log, from the JS objects' fields (so the
// marshalling is what is compared, not wasm memory). Floats are printed as their float32 bits.
const scratch = new Float32Array(1);
const scratchBits = new Uint32Array(scratch.buffer);
function bits(value) {
  scratch[0] = value;
  return scratchBits[0].toString(16).padStart(8, "0");
}

const EVENT_CODES = {
  frame_changed: 0, transition: 1, abrupt_transition: 2, arrived: 3, clip_looped: 4,
  clip_ended: 5, frame_event: 6,
};
const QUALITY_CODES = { good: 0, inspect: 1, abrupt: 2 };

/** The log of `scriptText` played on `asset` with a new ctex.Player (lines, no newlines). */
export function runScript(ctex, asset, scriptText) {
  const player = new ctex.Player(asset);
  const out = [];
  let tick = 0;
  for (const raw of scriptText.split("\n")) {
    const [verb, a = "", b = ""] = raw.replace(/#.*/, "").trim().split(/\s+/);
    if (!verb) continue;
    if (verb === "tick") {
      for (let k = 0; k < Number(a); k++) {
        let s;
        tick++;
        try {
          s = player.update(1 / 60);
        } catch (error) {
          out.push(`t ${tick} update ${error.status}`);
          continue;
        }
        for (const e of player.events()) {
          out.push(`e ${tick} type ${EVENT_CODES[e.type]} f ${e.frame} pf ${e.previousFrame} ` +
                   `cost ${bits(e.cost)} q ${QUALITY_CODES[e.quality]} target ${e.target} ` +
                   `req ${e.request} clip ${e.clip} ev ${e.event}`);
        }
        out.push(`t ${tick} f ${s.frame} c ${s.clip} tr ${s.travelling ? 1 : 0} ` +
                 `dm ${s.deadlineMissed ? 1 : 0} bf ${s.blendFromFrame} bw ${bits(s.blendWeight)} ` +
                 `px ${bits(s.positionX)} py ${bits(s.positionY)} s ${bits(s.scale)} ` +
                 `ox ${bits(s.offsetX)} oy ${bits(s.offsetY)} bpx ${bits(s.blendFromPositionX)} ` +
                 `bpy ${bits(s.blendFromPositionY)} bs ${bits(s.blendFromScale)}`);
      }
      continue;
    }
    let status = "ok", request = 0;
    try {
      const result = (() => {
        switch (verb) {
          case "play": return player.play(a);
          case "goto": return player.goto(a);
          case "gotowithin": return player.gotoWithin(a, Math.fround(Number(b)));
          case "queue": return player.queue(a);
          case "gotoclip": return player.gotoClip(a);
          case "wander": return player.wander(a, { seed: BigInt(b) });
          case "speed": return player.setSpeed(Number(a));
          case "arrival": return player.setArrivalMode(Number(a));
          default: throw new Error(`unknown verb ${verb}`);
        }
      })();
      if (typeof result === "number") request = result;
    } catch (error) {
      if (!(error instanceof ctex.CtexError)) throw error;
      status = error.status;
    }
    out.push(`cmd ${tick} ${verb} ${a} -> ${status} req ${request} left ${player.planFramesLeft}`);
  }
  player.destroy();
  return out;
}
