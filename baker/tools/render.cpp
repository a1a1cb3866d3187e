// SPDX-License-Identifier: MIT
// Clips of a model as frames: options, clip selection and timing, the shared camera framing, and
// parallel rendering in memory or into clip folders that DiscoverClips reads back.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "../core/helpers.h"
#include "ctex/bake/error.h"
#include "ctex/bake/tools/gltf_pose.h"
#include "ctex/bake/tools/rasterise.h"
#include "ctex/bake/tools/render.h"

namespace ctex::bake {
namespace {

namespace fs = std::filesystem;

constexpr float kPi = 3.14159265358979f;

bool PosesEqual(const Pose& a, const Pose& b) {
  constexpr float kTolerance = 1e-4f;
  for (std::size_t i = 0; i < a.translation.size(); ++i) {
    const float scale = 1.0f + glm::length(a.translation[i]);
    if (glm::length(a.translation[i] - b.translation[i]) > kTolerance * scale) return false;
    if (std::abs(std::abs(glm::dot(a.rotation[i], b.rotation[i])) - 1.0f) > kTolerance)
      return false;
    if (glm::length(a.scale[i] - b.scale[i]) > kTolerance * glm::length(a.scale[i])) return false;
    if (a.weights[i].size() != b.weights[i].size()) return false;
    for (std::size_t k = 0; k < a.weights[i].size(); ++k) {
      if (std::abs(a.weights[i][k] - b.weights[i][k]) > kTolerance) return false;
    }
  }
  return true;
}

// Runs body(job, thread) for jobs [0, count) in parallel (ParallelFor: the error of the lowest
// failing job is rethrown); `thread` is the OpenMP thread running the job, for per-thread state.
template <typename Body>
void ParallelJobs(int count, Body body) {
  internal::ParallelFor(count, [&](int job) { body(job, omp_get_thread_num()); });
}

struct Job {
  int clip;
  int frame;
};

// Creates frames_dir/<NN>_<name> and removes frames an earlier render of the clip left there
// (at another fps there would be more), so the folder holds exactly the new frames.
ClipFolder PrepareClipFolder(const std::string& frames_dir, const RenderedClip& clip, int index) {
  char prefix[16];
  std::snprintf(prefix, sizeof prefix, "%02d_", index + 1);
  ClipFolder folder{clip.name, (fs::path(frames_dir) / (prefix + clip.name)).string(),
                    int(clip.times.size())};
  std::error_code ec;
  fs::create_directories(folder.folder, ec);
  if (ec) throw Error(folder.folder + ": cannot create folder: " + ec.message());
  const std::string stem = clip.name + "_";
  for (const auto& entry : fs::directory_iterator(folder.folder, ec)) {
    const std::string file = entry.path().filename().string();
    if (file.size() > stem.size() + 4 && file.compare(0, stem.size(), stem) == 0 &&
        file.compare(file.size() - 4, 4, ".png") == 0 &&
        file.find_first_not_of("0123456789", stem.size()) == file.size() - 4) {
      fs::remove(entry.path(), ec);
    }
  }
  if (ec) throw Error(folder.folder + ": cannot clear old frames: " + ec.message());
  return folder;
}

}  // namespace

void RenderOptions::Validate() const {
  auto fail = [](const std::string& what) { throw Error("render: " + what); };
  if (width < 16 || width > 4096 || height < 16 || height > 4096) {
    fail("size " + std::to_string(width) + "x" + std::to_string(height) +
         ": each side must be in [16, 4096] pixels");
  }
  if (!(fps > 0 && fps <= 1000)) fail("fps must be in (0, 1000]");
  if (!std::isfinite(yaw_degrees)) fail("yaw must be a finite number of degrees");
  if (!(elevation_degrees >= -89 && elevation_degrees <= 89))
    fail("elevation must be in [-89, 89] degrees");
  if (supersample < 1 || supersample > 8) fail("supersample must be in [1, 8]");
  if (bands != 2 && bands != 3) fail("bands must be 2 or 3");
  if (!(outline_width >= 0 && outline_width <= 8)) fail("outline width must be in [0, 8] pixels");
  if (!(margin >= 0 && margin <= 0.4f)) fail("margin must be in [0, 0.4]");
}

void ParseView(const std::string& text, RenderOptions* options) {
  if (text == "front") {
    options->yaw_degrees = 0;
  } else if (text == "side") {
    options->yaw_degrees = 90;
  } else if (text == "three-quarter") {
    options->yaw_degrees = 45;
  } else if (text.rfind("yaw=", 0) == 0) {
    const std::string number = text.substr(4);
    char* end = nullptr;
    const double value = std::strtod(number.c_str(), &end);
    if (number.empty() || *end != '\0' || !std::isfinite(value)) {
      throw Error("view '" + text + "': yaw=DEG needs a number of degrees");
    }
    options->yaw_degrees = float(value);
  } else {
    throw Error("view '" + text + "': expected front, side, three-quarter or yaw=DEG");
  }
}

std::array<std::uint8_t, 3> ParseColour(const std::string& text) {
  std::string hex = text.size() && text[0] == '#' ? text.substr(1) : text;
  if (hex.size() != 6 || hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
    throw Error("colour '" + text + "': expected #rrggbb");
  }
  std::array<std::uint8_t, 3> colour;
  for (int i = 0; i < 3; ++i)
    colour[i] = std::uint8_t(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
  return colour;
}

glm::vec3 Camera::Project(const glm::vec3& p) const {
  const glm::vec3 d = p - center;
  return glm::vec3(width * 0.5f + glm::dot(d, right) * pixels_per_unit,
                   height * 0.5f - glm::dot(d, up) * pixels_per_unit, glm::dot(d, toward_viewer));
}

std::string ClipName(const std::string& animation_name, int index) {
  std::string name = animation_name.substr(animation_name.rfind('|') + 1);
  for (char& c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || std::string("/\\:*?\"<>|").find(c) != std::string::npos) c = '_';
  }
  while (!name.empty() && (name.back() == '_' || name.back() == ' ' || name.back() == '.')) {
    name.pop_back();
  }
  while (!name.empty() && (name.front() == '.' || name.front() == ' ')) name.erase(0, 1);
  // A name ending in "(<n>)" would be read back as a frame number by DiscoverClips.
  if (name.empty() || name.back() == ')')
    name = name.empty() ? "clip" + std::to_string(index) : name + "_";
  return name;
}

std::vector<int> SelectAnimations(const Model& model, const RenderOptions& options) {
  std::vector<int> selected;
  if (options.animations.empty()) {
    for (std::size_t i = 0; i < model.animations.size(); ++i) selected.push_back(int(i));
    return selected;
  }
  for (const std::string& wanted : options.animations) {
    int found = model.FindAnimation(wanted);
    if (found < 0) {
      for (std::size_t i = 0; i < model.animations.size(); ++i) {
        const std::string& name = model.animations[i].name;
        if (name.substr(name.rfind('|') + 1) == wanted) {
          found = int(i);
          break;
        }
      }
    }
    if (found < 0) {
      std::string names;
      for (const Animation& a : model.animations) names += (names.empty() ? "" : ", ") + a.name;
      throw Error(model.source + ": no animation named '" + wanted +
                  "' (animations: " + (names.empty() ? std::string("none") : names) + ")");
    }
    if (std::find(selected.begin(), selected.end(), found) == selected.end())
      selected.push_back(found);
  }
  return selected;
}

std::vector<float> ClipTimes(const Model& model, int animation, float fps) {
  if (animation < 0) return {0.0f};
  const Animation& a = model.animations[animation];
  const float duration = a.end - a.start;
  std::vector<float> times;
  // Frames at start + k / fps strictly before the end (tolerating rounding of the key times).
  const int steps = int(std::ceil(duration * fps - 1e-3f));
  for (int k = 0; k < std::max(steps, 1); ++k) times.push_back(a.start + float(k) / fps);
  if (steps >= 1) {
    Pose first, last;
    PoseModel(model, animation, a.start, &first);
    PoseModel(model, animation, a.end, &last);
    if (!PosesEqual(first, last)) times.push_back(a.end);
  }
  return times;
}

Camera FrameModel(const Model& model, const std::vector<int>& animations,
                  const RenderOptions& options) {
  options.Validate();
  Camera camera;
  camera.width = options.width;
  camera.height = options.height;
  const float yaw = options.yaw_degrees * kPi / 180,
              elevation = options.elevation_degrees * kPi / 180;
  camera.toward_viewer = glm::vec3(std::sin(yaw) * std::cos(elevation), std::sin(elevation),
                                   std::cos(yaw) * std::cos(elevation));
  camera.right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), camera.toward_viewer));
  camera.up = glm::cross(camera.toward_viewer, camera.right);

  std::vector<Job> jobs;
  std::vector<std::vector<float>> times;
  std::vector<int> clips = animations;
  if (clips.empty()) clips.push_back(-1);
  for (std::size_t c = 0; c < clips.size(); ++c) {
    times.push_back(ClipTimes(model, clips[c], options.fps));
    for (std::size_t f = 0; f < times[c].size(); ++f) jobs.push_back({int(c), int(f)});
  }
  const int threads = omp_get_max_threads();
  std::vector<glm::vec4> bounds(
      threads,
      glm::vec4(std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                -std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()));
  std::vector<Pose> poses(threads);
  std::vector<PosedGeometry> geometry(threads);
  ParallelJobs(int(jobs.size()), [&](int j, int thread) {
    PoseModel(model, clips[jobs[j].clip], times[jobs[j].clip][jobs[j].frame], &poses[thread]);
    PoseGeometry(model, poses[thread], &geometry[thread], true);
    const PosedGeometry& g = geometry[thread];
    glm::vec4& b = bounds[thread];
    for (const auto& tri : g.triangles) {
      for (std::uint32_t v : tri.v) {
        const float x = glm::dot(g.positions[v], camera.right);
        const float y = glm::dot(g.positions[v], camera.up);
        b = glm::vec4(std::min(b.x, x), std::min(b.y, y), std::max(b.z, x), std::max(b.w, y));
      }
    }
  });
  glm::vec4 all = bounds[0];
  for (const glm::vec4& b : bounds) {
    all = glm::vec4(std::min(all.x, b.x), std::min(all.y, b.y), std::max(all.z, b.z),
                    std::max(all.w, b.w));
  }
  const float extent_x = all.z - all.x, extent_y = all.w - all.y;
  if (!(std::isfinite(extent_x) && std::isfinite(extent_y)) || std::max(extent_x, extent_y) <= 0) {
    throw Error(model.source + ": the model draws no triangles in its scene");
  }
  const float usable = 1.0f - 2.0f * options.margin;
  float ppu = std::numeric_limits<float>::infinity();
  if (extent_x > 0) ppu = std::min(ppu, usable * options.width / extent_x);
  if (extent_y > 0) ppu = std::min(ppu, usable * options.height / extent_y);
  camera.pixels_per_unit = ppu;
  camera.center = camera.right * (0.5f * (all.x + all.z)) + camera.up * (0.5f * (all.y + all.w));
  return camera;
}

