// SPDX-License-Identifier: MIT
// The procedural cartoon data set. The character is a little rig (hip root, two legs, torso, two
// arms, head with cap and eyes) posed per frame by closed-form motion functions, then drawn part
// by part, back to front, from signed distance functions: coverage from the distance gives the
// anti-aliasing, and a band just inside each part's boundary gives the ink outline.
#include "ctex/bake/tools/synth.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "../core/helpers.h"
#include "ctex/bake/error.h"
#include "ctex/bake/file_util.h"
#include "ctex/splitmix64.h"

namespace ctex::bake {
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Clip table: name, share of the frames, hold (1 = on ones, 2 = on twos), nominal frames per
// motion cycle at 24 fps.
struct ClipSpec {
  const char* name;
  double share;
  int hold;
  double period;
};
constexpr ClipSpec kClipSpecs[kSynthClipCount] = {
    {"walk", 0.3, 1, 32.0},
    {"wave", 0.2, 2, 24.0},
    {"jump", 0.2, 1, 36.0},
    {"approach", 0.3, 1, 30.0},
};
enum ClipId { kWalk = 0, kWave = 1, kJump = 2, kApproach = 3 };

// SplitMix64 (ctex/splitmix64.h): the same frames from a seed on every standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  double Uniform() { return SplitMix64Uniform(state_); }  // [0, 1)
  double Jitter(double relative) { return 1.0 + relative * (2.0 * Uniform() - 1.0); }

 private:
  std::uint64_t state_;
};

struct Vec2 {
  double x = 0, y = 0;
};
Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
Vec2 operator*(Vec2 a, double s) {
  return {a.x * s, a.y * s};
}
double Dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
double Length(Vec2 a) {
  return std::sqrt(Dot(a, a));
}
// Rotation in the y-down character space; positive turns "up" (0, -1) towards "forward" (+x).
Vec2 Rotate(Vec2 p, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {p.x * c - p.y * s, p.x * s + p.y * c};
}
// Unit vector of a limb angle: 0 points straight down, positive swings forward.
Vec2 Dir(double angle) {
  return {std::sin(angle), std::cos(angle)};
}

using Rgb = std::array<float, 3>;

double Clamp01(double v) {
  return std::clamp(v, 0.0, 1.0);
}
double Smooth(double t) {
  t = Clamp01(t);
  return t * t * (3.0 - 2.0 * t);
}
double Lerp(double a, double b, double t) {
  return a + (b - a) * t;
}
double Positive(double v) {
  return v > 0 ? v : 0;
}
double Fract(double v) {
  return v - std::floor(v);
}

// Everything the seed decides, drawn once in a fixed order.
struct Style {
  Rgb ink, skin, shirt, trousers, shoes, cap, eye;
  double period[kSynthClipCount];
  double mod_phase[kSynthClipCount];
  double swing = 1;               // walk limb swing amplitude factor
  double wave = 1;                // wave forearm amplitude factor
  double jump_height = 1;         // apex height, character units
  double wave_x = 0, jump_x = 0;  // horizontal offsets, fractions of the width
  double approach_scale0 = 0.7, approach_scale1 = 1.2;
};

Rgb Shade(Rng& rng, Rgb base) {
  Rgb out;
  for (int c = 0; c < 3; ++c) out[c] = float(std::clamp(base[c] * rng.Jitter(0.06), 0.0, 255.0));
  return out;
}

Style MakeStyle(std::uint64_t seed) {
  Rng rng(seed ^ 0x6A09E667F3BCC909ull);
  Style s;
  // Colours stay far from the blue key colour (and from each other) whatever the jitter.
  s.ink = {30, 24, 36};
  s.skin = Shade(rng, {250, 206, 160});
  s.shirt = Shade(rng, {222, 68, 56});
  s.trousers = Shade(rng, {120, 80, 56});
  s.shoes = Shade(rng, {240, 236, 226});
  s.cap = Shade(rng, {250, 190, 40});
  s.eye = {255, 255, 255};
  for (int c = 0; c < kSynthClipCount; ++c) {
    s.period[c] = kClipSpecs[c].period * rng.Jitter(0.08);
    s.mod_phase[c] = kTwoPi * rng.Uniform();
  }
  s.swing = rng.Jitter(0.1);
  s.wave = rng.Jitter(0.1);
  s.jump_height = 0.48 * rng.Jitter(0.08);
  s.wave_x = 0.04 * (2.0 * rng.Uniform() - 1.0);
  s.jump_x = 0.04 * (2.0 * rng.Uniform() - 1.0);
  s.approach_scale0 = 0.7 * rng.Jitter(0.03);
  s.approach_scale1 = 1.2 * rng.Jitter(0.03);
  return s;
}

