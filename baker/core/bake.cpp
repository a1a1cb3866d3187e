// SPDX-License-Identifier: MIT
// The whole bake: inputs -> frames -> distances -> graph -> embedding -> path tables -> asset.
#include "ctex/bake/bake.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ctex/bake/error.h"
#include "ctex/bake/npy.h"

namespace ctex::bake {

namespace {

std::vector<int> ClipOfFrame(const FrameSet& frames) {
  std::vector<int> clip_of(frames.FrameCount());
  for (int i = 0; i < frames.FrameCount(); ++i) clip_of[i] = frames.frames[i].clip;
  return clip_of;
}

// Splits one CSV line (fields may be quoted with "").
std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

// Frame names for atlas errors: "clip:index (file)".
std::vector<std::string> FrameNames(const FrameSet& frames) {
  std::vector<std::string> names;
  for (const FrameInfo& f : frames.frames) {
    names.push_back("frame " + FrameName(frames.clips, f) +
                    (f.source_file.empty() ? "" : " (" + f.source_file + ")"));
  }
  return names;
}

// A set whose frames are all one drawing has nothing to embed or to travel between (and its
// geodesics would be all zero, which the eigensolver cannot decompose).
void RequireDifferentDrawings(const FrameSet& frames) {
  const int n = frames.FrameCount();
  int copies = 0;
  for (const DuplicatePair& d : frames.duplicates) copies += d.exact ? 1 : 0;
  if (n - copies >= 2) return;
  throw Error("inputs: all " + std::to_string(n) +
              " frames are one drawing (exact duplicates); a bake needs at least 3 frames and "
              "at least 2 different drawings");
}

// Small sets: the neighbourhood sizes asked for (defaults meant for dozens of frames and more)
// are capped to what the set allows, with a note, instead of failing.
BakeOptions FitToFrameCount(const BakeOptions& options, int frame_count, ProgressSink* progress) {
  BakeOptions fitted = options;
  const int most = frame_count - 1;
  if (fitted.graph.k > most) {
    fitted.graph.k = most;
    if (progress) {
      progress->Note("graph: k " + std::to_string(options.graph.k) + " capped to " +
                     std::to_string(most) + ", the most a set of " + std::to_string(frame_count) +
                     " frames allows");
    }
  }
  if (fitted.graph.temporal > most) {
    fitted.graph.temporal = most;
    if (progress) {
      progress->Note("graph: temporal " + std::to_string(options.graph.temporal) + " capped to " +
                     std::to_string(most) + " for " + std::to_string(frame_count) + " frames");
    }
  }
  return fitted;
}

// Loop flags: detected from the distances (DetectLoops), then the overrides by name; a note
// lists the clips that loop.
std::vector<ClipInfo> ClipsWithLoops(const std::vector<ClipInfo>& given,
                                     const Eigen::MatrixXf& distances, const BakeOptions& options,
                                     ProgressSink* progress) {
  std::vector<ClipInfo> clips = given;
  const std::vector<bool> detected = DetectLoops(distances, clips);
  for (std::size_t c = 0; c < clips.size(); ++c) clips[c].loops = detected[c];
  for (const auto& [name, loops] : options.loop_overrides) {
    // A named copy: Clang 14 cannot capture a structured binding in a lambda.
    const std::string& wanted = name;
    auto it = std::find_if(clips.begin(), clips.end(),
                           [&](const ClipInfo& clip) { return clip.name == wanted; });
    if (it == clips.end()) {
      std::string names;
      for (const ClipInfo& clip : clips) names += (names.empty() ? "" : ", ") + clip.name;
      throw UnknownClipError("loops: no clip named '" + name + "' (clips: " + names + ")", name,
                             loops);
    }
    it->loops = loops;
  }
  if (progress) {
    std::string detected_names, given_names;
    for (std::size_t c = 0; c < clips.size(); ++c) {
      if (!clips[c].loops) continue;
      std::string& list = clips[c].loops == detected[c] ? detected_names : given_names;
      list += (list.empty() ? "" : ", ") + clips[c].name;
    }
    std::string note = "loops: " + (detected_names.empty() ? std::string("no clip detected")
                                                           : "detected " + detected_names);
    if (!given_names.empty()) note += "; given " + given_names;
    note += " (last frame within " + std::to_string(kLoopFactor).substr(0, 4) +
            "x the clip's median drawn step of its first; --loop/--no-loop override)";
    progress->Note(note);
  }
  return clips;
}

// The path tables again, once the made steps are known: a made step a -> b shows its made
// frames instead of the cut, so the planner's continuity error for it is its worst made step
// (the largest of its stored costs), and the time its frames take is one step cost each
// (docs/PATHS.md's w(a -> b)). Everything else is as BakeFromDistances planned it, from the
// graph, embedding and weights it stored: paths take a made step when it is cheaper than the
// ways around. The asset's continuity errors stay the cuts' (what a made step costs shown
// without its frames).
void PlanWithMadeSteps(const Eigen::MatrixXf& distances, const PathOptions& paths,
                       AssetContents* contents, ProgressSink* progress) {
  AssetContents& a = *contents;
  if (a.made_steps.empty() || !(a.continuity_weight > 0.0f)) return;
  const int n = int(a.frames.size());
  NeighbourGraph graph;
  graph.offsets = a.offsets;
  graph.neighbours = a.neighbours;
  graph.is_temporal = a.temporal;
  graph.frame_distance = a.transition_cost;
  graph.graph_weight = a.transition_cost;
  graph.k_used = a.k_used;
  Embedding embedding;
  embedding.coordinates.resize(n, a.stored_dims);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < a.stored_dims; ++d) {
      embedding.coordinates(i, d) = a.coordinates[std::size_t(i) * a.stored_dims + d];
    }
  }
  std::vector<float> continuity = a.continuity;
  std::vector<int> made_frames(a.neighbours.size(), 0);
  for (const MadeStepData& step : a.made_steps) {
    // Made steps are taken from the graph's edges (CostlyPathSteps, PoseSteps).
    const std::size_t e = std::size_t(FindEdge(a, step.from, step.to));
    float worst = step.exit_cost;
    for (const MadeFrameData& m : step.frames) worst = std::max(worst, m.cost);
    continuity[e] = std::min(continuity[e], worst);
    made_frames[e] = int(step.frames.size());
  }
  ContinuityWeights weights =
      ContinuityPathWeights(graph, a.embedding_weight, continuity, embedding, a.dimension,
                            distances, a.clips, a.continuity_weight);
  for (std::size_t e = 0; e < weights.weights.size(); ++e) {
    weights.weights[e] += weights.step_cost * float(made_frames[e]);
  }
  StageTimer stage(progress, "paths with inbetweens", 0);
  PathTables tables =
      ComputePathTables(graph, weights.weights, progress, paths, TargetOrderWeights(graph));
  a.path_cost = std::move(weights.weights);
  a.first_moves = std::move(tables.moves);
  a.max_path_frames = tables.max_path_frames;
}

}  // namespace

