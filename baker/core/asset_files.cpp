// SPDX-License-Identifier: MIT
// An asset written for a path (asset_files.h).
#include "ctex/bake/asset_files.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include "ctex/bake/error.h"
#include "ctex/bake/file_util.h"

namespace ctex::bake {
namespace fs = std::filesystem;

std::string PathRelativeTo(const std::string& path, const std::string& folder) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(fs::path(path), ec);
  if (ec) return fs::path(path).generic_string();
  const fs::path base = fs::absolute(fs::path(folder.empty() ? "." : folder), ec);
  if (ec) return absolute.generic_string();
  // relative() resolves symbolic links in both, so "../" climbs the real tree as the OS will.
  fs::path relative = fs::relative(absolute, base, ec);
  if (ec || relative.empty()) {
    relative = absolute.lexically_normal().lexically_relative(base.lexically_normal());
  }
  return relative.empty() ? absolute.lexically_normal().generic_string()
                          : relative.generic_string();
}

void StorePathsRelativeTo(AssetContents& contents, const std::string& asset_path) {
  const std::string folder = fs::path(asset_path).parent_path().string();
  auto exists = [](const std::string& path, bool file_only) {
    std::error_code ec;
    return !path.empty() &&
           (file_only ? fs::is_regular_file(path, ec) : fs::exists(fs::path(path), ec));
  };
  for (FrameInfo& frame : contents.frames) {
    if (frame.source_file.empty()) {
      // Rendered in memory: the model file the clip came from, the frame's place in the clip.
      if (frame.clip >= 0 && frame.clip < int(contents.clips.size()) &&
          exists(contents.clips[std::size_t(frame.clip)].origin, true)) {
        frame.source_file = PathRelativeTo(contents.clips[std::size_t(frame.clip)].origin, folder);
        frame.subimage = frame.index_in_clip;
      }
    } else if (exists(frame.source_file, false)) {
      frame.source_file = PathRelativeTo(frame.source_file, folder);
    }
  }
  for (ClipInfo& clip : contents.clips) {
    if (exists(clip.origin, false)) clip.origin = PathRelativeTo(clip.origin, folder);
  }
}

namespace {

void WriteBytes(const std::string& path, const std::string& temporary, const std::string& bytes) {
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot open for writing");
  out.write(bytes.data(), std::streamsize(bytes.size()));
  out.close();
  if (!out) throw Error(path + ": write failed (disk full?)");
}

}  // namespace

WrittenAssetFiles WriteAssetFiles(const std::string& asset_path, AssetContents contents) {
  const fs::path target(asset_path);
  const fs::path folder = target.parent_path();
  // The pages an earlier asset here names, to remove those the new one no longer does.
  std::set<std::string> earlier_pages;
  std::error_code ec;
  if (fs::is_regular_file(target, ec)) {
    try {
      const AssetContents earlier = ReadAsset(asset_path);
      if (earlier.atlas && !earlier.atlas->embedded) {
        for (const AtlasPageData& page : earlier.atlas->pages) earlier_pages.insert(page.name);
      }
    } catch (const Error&) {
      // An older format or a damaged file: it names no pages we can trust.
    }
  }
  WrittenAssetFiles written;
  // The asset first in the list, so its temporary is renamed last (after every page).
  struct File {
    std::string path;
    const std::string* bytes;
  };
  std::vector<File> files;
  std::set<std::string> new_pages;
  std::string asset_bytes;
  if (contents.atlas) {
    const std::string stem = target.stem().string();
    for (std::size_t p = 0; p < contents.atlas->pages.size(); ++p) {
      contents.atlas->pages[p].name = stem + "." + std::to_string(p) + ".png";
    }
  }
  asset_bytes = BuildAssetBytes(contents);
  files.push_back({asset_path, &asset_bytes});
  if (contents.atlas && !contents.atlas->embedded) {
    for (const AtlasPageData& page : contents.atlas->pages) {
      if (page.png.empty())
        throw Error(asset_path + ": atlas page " + page.name + " has no pixels");
      const std::string path = (folder / page.name).string();
      files.push_back({path, &page.png});
      new_pages.insert(page.name);
      written.pages.push_back(path);
    }
  }
  // Nested: every temporary is complete before the innermost rename, and a failed write removes
  // all of them (WriteFileAtomically's cleanup at each level) with nothing renamed.
  std::function<void(std::size_t)> stage = [&](std::size_t k) {
    if (k == files.size()) return;
    WriteFileAtomically(files[k].path, [&](const std::string& temporary) {
      WriteBytes(files[k].path, temporary, *files[k].bytes);
      stage(k + 1);
    });
  };
  stage(0);
  for (const std::string& name : earlier_pages) {
    if (new_pages.count(name)) continue;
    const fs::path stale = folder / name;
    if (fs::remove(stale, ec)) written.removed.push_back(stale.string());
  }
  return written;
}

}  // namespace ctex::bake