struct Plan {
  SynthOptions options;
  std::vector<SynthClipInfo> clips;
  Style style;
  double unit = 1;  // pixels per character unit at scale 1 (the character stands ~1.1 units tall)
};

std::vector<SynthClipInfo> SplitClips(int frames) {
  // Largest-remainder split by share, then lift short clips to the minimum from the longest.
  int counts[kSynthClipCount];
  double remainders[kSynthClipCount];
  int assigned = 0;
  for (int c = 0; c < kSynthClipCount; ++c) {
    const double exact = frames * kClipSpecs[c].share;
    counts[c] = int(std::floor(exact));
    remainders[c] = exact - counts[c];
    assigned += counts[c];
  }
  while (assigned < frames) {
    int best = 0;
    for (int c = 1; c < kSynthClipCount; ++c) {
      if (remainders[c] > remainders[best]) best = c;
    }
    ++counts[best];
    remainders[best] = -1;
    ++assigned;
  }
  for (int c = 0; c < kSynthClipCount; ++c) {
    while (counts[c] < kSynthMinClipFrames) {
      const int longest = int(std::max_element(counts, counts + kSynthClipCount) - counts);
      --counts[longest];
      ++counts[c];
    }
  }
  std::vector<SynthClipInfo> clips(kSynthClipCount);
  int first = 0;
  for (int c = 0; c < kSynthClipCount; ++c) {
    clips[c].name = kClipSpecs[c].name;
    clips[c].first_frame = first;
    clips[c].frame_count = counts[c];
    clips[c].hold = kClipSpecs[c].hold;
    first += counts[c];
  }
  return clips;
}

Plan MakePlan(const SynthOptions& options) {
  options.Validate();
  Plan plan;
  plan.options = options;
  plan.style = MakeStyle(options.seed);
  plan.clips = SplitClips(options.frames);
  for (int c = 0; c < kSynthClipCount; ++c) {
    const double n = plan.clips[c].frame_count;
    plan.clips[c].cycles = std::max(1, int(std::lround(n / plan.style.period[c])));
  }
  plan.unit = 0.46 * std::min(double(options.height), 1.3 * options.width);
  return plan;
}

// ---------------------------------------------------------------------------------------------
// Rig. Character space: units of roughly the standing height, origin at the hip, y down, +x
// forward.

constexpr double kThigh = 0.19, kShin = 0.19, kLegRadius = 0.055;
constexpr double kFootLength = 0.08, kFootRadius = 0.05;
constexpr double kUpperArm = 0.17, kForearm = 0.16, kArmRadius = 0.042, kHandRadius = 0.058;
constexpr double kHeadRadius = 0.16;

struct Leg {
  Vec2 hip, knee, ankle, toe;
};
struct Arm {
  Vec2 shoulder, elbow, wrist, hand;
};

Leg PoseLeg(double side, double hip_angle, double knee) {
  Leg leg;
  leg.hip = {0.02 * side, 0.0};
  leg.knee = leg.hip + Dir(hip_angle) * kThigh;
  const double shin = hip_angle - knee;
  leg.ankle = leg.knee + Dir(shin) * kShin;
  // The foot stays near horizontal: it follows the shin only partly.
  leg.toe = leg.ankle + Dir(kPi / 2 + 0.4 * shin) * kFootLength;
  return leg;
}

Arm PoseArm(double side, double lean, double shoulder, double elbow) {
  Arm arm;
  arm.shoulder = Rotate({0.02 * side, -0.28}, lean);
  const double upper = shoulder + lean;  // arm angles are relative to the torso
  arm.elbow = arm.shoulder + Dir(upper) * kUpperArm;
  const double fore = upper + elbow;
  arm.wrist = arm.elbow + Dir(fore) * kForearm;
  arm.hand = arm.wrist + Dir(fore) * 0.02;
  return arm;
}