namespace {

// Plans the clips of RenderModel (names, times; frames left empty) and renders every frame in
// parallel, handing each to deliver(clip, frame, image) on the rendering thread.
template <typename Deliver>
std::vector<RenderedClip> RenderClips(const Model& model, const RenderOptions& options,
                                      ProgressSink* progress, bool keep_frames, Deliver deliver) {
  options.Validate();
  const std::vector<int> animations = SelectAnimations(model, options);
  std::vector<RenderedClip> clips;
  std::set<std::string> names;
  std::vector<Job> jobs;
  const std::vector<int> sources = animations.empty() ? std::vector<int>{-1} : animations;
  for (int a : sources) {
    RenderedClip clip;
    clip.animation = a;
    clip.name = a < 0 ? "rest" : ClipName(model.animations[a].name, a);
    // Unique names: "Idle", "Idle-2", ... (two animations may share a short name).
    const std::string base = clip.name;
    for (int k = 2; names.count(clip.name); ++k) clip.name = base + "-" + std::to_string(k);
    names.insert(clip.name);
    clip.times = ClipTimes(model, a, options.fps);
    if (keep_frames) clip.frames.resize(clip.times.size());
    for (std::size_t f = 0; f < clip.times.size(); ++f) jobs.push_back({int(clips.size()), int(f)});
    clips.push_back(std::move(clip));
  }
  StageTimer framing(progress, "frame camera", 0);
  const Camera camera = FrameModel(model, animations, options);
  framing.Finish();
  deliver(clips, -1, -1, RgbaImage());  // the plan is ready

  StageTimer stage(progress, "render frames", std::int64_t(jobs.size()));
  const int threads = omp_get_max_threads();
  std::vector<Pose> poses(threads);
  std::vector<PosedGeometry> geometry(threads);
  std::vector<RenderScratch> scratch(threads);
  ParallelJobs(int(jobs.size()), [&](int j, int thread) {
    const RenderedClip& clip = clips[jobs[j].clip];
    PoseModel(model, clip.animation, clip.times[jobs[j].frame], &poses[thread]);
    PoseGeometry(model, poses[thread], &geometry[thread]);
    RgbaImage image = RenderFrame(model, geometry[thread], camera, options, &scratch[thread]);
    if (keep_frames) {
      clips[jobs[j].clip].frames[jobs[j].frame] = std::move(image);
    } else {
      deliver(clips, jobs[j].clip, jobs[j].frame, std::move(image));
    }
    stage.Add();
  });
  stage.Finish();
  return clips;
}

}  // namespace