void CheckDistancesMatch(const std::string& path, const Eigen::MatrixXf& distances,
                         const FrameSet& frames) {
  const int n = frames.FrameCount();
  if (distances.rows() != n || distances.cols() != n) {
    throw Error(path + ": matrix is " + std::to_string(distances.rows()) + "x" +
                std::to_string(distances.cols()) + " but the inputs have " + std::to_string(n) +
                " frames");
  }
  if (!distances.allFinite()) throw Error(path + ": matrix has non-finite entries");
  std::string stem = path;
  if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".npy") == 0)
    stem.resize(stem.size() - 4);
  const std::string list = stem + ".frames.csv";
  std::ifstream in(list);
  if (!in) return;  // no frame list beside it: only the size can be checked
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = CsvFields(line);
  int file_column = -1, subimage_column = -1;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == "source_file") file_column = int(c);
    if (header[c] == "subimage") subimage_column = int(c);
  }
  if (file_column < 0) throw Error(list + ": no source_file column");
  for (int i = 0; i < n; ++i) {
    if (!std::getline(in, line)) {
      throw Error(list + ": lists fewer frames than the " + std::to_string(n) + " inputs");
    }
    const std::vector<std::string> fields = CsvFields(line);
    const std::string file = int(fields.size()) > file_column ? fields[file_column] : "";
    const bool same_file = std::filesystem::path(file).filename() ==
                           std::filesystem::path(frames.frames[i].source_file).filename();
    const bool same_subimage =
        subimage_column < 0 ||
        (int(fields.size()) > subimage_column &&
         fields[subimage_column] == std::to_string(frames.frames[i].subimage));
    if (!same_file || !same_subimage) {
      throw Error(path + ": computed for other frames: row " + std::to_string(i) + " of " + list +
                  " is " + file + ", the inputs give " + frames.frames[i].source_file);
    }
  }
}