// Lowest point of the legs (largest y), character units: what touches the ground.
double LowestPoint(const SynthPose& pose) {
  double lowest = -1e9;
  for (const Leg& leg :
       {PoseLeg(-1, pose.hip_back, pose.knee_back), PoseLeg(1, pose.hip_front, pose.knee_front)}) {
    lowest = std::max({lowest, leg.knee.y + kLegRadius, leg.ankle.y + kLegRadius,
                       leg.ankle.y + kFootRadius, leg.toe.y + kFootRadius});
  }
  return lowest;
}

// Puts the feet on `ground_y` (canvas pixels) after squash, `lift` character units above it.
void PlaceOnGround(SynthPose& pose, const SynthPose& contact_pose, double unit, double ground_y,
                   double lift) {
  const double k = unit * pose.scale;
  pose.root_y = ground_y - LowestPoint(contact_pose) * k * pose.squash - lift * k;
}

// ---------------------------------------------------------------------------------------------
// Motions. Each takes the cycle phase in [0, 1) and an amplitude factor near 1.

void WalkPose(SynthPose& pose, double phase, double amp) {
  const double s = std::sin(kTwoPi * phase), c = std::cos(kTwoPi * phase);
  const double bob = std::cos(2.0 * kTwoPi * phase);
  pose.hip_front = 0.42 * amp * s;
  pose.hip_back = -0.42 * amp * s;
  // The swinging leg (hip angle increasing) bends its knee most at mid-swing.
  const double swing_front = Positive(c), swing_back = Positive(-c);
  pose.knee_front = 0.1 + 0.9 * amp * swing_front * swing_front;
  pose.knee_back = 0.1 + 0.9 * amp * swing_back * swing_back;
  // Arms swing against the legs on the same side of the body.
  pose.shoulder_front = -0.38 * amp * s;
  pose.shoulder_back = 0.38 * amp * s;
  pose.elbow_front = 0.3 + 0.35 * (0.5 - 0.5 * s);
  pose.elbow_back = 0.3 + 0.35 * (0.5 + 0.5 * s);
  pose.lean = 0.07 + 0.02 * bob;
  pose.head_tilt = 0.03 * bob;
  pose.squash = 1.0 + 0.015 * bob;
}

void WavePose(SynthPose& pose, double phase, double amp) {
  const double s = std::sin(kTwoPi * phase);
  pose.hip_front = 0.08 + 0.03 * s;
  pose.hip_back = -0.08 + 0.03 * s;
  pose.knee_front = 0.06;
  pose.knee_back = 0.08;
  pose.shoulder_back = -0.12 + 0.04 * s;
  pose.elbow_back = 0.25;
  pose.shoulder_front = 1.7 + 0.06 * amp * s;  // raised forward to shoulder height
  pose.elbow_front = 0.85 + 0.5 * amp * s;     // the forearm, held up, waves to and fro
  pose.lean = -0.03 + 0.03 * s;
  pose.head_tilt = -0.1 + 0.05 * std::sin(kTwoPi * phase + 0.8);
  pose.squash = 1.0;
}

// Jump: stand, crouch, stretch at take-off, tuck at the apex, extend, squash on landing, stand.
struct JumpKey {
  double phase, crouch, tuck, squash, shoulder, elbow;
};
constexpr JumpKey kJumpKeys[] = {
    {0.00, 0.00, 0.0, 1.00, -0.15, 0.25}, {0.08, 0.12, 0.0, 0.98, -0.35, 0.30},
    {0.24, 1.00, 0.0, 0.86, -0.90, 0.40}, {0.34, 0.00, 0.0, 1.15, 2.70, 0.10},
    {0.57, 0.00, 0.8, 1.00, 2.00, 0.60},  {0.78, 0.00, 0.1, 1.06, 1.30, 0.30},
    {0.86, 0.85, 0.0, 0.84, 0.60, 0.50},  {1.00, 0.00, 0.0, 1.00, -0.15, 0.25},
};
constexpr double kTakeOff = 0.34, kTouchDown = 0.80;