std::vector<RenderedClip> RenderModel(const Model& model, const RenderOptions& options,
                                      ProgressSink* progress) {
  return RenderClips(model, options, progress, true,
                     [](const std::vector<RenderedClip>&, int, int, RgbaImage) {});
}

std::vector<ClipFolder> RenderModelToFolder(const std::string& model_path,
                                            const std::string& frames_dir,
                                            const RenderOptions& options, ProgressSink* progress) {
  options.Validate();
  StageTimer loading(progress, "load model", 0);
  const Model model = LoadModel(model_path);
  loading.Finish();
  std::vector<ClipFolder> folders;
  // Frames are written as they are rendered, so memory stays at one frame per thread.
  RenderClips(model, options, progress, false,
              [&](const std::vector<RenderedClip>& clips, int clip, int frame, RgbaImage image) {
                if (clip < 0) {
                  for (std::size_t c = 0; c < clips.size(); ++c) {
                    folders.push_back(PrepareClipFolder(frames_dir, clips[c], int(c)));
                  }
                  return;
                }
                WriteImage((fs::path(folders[clip].folder) /
                            (clips[clip].name + "_" + std::to_string(frame + 1) + ".png"))
                               .string(),
                           image);
              });
  return folders;
}

bool GltfModelRenderer::IsModel(const std::string& path) const {
  return IsModelFile(path);
}

std::vector<ClipSource> GltfModelRenderer::Render(const std::string& path, float fps,
                                                  ProgressSink* progress) const {
  RenderOptions options = options_;
  options.fps = fps;
  options.Validate();
  StageTimer loading(progress, "load model", 0);
  const Model model = LoadModel(path);
  loading.Finish();
  std::vector<RenderedClip> rendered = RenderModel(model, options, progress);
  std::vector<ClipSource> clips;
  for (RenderedClip& clip : rendered) {
    ClipSource source;
    source.name = clip.name;
    source.origin = path;
    source.images = std::move(clip.frames);
    source.images_have_alpha = options.transparent;
    clips.push_back(std::move(source));
  }
  return clips;
}

}  // namespace ctex::bake
