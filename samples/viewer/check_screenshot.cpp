// SPDX-License-Identifier: MIT
// ctex-viewer-check: checks a ctex-viewer screenshot against the layout file it wrote: the sprite
// is drawn where the player put it, the scatter shows every clip's colour and the planned path,
// and the filmstrip's bands show their transitions' quality colours.
//
//   ctex-viewer-check screenshot.png layout.txt      exit 0 when all hold, 1 otherwise
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ctex/bake/tools/plot.h"

namespace {

struct Box {
  float x = 0, y = 0, w = 0, h = 0;
};

int failures = 0;

void Check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  failures += !ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: ctex-viewer-check screenshot.png layout.txt\n");
    return 2;
  }
  auto in = OIIO::ImageInput::open(argv[1]);
  if (!in) {
    std::fprintf(stderr, "ctex-viewer-check: cannot read %s\n", argv[1]);
    return 1;
  }
  const int width = in->spec().width, height = in->spec().height, channels = in->spec().nchannels;
  std::vector<std::uint8_t> pixels(std::size_t(width) * height * channels);
  in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, pixels.data());
  auto px = [&](int x, int y) { return &pixels[(std::size_t(y) * width + x) * channels]; };
  auto dist = [](const std::uint8_t* p, int r, int g, int b) {
    return std::abs(p[0] - r) + std::abs(p[1] - g) + std::abs(p[2] - b);
  };

  std::ifstream layout(argv[2]);
  if (!layout) {
    std::fprintf(stderr, "ctex-viewer-check: cannot read %s\n", argv[2]);
    return 1;
  }
  Box stage, scatter, filmstrip, sprite;
  float cx = 0, cy = 0, crossfade = 0;
  int bg[3] = {0, 0, 0}, clips = 0, plan_drawn = 0, frame = -1;
  struct Cell {
    Box band;
    int colour[3];
  };
  std::vector<Cell> cells;
  for (std::string line; std::getline(layout, line);) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    Box* box = key == "stage"       ? &stage
               : key == "scatter"   ? &scatter
               : key == "filmstrip" ? &filmstrip
               : key == "sprite"    ? &sprite
                                    : nullptr;
    if (box) s >> box->x >> box->y >> box->w >> box->h;
    if (key == "frame") s >> frame;
    if (key == "sprite_centroid") s >> cx >> cy;
    if (key == "crossfade") s >> crossfade;
    if (key == "stage_background") s >> bg[0] >> bg[1] >> bg[2];
    if (key == "clips") s >> clips;
    if (key == "plan_drawn") s >> plan_drawn;
    if (key == "cell") {
      Cell c;
      s >> c.band.x >> c.band.y >> c.band.w >> c.band.h >> c.colour[0] >> c.colour[1] >>
          c.colour[2];
      cells.push_back(c);
    }
  }
  Check(frame >= 0, "a frame is on screen (" + std::to_string(frame) + ")");

  // The sprite: pixels on the stage unlike its background, centred where the player says.
  double sx = 0, sy = 0, n = 0, outside = 0;
  for (int y = int(stage.y) + 1; y < int(stage.y + stage.h) - 1 && y < height; ++y) {
    for (int x = int(stage.x) + 1; x < int(stage.x + stage.w) - 1 && x < width; ++x) {
      if (dist(px(x, y), bg[0], bg[1], bg[2]) < 60) continue;
      sx += x + 0.5, sy += y + 0.5, n += 1;
      outside += x < sprite.x - 3 || x > sprite.x + sprite.w + 3 || y < sprite.y - 3 ||
                 y > sprite.y + sprite.h + 3;
    }
  }
  Check(n > 300, "the sprite covers " + std::to_string(int(n)) + " stage pixels");
  // The stage never pans or zooms (viewer.cpp): the whole sprite must be on it, as the player
  // placed it, and every pixel that differs from the background lies in that box.
  {
    char text[200];
    std::snprintf(text, sizeof text,
                  "the sprite's box %.0f,%.0f %.0fx%.0f lies inside the stage %.0f,%.0f %.0fx%.0f",
                  sprite.x, sprite.y, sprite.w, sprite.h, stage.x, stage.y, stage.w, stage.h);
    Check(sprite.w > 4 && sprite.h > 4 && sprite.x >= stage.x && sprite.y >= stage.y &&
              sprite.x + sprite.w <= stage.x + stage.w && sprite.y + sprite.h <= stage.y + stage.h,
          text);
  }
  if (crossfade == 0.0f) {
    Check(outside <= 0.01 * n, std::to_string(int(outside)) + " sprite pixels outside its box");
  }
  if (n > 0 && crossfade == 0.0f) {
    char text[160];
    std::snprintf(text, sizeof text, "sprite centroid at %.1f,%.1f; the player put it at %.1f,%.1f",
                  sx / n, sy / n, cx, cy);
    Check(std::hypot(sx / n - cx, sy / n - cy) < 4.0, text);
  }

  // The scatter: each clip's colour, and the path in black.
  for (int c = 0; c < clips; ++c) {
    const ctex::bake::plot::Colour colour = ctex::bake::plot::CategoryColour(c);
    int count = 0;
    for (int y = int(scatter.y); y < int(scatter.y + scatter.h) && y < height; ++y) {
      for (int x = int(scatter.x); x < int(scatter.x + scatter.w) && x < width; ++x) {
        count += dist(px(x, y), colour.r, colour.g, colour.b) < 30;
      }
    }
    Check(count > 40,
          "scatter shows clip " + std::to_string(c) + " (" + std::to_string(count) + " pixels)");
  }
  int black = 0;
  for (int y = int(scatter.y); y < int(scatter.y + scatter.h) && y < height; ++y) {
    for (int x = int(scatter.x); x < int(scatter.x + scatter.w) && x < width; ++x) {
      black += dist(px(x, y), 0, 0, 0) < 40;
    }
  }
  if (plan_drawn)
    Check(black > 50, "planned path drawn over the scatter (" + std::to_string(black) + " pixels)");

  // The filmstrip: every visible cell's band in its quality colour.
  Check(cells.size() >= 3, std::to_string(cells.size()) + " filmstrip cells drawn");
  int good_bands = 0;
  for (const Cell& c : cells) {
    const int x = int(c.band.x + c.band.w - 6), y = int(c.band.y + c.band.h / 2);
    good_bands +=
        x < width && y < height && dist(px(x, y), c.colour[0], c.colour[1], c.colour[2]) < 20;
  }
  Check(good_bands == int(cells.size()), std::to_string(good_bands) + " of " +
                                             std::to_string(cells.size()) +
                                             " bands in their quality colour");
  return failures ? 1 : 0;
}