// Returns the height above the ground in character units; fills the pose and the contact pose
// (the legs without the airborne tuck, which must not move the hip).
double JumpPose(SynthPose& pose, SynthPose& contact, double phase, double height) {
  int k = 0;
  while (k + 2 < int(std::size(kJumpKeys)) && phase >= kJumpKeys[k + 1].phase) ++k;
  const JumpKey& a = kJumpKeys[k];
  const JumpKey& b = kJumpKeys[k + 1];
  const double t = Smooth((phase - a.phase) / (b.phase - a.phase));
  const double crouch = Lerp(a.crouch, b.crouch, t), tuck = Lerp(a.tuck, b.tuck, t);
  pose.squash = Lerp(a.squash, b.squash, t);
  pose.shoulder_front = Lerp(a.shoulder, b.shoulder, t);
  pose.shoulder_back = pose.shoulder_front - 0.15;
  pose.elbow_front = Lerp(a.elbow, b.elbow, t);
  pose.elbow_back = pose.elbow_front + 0.1;
  pose.lean = 0.05 + 0.35 * crouch;
  pose.head_tilt = -0.15 * crouch + 0.1 * tuck;
  contact = pose;
  contact.hip_front = 0.95 * crouch + 0.06;
  contact.hip_back = 0.95 * crouch - 0.06;
  contact.knee_front = contact.knee_back = 1.9 * crouch;
  pose.hip_front = contact.hip_front + 0.9 * tuck;
  pose.hip_back = contact.hip_back + 0.8 * tuck;
  pose.knee_front = contact.knee_front + 1.6 * tuck;
  pose.knee_back = contact.knee_back + 1.5 * tuck;
  if (phase <= kTakeOff || phase >= kTouchDown) return 0.0;
  const double u = (phase - kTakeOff) / (kTouchDown - kTakeOff);
  return 4.0 * height * u * (1.0 - u);  // ballistic arc
}

struct Posed {
  SynthPose pose;
  double phase = 0;
};