void BakeOptions::Validate(int frame_count) const {
  load.Validate();
  distance.canny.Validate();
  graph.Validate(frame_count);
  embedding.Validate(frame_count);
  for (const auto* value : {&good, &abrupt}) {
    if (*value && (!std::isfinite(**value) || **value < 0)) {
      throw Error(std::string(value == &good ? "good" : "abrupt") +
                  " threshold: must be finite and >= 0, got " + std::to_string(**value));
    }
  }
  if (good && abrupt && *good > *abrupt) {
    throw Error("thresholds: good " + std::to_string(*good) + " exceeds abrupt " +
                std::to_string(*abrupt));
  }
  paths.Validate();
  if (atlas.enabled) atlas.Validate();
  inbetweens.Validate();
  if (inbetweens.most > 0 && !atlas.enabled) {
    throw Error(
        "inbetweens: made frames are drawn from the atlas (they have no source file); "
        "bake with the atlas or with --inbetweens 0");
  }
}

BakeResult Bake(const BakeInputs& inputs, const BakeOptions& options, ProgressSink* progress) {
  options.load.Validate();
  options.distance.canny.Validate();
  if (options.atlas.enabled) options.atlas.Validate();
  if (inputs.paths.empty() && inputs.clips.empty()) {
    throw Error("inputs: no input folders, files or clips given");
  }
  // Fail fast on a bad matrix file, before the frames are loaded.
  Eigen::MatrixXf distances;
  if (!inputs.distances_file.empty()) distances = ReadNpy(inputs.distances_file);
  // Authored events: the options', then each input folder's sidecar (read now, so a bad file
  // fails before the frames load; resolved once the clips are known).
  std::vector<FrameEventSpec> events = options.events;
  for (const std::string& path : inputs.paths) {
    std::error_code ec;
    const std::filesystem::path sidecar = std::filesystem::path(path) / kEventsFileName;
    if (std::filesystem::is_directory(path, ec) && std::filesystem::exists(sidecar, ec)) {
      for (FrameEventSpec& e : ReadEventsFile(sidecar.string())) events.push_back(std::move(e));
    }
  }

  std::vector<ClipSource> clips;
  std::vector<std::string> left_out;
  for (const std::string& path : inputs.paths) {
    std::vector<ClipSource> found =
        inputs.models && inputs.models->IsModel(path)
            ? inputs.models->Render(path, options.load.fps, progress)
            : DiscoverInputClips(path, inputs.discovery, progress, &left_out);
    for (ClipSource& clip : found) clips.push_back(std::move(clip));
  }
  clips.insert(clips.end(), inputs.clips.begin(), inputs.clips.end());
  MakeClipNamesUnique(clips);

  LoadOptions load = options.load;
  load.keep_trimmed = options.atlas.enabled;  // the atlas packs the frames' source pixels
  FrameSet frames = LoadFrameSet(clips, load, progress);
  clips.clear();  // decoded model frames are large; the frame set holds what is needed
  std::optional<AtlasContents> atlas;
  // With inbetweens the atlas is packed after the paths, which say which steps get them.
  const bool inbetweens = options.inbetweens.most > 0;
  if (options.atlas.enabled && !inbetweens) {
    StageTimer stage(progress, "atlas", 0);
    atlas = PackAtlas(frames.trimmed, FrameNames(frames), options.atlas);
    frames.trimmed = {};
  }
  RequireDifferentDrawings(frames);
  BakeResult result;
  result.report.frames = DescribeFrameSet(frames, int(left_out.size()));
  const BakeOptions fitted = FitToFrameCount(options, frames.FrameCount(), progress);
  fitted.Validate(frames.FrameCount());
  if (!inputs.distances_file.empty()) {
    CheckDistancesMatch(inputs.distances_file, distances, frames);
  } else {
    distances = ComputeDistances(frames, fitted.distance, progress);
  }
  result.contents = BakeFromDistances(frames, distances, fitted, progress, &result.report);
  if (inbetweens) {
    std::vector<TrimmedFrame> made;
    result.report.inbetweens = AddMadeSteps(frames, load, fitted.distance, fitted.inbetweens,
                                            &result.contents, &made, progress);
    PlanWithMadeSteps(distances, fitted.paths, &result.contents, progress);
    std::vector<std::string> names = FrameNames(frames);
    for (const MadeStepData& step : result.contents.made_steps) {
      for (std::size_t k = 0; k < step.frames.size(); ++k) {
        names.push_back("inbetween " + std::to_string(k + 1) + " of " +
                        names[std::size_t(step.from)] + " -> " + names[std::size_t(step.to)]);
      }
    }
    std::vector<TrimmedFrame> all = std::move(frames.trimmed);
    for (TrimmedFrame& t : made) all.push_back(std::move(t));
    StageTimer stage(progress, "atlas", 0);
    atlas = PackAtlas(all, names, options.atlas);
  }
  AddFrameEvents(events, &result.contents);
  result.contents.atlas = std::move(atlas);
  StageTimer stage(progress, "asset bytes", 0);
  result.bytes = BuildAssetBytes(result.contents);
  return result;
}