Posed PoseFrame(const Plan& plan, int clip_index, int frame_in_clip) {
  const SynthClipInfo& clip = plan.clips[clip_index];
  const Style& st = plan.style;
  const double w = plan.options.width, h = plan.options.height;
  // A held drawing repeats the pose of the first frame it is shown on.
  const int drawn = frame_in_clip - frame_in_clip % clip.hold;
  const double n = clip.frame_count;
  const double t = drawn / (n - 1.0);  // progress through the clip, [0, 1]
  Posed out;
  out.phase = Fract(clip.cycles * drawn / n);
  // A slow amplitude drift, not locked to the cycle, so repeated cycles are not pixel-identical.
  const double drift = 1.0 + 0.08 * std::sin(kTwoPi * drawn / (st.period[clip_index] * 2.618) +
                                             st.mod_phase[clip_index]);
  SynthPose& pose = out.pose;
  const double margin = 0.03 * w + 2.0;
  switch (clip_index) {
    case kWalk: {
      WalkPose(pose, out.phase, st.swing * drift);
      const double extent = 0.36 * plan.unit;  // half-width of the character about the hip
      pose.root_x = Lerp(margin + extent, w - margin - extent, t);
      PlaceOnGround(pose, pose, plan.unit, 0.76 * h, 0.0);
      break;
    }
    case kWave: {
      WavePose(pose, out.phase, st.wave * drift);
      pose.root_x = (0.5 + st.wave_x) * w;
      PlaceOnGround(pose, pose, plan.unit, 0.76 * h, 0.0);
      break;
    }
    case kJump: {
      SynthPose contact;
      const double lift = JumpPose(pose, contact, out.phase, st.jump_height * drift);
      pose.root_x = (0.5 + st.jump_x) * w;
      PlaceOnGround(pose, contact, plan.unit, 0.95 * h, lift);
      break;
    }
    default: {  // kApproach: walking towards the camera, down and to the right, growing
      WalkPose(pose, out.phase, 0.9 * st.swing * drift);
      pose.scale = st.approach_scale0 * std::pow(st.approach_scale1 / st.approach_scale0, t);
      pose.root_x = Lerp(0.32 * w, 0.58 * w, t);
      PlaceOnGround(pose, pose, plan.unit, Lerp(0.62 * h, 0.96 * h, t), 0.0);
      break;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Drawing.

struct Prim {
  enum Kind { kCapsule, kEllipse, kDome } kind = kCapsule;
  Vec2 a, b;     // capsule ends; ellipse / dome centre in a
  double r = 0;  // capsule / dome radius
  double rx = 0, ry = 0;
  double cos = 1, sin = 0;  // ellipse / dome rotation, precomputed (this is the inner loop)
  double cut = 0;           // dome: keeps local y < cut
};

Prim Capsule(Vec2 a, Vec2 b, double r) {
  Prim p;
  p.kind = Prim::kCapsule;
  p.a = a;
  p.b = b;
  p.r = r;
  return p;
}
Prim Ellipse(Vec2 c, double rx, double ry, double angle) {
  Prim p;
  p.kind = Prim::kEllipse;
  p.a = c;
  p.rx = rx;
  p.ry = ry;
  p.cos = std::cos(angle);
  p.sin = std::sin(angle);
  return p;
}
Prim Circle(Vec2 c, double r) {
  return Ellipse(c, r, r, 0.0);
}
Prim Dome(Vec2 c, double r, double angle, double cut) {
  Prim p;
  p.kind = Prim::kDome;
  p.a = c;
  p.r = r;
  p.cos = std::cos(angle);
  p.sin = std::sin(angle);
  p.cut = cut;
  return p;
}

// Into the primitive's own frame (the inverse of Rotate by its angle).
Vec2 Unrotate(Vec2 v, const Prim& p) {
  return {v.x * p.cos + v.y * p.sin, v.y * p.cos - v.x * p.sin};
}

double PrimDistance(const Prim& p, Vec2 q) {
  switch (p.kind) {
    case Prim::kCapsule: {
      const Vec2 pa = q - p.a, ba = p.b - p.a;
      const double len2 = Dot(ba, ba);
      const double t = len2 > 0 ? Clamp01(Dot(pa, ba) / len2) : 0.0;
      return Length(pa - ba * t) - p.r;
    }
    case Prim::kEllipse: {
      if (p.rx == p.ry) return Length(q - p.a) - p.rx;  // a circle
      const Vec2 l = Unrotate(q - p.a, p);
      // First-order distance: the implicit function divided by its gradient length.
      const double k0 = Length({l.x / p.rx, l.y / p.ry});
      const double k1 = Length({l.x / (p.rx * p.rx), l.y / (p.ry * p.ry)});
      return k1 > 1e-12 ? k0 * (k0 - 1.0) / k1 : -std::min(p.rx, p.ry);
    }
    default: {
      const Vec2 l = Unrotate(q - p.a, p);
      return std::max(Length(l) - p.r, l.y - p.cut);
    }
  }
}

void PrimBounds(const Prim& p, Vec2& lo, Vec2& hi) {
  Vec2 a, b;
  if (p.kind == Prim::kCapsule) {
    a = {std::min(p.a.x, p.b.x) - p.r, std::min(p.a.y, p.b.y) - p.r};
    b = {std::max(p.a.x, p.b.x) + p.r, std::max(p.a.y, p.b.y) + p.r};
  } else {
    const double r = p.kind == Prim::kEllipse ? std::max(p.rx, p.ry) : p.r;
    a = {p.a.x - r, p.a.y - r};
    b = {p.a.x + r, p.a.y + r};
  }
  lo = {std::min(lo.x, a.x), std::min(lo.y, a.y)};
  hi = {std::max(hi.x, b.x), std::max(hi.y, b.y)};
}

// One flat-coloured shape: the union of up to three primitives, outlined as a whole.
struct Part {
  Prim prims[3];
  int count = 0;
  Rgb fill{};
  double ink = 1;  // outline width factor; 0 = no outline (the part is drawn in its fill only)
};

struct PartList {
  Part parts[20];
  int count = 0;
  void Add(Rgb fill, double ink, std::initializer_list<Prim> prims) {
    Part& part = parts[count++];
    part.fill = fill;
    part.ink = ink;
    for (const Prim& p : prims) part.prims[part.count++] = p;
  }
};

Rgb Darker(Rgb c) {
  return {c[0] * 0.8f, c[1] * 0.8f, c[2] * 0.8f};
}

PartList BuildParts(const SynthPose& pose, const Style& st) {
  PartList list;
  const Leg back_leg = PoseLeg(-1, pose.hip_back, pose.knee_back);
  const Leg front_leg = PoseLeg(1, pose.hip_front, pose.knee_front);
  const Arm back_arm = PoseArm(-1, pose.lean, pose.shoulder_back, pose.elbow_back);
  const Arm front_arm = PoseArm(1, pose.lean, pose.shoulder_front, pose.elbow_front);
  const double head_angle = pose.lean + pose.head_tilt;
  const Vec2 neck = Rotate({0.0, -0.34}, pose.lean);
  const Vec2 head = neck + Rotate({0.0, -0.15}, head_angle);
  auto on_head = [&](Vec2 local) { return head + Rotate(local, head_angle); };

  // Back to front. Far limbs are a shade darker, as in cel animation.
  list.Add(Darker(st.shirt), 1,
           {Capsule(back_arm.shoulder, back_arm.elbow, kArmRadius),
            Capsule(back_arm.elbow, back_arm.wrist, kArmRadius)});
  list.Add(Darker(st.skin), 1, {Circle(back_arm.hand, kHandRadius)});
  list.Add(Darker(st.trousers), 1,
           {Capsule(back_leg.hip, back_leg.knee, kLegRadius),
            Capsule(back_leg.knee, back_leg.ankle, kLegRadius)});
  list.Add(Darker(st.shoes), 1, {Capsule(back_leg.ankle, back_leg.toe, kFootRadius)});
  list.Add(st.shirt, 1, {Ellipse(Rotate({0.0, -0.16}, pose.lean), 0.16, 0.21, pose.lean)});
  list.Add(st.trousers, 1,
           {Capsule(front_leg.hip, front_leg.knee, kLegRadius),
            Capsule(front_leg.knee, front_leg.ankle, kLegRadius)});
  list.Add(st.shoes, 1, {Capsule(front_leg.ankle, front_leg.toe, kFootRadius)});
  list.Add(st.skin, 1, {Circle(head, kHeadRadius), Circle(on_head({0.155, 0.02}), 0.043)});
  list.Add(st.cap, 1,
           {Dome(head, 0.17, head_angle, -0.045),
            Capsule(on_head({0.02, -0.05}), on_head({0.25, -0.038}), 0.025)});
  const Vec2 eye_far = on_head({0.045, -0.002}), eye_near = on_head({0.108, 0.004});
  list.Add(st.eye, 0.6, {Ellipse(eye_far, 0.03, 0.045, head_angle)});
  list.Add(st.eye, 0.6, {Ellipse(eye_near, 0.034, 0.05, head_angle)});
  list.Add(st.ink, 0,
           {Circle(eye_far + Rotate({0.01, 0.008}, head_angle), 0.016),
            Circle(eye_near + Rotate({0.012, 0.008}, head_angle), 0.018)});
  list.Add(st.ink, 0, {Capsule(on_head({0.075, 0.095}), on_head({0.13, 0.08}), 0.011)});
  list.Add(st.shirt, 1,
           {Capsule(front_arm.shoulder, front_arm.elbow, kArmRadius),
            Capsule(front_arm.elbow, front_arm.wrist, kArmRadius)});
  list.Add(st.skin, 1, {Circle(front_arm.hand, kHandRadius)});
  return list;
}

struct Rendered {
  RgbaImage image;
  double centroid_x = 0, centroid_y = 0, area = 0;
};

Rendered Draw(const Plan& plan, const SynthPose& pose) {
  const int w = plan.options.width, h = plan.options.height;
  const double k = plan.unit * pose.scale;  // pixels per character unit
  const double kx = k / pose.squash, ky = k * pose.squash;
  const double ink_px = std::max(1.0, 0.016 * k);
  const Style& st = plan.style;
  const PartList list = BuildParts(pose, st);

  // Premultiplied RGBA accumulation, composited "over" part by part.
  std::vector<float> acc(std::size_t(w) * h * 4, 0.0f);
  for (int pi = 0; pi < list.count; ++pi) {
    const Part& part = list.parts[pi];
    Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
    for (int i = 0; i < part.count; ++i) PrimBounds(part.prims[i], lo, hi);
    // Only pixels whose centre can be within half a pixel of the shape are visited.
    const int x0 = std::max(0, int(std::floor(pose.root_x + lo.x * kx - 1.0)));
    const int x1 = std::min(w - 1, int(std::ceil(pose.root_x + hi.x * kx + 1.0)));
    const int y0 = std::max(0, int(std::floor(pose.root_y + lo.y * ky - 1.0)));
    const int y1 = std::min(h - 1, int(std::ceil(pose.root_y + hi.y * ky + 1.0)));
    const double band = ink_px * part.ink;
    for (int y = y0; y <= y1; ++y) {
      const double qy = (y + 0.5 - pose.root_y) / ky;
      float* row = &acc[std::size_t(y) * w * 4];
      for (int x = x0; x <= x1; ++x) {
        const Vec2 q{(x + 0.5 - pose.root_x) / kx, qy};
        double d = PrimDistance(part.prims[0], q);
        for (int i = 1; i < part.count; ++i) d = std::min(d, PrimDistance(part.prims[i], q));
        d *= k;  // to pixels (squash makes this approximate, by at most ~15%)
        if (d >= 0.5) continue;
        const float a = float(std::min(1.0, 0.5 - d));
        // Ink within `band` of the edge, fill inside it, a one-pixel ramp between.
        const float t = band > 0 ? float(Clamp01(d + band + 0.5)) : 0.0f;
        float* px = &row[std::size_t(x) * 4];
        for (int c = 0; c < 3; ++c) {
          const float colour = part.fill[c] + (st.ink[c] - part.fill[c]) * t;
          px[c] = colour * a + px[c] * (1.0f - a);
        }
        px[3] = a + px[3] * (1.0f - a);
      }
    }
  }

  Rendered out;
  out.image = RgbaImage(w, h);
  double sum = 0, sum_x = 0, sum_y = 0;
  const bool transparent = plan.options.transparent;
  // Values are clamped to be non-negative, so adding 0.5 and truncating rounds them.
  auto to_byte = [](float v) { return std::uint8_t(std::clamp(v, 0.0f, 255.0f) + 0.5f); };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float* px = &acc[(std::size_t(y) * w + x) * 4];
      std::uint8_t* o = out.image.At(x, y);
      const int alpha = to_byte(px[3] * 255.0f);
      if (transparent) {
        for (int c = 0; c < 3; ++c) o[c] = alpha == 0 ? 0 : to_byte(px[c] / px[3]);
        o[3] = std::uint8_t(alpha);
      } else {
        for (int c = 0; c < 3; ++c) o[c] = to_byte(px[c] + kSynthBackground[c] * (1.0f - px[3]));
        o[3] = 255;
      }
      if (alpha > 0) {
        sum += alpha;
        sum_x += alpha * (x + 0.5);
        sum_y += alpha * (y + 0.5);
      }
    }
  }
  out.area = sum / 255.0;
  if (sum > 0) {
    out.centroid_x = sum_x / sum;
    out.centroid_y = sum_y / sum;
  }
  return out;
}

SynthFrame RenderFrame(const Plan& plan, int global_index) {
  if (global_index < 0 || global_index >= plan.options.frames) {
    throw Error("synth: frame index " + std::to_string(global_index) + " is outside [0, " +
                std::to_string(plan.options.frames) + ")");
  }
  int clip_index = 0;
  while (clip_index + 1 < kSynthClipCount &&
         global_index >= plan.clips[clip_index + 1].first_frame) {
    ++clip_index;
  }
  const SynthClipInfo& clip = plan.clips[clip_index];
  SynthFrame frame;
  frame.clip = clip.name;
  frame.clip_index = clip_index;
  frame.global_index = global_index;
  frame.frame_in_clip = global_index - clip.first_frame;
  frame.file = clip.name + "_" + std::to_string(frame.frame_in_clip + 1) + ".png";
  const Posed posed = PoseFrame(plan, clip_index, frame.frame_in_clip);
  frame.phase = posed.phase;
  frame.pose = posed.pose;
  Rendered r = Draw(plan, posed.pose);
  frame.centroid_x = r.centroid_x;
  frame.centroid_y = r.centroid_y;
  frame.area = r.area;
  frame.image = std::move(r.image);
  return frame;
}

// ---------------------------------------------------------------------------------------------
// Output.

// Locale-independent fixed-point formatting.
void AppendNumber(std::string& out, double value, int decimals) {
  char buf[64];
  const auto result =
      std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  out.append(buf, result.ptr);
}

constexpr const char* kTruthHeader =
    "file,clip,frame,phase,root_x,root_y,squash,lean,head_tilt,shoulder_back,elbow_back,"
    "shoulder_front,elbow_front,hip_back,knee_back,hip_front,knee_front,centroid_x,centroid_y,"
    "scale,area\n";

std::string TruthRow(const SynthFrame& f) {
  const SynthPose& p = f.pose;
  std::string row = f.file + "," + f.clip + "," + std::to_string(f.frame_in_clip);
  for (double v : {f.phase, p.root_x, p.root_y, p.squash, p.lean, p.head_tilt, p.shoulder_back,
                   p.elbow_back, p.shoulder_front, p.elbow_front, p.hip_back, p.knee_back,
                   p.hip_front, p.knee_front, f.centroid_x, f.centroid_y, p.scale, f.area}) {
    row += ',';
    AppendNumber(row, v, 6);
  }
  row += '\n';
  return row;
}

// True for "<clip>_<n>.png" with a clip of ours and n (no leading zero) beyond that clip's frame
// count: a leftover of an earlier run with more frames.
bool IsStaleFrameFile(const std::string& name, const std::vector<SynthClipInfo>& clips) {
  for (const SynthClipInfo& clip : clips) {
    const std::string prefix = clip.name + "_";
    if (name.size() <= prefix.size() + 4 || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - 4, 4, ".png") != 0) {
      continue;
    }
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - 4);
    if (digits.empty() || digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      continue;
    }
    const long n = std::stol(digits);
    return digits[0] != '0' && n > clip.frame_count;
  }
  return false;
}

}  // namespace