AssetContents BakeFromDistances(const FrameSet& frames, const Eigen::MatrixXf& distances,
                                const BakeOptions& options, ProgressSink* progress,
                                BakeReport* report) {
  const int n = frames.FrameCount();
  options.Validate(n);
  if (distances.rows() != n || distances.cols() != n) {
    throw Error("distances: " + std::to_string(distances.rows()) + "x" +
                std::to_string(distances.cols()) + " matrix for " + std::to_string(n) + " frames");
  }
  const std::vector<int> clip_of = ClipOfFrame(frames);
  const std::vector<ClipInfo> clips = ClipsWithLoops(frames.clips, distances, options, progress);

  NeighbourGraph graph;
  {
    StageTimer stage(progress, "neighbourhood graph", 0);
    graph = BuildNeighbourGraph(distances, clip_of, options.graph);
  }
  if (progress && graph.components_before > 1) {
    std::string what;
    if (graph.k_used > options.graph.k) what = "grew k to " + std::to_string(graph.k_used);
    if (graph.bridges_added > 0) {
      what += (what.empty() ? "added " : ", then added ") + std::to_string(graph.bridges_added) +
              " bridging edges";
    }
    progress->Note("graph: " + std::to_string(graph.components_before) +
                   " components with k = " + std::to_string(options.graph.k) + " (connect " +
                   ConnectModeName(options.graph.connect) + "); " + what + " for one component");
  }
  Embedding embedding;
  {
    Eigen::MatrixXf geodesic;
    {
      StageTimer stage(progress, "geodesics", 0);
      geodesic = GeodesicDistances(graph);
    }
    StageTimer stage(progress, "mds + residual variance", 0);
    embedding = EmbedGeodesics(geodesic, options.embedding);
  }
  std::vector<float> isomap_curve;
  if (options.isomap_curve) {
    StageTimer stage(progress, "plain isomap curve", 0);
    GraphOptions plain = options.graph;
    plain.temporal = 0;
    plain.connect = ConnectMode::kGrow;
    const NeighbourGraph plain_graph = BuildNeighbourGraph(distances, clip_of, plain);
    if (report) report->isomap_k_used = plain_graph.k_used;
    if (progress && plain_graph.k_used > options.graph.k) {
      progress->Note("plain Isomap (no temporal edges) needed k = " +
                     std::to_string(plain_graph.k_used) + " for one component");
    }
    EmbeddingOptions plain_embedding = options.embedding;
    plain_embedding.dims = 0;
    isomap_curve =
        EmbedGeodesics(GeodesicDistances(plain_graph), plain_embedding).residual_variance;
  }
  const int dims = embedding.dimension;
  // Continuity-aware paths (docs/PATHS.md) travel a graph with Video Textures' jumps added; the
  // embedding above was made without them. At weight 0 the graph and weights are the paper's.
  const float continuity_weight = options.paths.continuity;
  if (continuity_weight > 0.0f && options.paths.continuity_edges > 0) {
    int added = 0;
    graph = AddContinuityEdges(graph, distances, NextFrames(clips),
                               std::min(options.paths.continuity_edges, n - 1), &added);
    if (progress && added > 0) {
      progress->Note("graph: " + std::to_string(added) +
                     " continuity edges added (frame to the nearest frames of its next)");
    }
  }
  const std::vector<float> weights = EmbeddingEdgeWeights(graph, embedding, dims);
  std::vector<float> continuity = ContinuityErrors(graph, distances, clips);
  ContinuityWeights path_weights = ContinuityPathWeights(graph, weights, continuity, embedding,
                                                         dims, distances, clips, continuity_weight);
  // Directed tables order their targets by likeness (TargetOrderWeights); the paper's keep the
  // embedding's order.
  PathTables tables = ComputePathTables(
      graph, path_weights.weights, progress, options.paths,
      continuity_weight > 0.0f ? TargetOrderWeights(graph) : std::vector<float>{});

  std::vector<std::pair<int, int>> ranges;
  for (const ClipInfo& clip : clips) ranges.push_back({clip.first_frame, clip.frame_count});
  DerivedThresholds thresholds = DeriveThresholds(distances, ranges);
  if (options.good || options.abrupt) {
    if (options.good) thresholds.good = *options.good;
    if (options.abrupt) thresholds.abrupt = *options.abrupt;
    if (thresholds.good > thresholds.abrupt) {
      throw Error("thresholds: good " + std::to_string(thresholds.good) + " exceeds abrupt " +
                  std::to_string(thresholds.abrupt) + "; give both");
    }
    thresholds.rule = std::string("given") + (options.good && options.abrupt ? "" : " in part; ") +
                      (options.good && options.abrupt ? "" : thresholds.rule);
  }

  AssetContents a;
  a.metric = options.distance.metric;
  a.graph_options = options.graph;
  a.k_used = graph.k_used;
  a.components_before = graph.components_before;
  a.bridges_added = graph.bridges_added;
  a.dims_requested = options.embedding.dims;
  a.load_options = options.load;
  a.canny_sigma = options.distance.canny.sigma;
  a.silhouette_edges = options.distance.silhouette_edges;
  a.path_slack = options.paths.slack;
  a.working_width = frames.working_width;
  a.working_height = frames.working_height;
  a.working_scale = frames.working_scale;
  a.anchor = frames.anchor;
  a.pivot = frames.pivot;
  a.clip_scale_auto = frames.clip_scale_auto;
  a.clips = clips;
  a.continuity_weight = continuity_weight;
  a.frames = frames.frames;
  a.dimension = dims;
  a.stored_dims = int(embedding.coordinates.cols());
  a.coordinates.resize(std::size_t(n) * a.stored_dims);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < a.stored_dims; ++d) {
      a.coordinates[std::size_t(i) * a.stored_dims + d] = embedding.coordinates(i, d);
    }
  }
  a.residual_variance = embedding.residual_variance;
  a.residual_variance_isomap = isomap_curve;
  a.eigenvalues = embedding.eigenvalues;
  a.offsets = graph.offsets;
  a.neighbours = graph.neighbours;
  a.embedding_weight = weights;
  a.transition_cost.resize(graph.neighbours.size());
  for (int u = 0; u < n; ++u) {
    for (std::uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
      a.transition_cost[e] = distances(u, graph.neighbours[e]);
    }
  }
  a.temporal = graph.is_temporal;
  a.continuity = std::move(continuity);
  a.path_cost = std::move(path_weights.weights);
  a.first_moves = std::move(tables.moves);
  a.max_path_frames = tables.max_path_frames;
  a.good_threshold = thresholds.good;
  a.abrupt_threshold = thresholds.abrupt;
  a.threshold_rule = thresholds.rule;
  return a;
}

}  // namespace ctex::bake