void SynthOptions::Validate() const {
  const int min_frames = kSynthClipCount * kSynthMinClipFrames;
  if (frames < min_frames || frames > kSynthMaxFrames) {
    throw Error("synth: frames must be in [" + std::to_string(min_frames) + ", " +
                std::to_string(kSynthMaxFrames) + "], got " + std::to_string(frames));
  }
  if (width < 32 || width > 4096) {
    throw Error("synth: width must be in [32, 4096] pixels, got " + std::to_string(width));
  }
  if (height < 32 || height > 4096) {
    throw Error("synth: height must be in [32, 4096] pixels, got " + std::to_string(height));
  }
}

std::vector<SynthClipInfo> SynthClips(const SynthOptions& options) {
  return MakePlan(options).clips;
}

SynthFrame RenderSynthFrame(const SynthOptions& options, int global_frame_index) {
  return RenderFrame(MakePlan(options), global_frame_index);
}

void WriteSynthetic(const std::string& out_dir, const SynthOptions& options,
                    ProgressSink* progress) {
  const Plan plan = MakePlan(options);
  const fs::path dir(out_dir);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw Error(out_dir + ": synth output exists and is not a directory");
  }
  fs::create_directories(dir, ec);
  if (ec) throw Error(out_dir + ": cannot create the synth output directory: " + ec.message());
  // A loader takes every "<clip>_<n>.png", so leftovers of a longer run would join the set.
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file(ec) &&
        IsStaleFrameFile(entry.path().filename().string(), plan.clips)) {
      fs::remove(entry.path(), ec);
      if (ec) throw Error(entry.path().string() + ": cannot remove stale frame: " + ec.message());
    }
  }
  if (ec) throw Error(out_dir + ": cannot list the synth output directory: " + ec.message());

  const int n = options.frames;
  std::vector<std::string> rows(n);  // truth.csv lines; the images are not kept
  StageTimer timer(progress, "synth", n);
  internal::ParallelFor(n, [&](int i) {
    SynthFrame frame = RenderFrame(plan, i);
    WriteImage((dir / frame.file).string(), frame.image, options.transparent);
    rows[i] = TruthRow(frame);
    timer.Add();
  });
  std::string csv = kTruthHeader;
  for (const std::string& row : rows) csv += row;
  WriteFileAtomically((dir / "truth.csv").string(), csv);
  timer.Finish();
}

}  // namespace ctex::bake
