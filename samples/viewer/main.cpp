// SPDX-License-Identifier: MIT
// ctex-viewer: watch a .ctex sprite play through the runtime's Player, see the embedding, the
// planned path and its transition costs, and steer it by clicking frames.
//
//   ctex-viewer sprite.ctex [--frames-root DIR] [--goto A,B,...] [--goto-every T] [--size WxH]
//               [--ticks N --screenshot out.png [--layout out.txt]]
//
// A frame is an index or clip:index. With --ticks the viewer advances N fixed ticks of 1/60 s,
// saves the window to --screenshot (and where it drew things to --layout), and exits 0.
// Exit 1 when the asset, a frame or the window cannot be opened, 2 for bad arguments.
#include <GL/gl.h>
#include <SDL2/SDL.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <imgui_impl_sdl.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ctex/asset.h"
#include "ctex/bake/error.h"
#include "ctex/bake/events.h"
#include "ctex/bake/image.h"
#include "viewer.h"

namespace {

int Usage(const char* message) {
  if (message) std::fprintf(stderr, "ctex-viewer: %s\n", message);
  std::fprintf(
      stderr,
      "usage: ctex-viewer sprite.ctex [--frames-root DIR] [--goto A,B,...] [--goto-every T]\n"
      "                   [--size WxH] [--ticks N --screenshot out.png [--layout out.txt]]\n"
      "  --goto A,B,...   play A, then queue the others (with --goto-every T: GoTo each\n"
      "                   in turn every T ticks, retargeting whatever is playing)\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string asset_path, frames_root, goto_list, screenshot, layout_path;
  int ticks = -1, width = 1280, height = 800, goto_every = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        Usage((arg + " needs a value").c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--frames-root") {
      frames_root = value();
    } else if (arg == "--goto") {
      goto_list = value();
    } else if (arg == "--goto-every") {
      goto_every = std::atoi(value().c_str());
      if (goto_every < 1) return Usage("--goto-every expects a tick count >= 1");
    } else if (arg == "--ticks") {
      ticks = std::atoi(value().c_str());
      if (ticks < 0) return Usage("--ticks expects a count >= 0");
    } else if (arg == "--screenshot") {
      screenshot = value();
    } else if (arg == "--layout") {
      layout_path = value();
    } else if (arg == "--size") {
      if (std::sscanf(value().c_str(), "%dx%d", &width, &height) != 2 || width < 640 ||
          height < 480 || width > 8192 || height > 8192) {
        return Usage("--size expects WxH, at least 640x480");
      }
    } else if (arg == "--help" || arg == "-h") {
      return Usage(nullptr), 0;
    } else if (!arg.empty() && arg[0] == '-') {
      return Usage(("unknown option " + arg).c_str());
    } else if (asset_path.empty()) {
      asset_path = arg;
    } else {
      return Usage("one asset only");
    }
  }
  if (asset_path.empty()) return Usage("no asset given");
  if (!screenshot.empty() && ticks < 0) return Usage("--screenshot needs --ticks N");

  // The asset and the keyframes first: their errors need no window.
  ctex::bake::AssetContents contents;
  ctex::AssetFile file;
  std::vector<int> keys;
  try {
    contents = ctex::bake::ReadAsset(asset_path);
    if (ctex::Status s = file.Open(asset_path.c_str()); !s.IsOk()) {
      throw std::runtime_error(asset_path + ": " + s.Message());
    }
    for (std::size_t start = 0; !goto_list.empty();) {
      const std::size_t comma = goto_list.find(',', start);
      const std::string key = goto_list.substr(start, comma - start);
      const int frame = file.Get().FindFrame(key);  // the runtime's parser, as a game's
      if (frame < 0) {
        throw std::invalid_argument("--goto: '" + key +
                                    "': " + ctex::bake::DescribeFrameName(file.Get(), key));
      }
      keys.push_back(frame);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  } catch (const std::invalid_argument& e) {
    return Usage(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ctex-viewer: %s\n", e.what());
    return 1;
  }

  if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_TIMER) != 0) {
    std::fprintf(stderr, "ctex-viewer: cannot start SDL video: %s\n", SDL_GetError());
    return 1;
  }
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_FLAGS, SDL_GL_CONTEXT_FORWARD_COMPATIBLE_FLAG);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  SDL_Window* window =
      SDL_CreateWindow("ctex-viewer", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, width, height,
                       SDL_WINDOW_OPENGL | SDL_WINDOW_SHOWN);
  SDL_GLContext gl = window ? SDL_GL_CreateContext(window) : nullptr;
  if (!gl) {
    std::fprintf(stderr, "ctex-viewer: cannot open an OpenGL 3.3 core window: %s\n",
                 SDL_GetError());
    SDL_Quit();
    return 1;
  }
  SDL_GL_SetSwapInterval(ticks >= 0 ? 0 : 1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the working directory
  ImGui::StyleColorsLight();
  ImGui_ImplSDL2_InitForOpenGL(window, gl);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int code = 0;
  try {
    // With --goto-every the later targets are GoTos issued during play, not a queue.
    const std::vector<int> start =
        goto_every > 0 && !keys.empty() ? std::vector<int>{keys[0]} : keys;
    ctex::viewer::Viewer viewer(asset_path, frames_root, start);
    std::size_t next_goto = 1;
    std::printf("ctex-viewer: %s, %zu frames, OpenGL %s (%s)\n", asset_path.c_str(),
                contents.frames.size(), reinterpret_cast<const char*>(glGetString(GL_VERSION)),
                reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
    std::fflush(stdout);
    Uint64 last = SDL_GetPerformanceCounter();
    for (int tick = 0;; ++tick) {
      bool quit = false;
      SDL_Event event;
      while (SDL_PollEvent(&event)) {
        ImGui_ImplSDL2_ProcessEvent(&event);
        if (event.type == SDL_QUIT) quit = true;
        if (event.type == SDL_KEYDOWN && event.key.keysym.sym == SDLK_ESCAPE) quit = true;
      }
      if (quit) break;
      const Uint64 now = SDL_GetPerformanceCounter();
      const float dt = ticks >= 0
                           ? 1.0f / 60.0f
                           : float(double(now - last) / double(SDL_GetPerformanceFrequency()));
      last = now;
      if (goto_every > 0 && tick > 0 && tick % goto_every == 0 && next_goto < keys.size()) {
        viewer.GoTo(keys[next_goto++]);
      }
      if (tick > 0) viewer.Tick(dt);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplSDL2_NewFrame();
      ImGui::NewFrame();
      int w = 0, h = 0;
      SDL_GL_GetDrawableSize(window, &w, &h);
      viewer.Draw(float(w), float(h));
      ImGui::Render();
      glViewport(0, 0, w, h);
      glClearColor(0.9f, 0.9f, 0.9f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (ticks >= 0 && tick >= ticks) {
        if (!screenshot.empty()) {
          ctex::bake::RgbaImage image(w, h);
          std::vector<std::uint8_t> rows(std::size_t(w) * h * 4);
          glPixelStorei(GL_PACK_ALIGNMENT, 1);
          glReadBuffer(GL_BACK);
          glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
          for (int y = 0; y < h; ++y) {
            std::copy_n(&rows[std::size_t(h - 1 - y) * w * 4], std::size_t(w) * 4,
                        &image.pixels[std::size_t(y) * w * 4]);
          }
          ctex::bake::WriteImage(screenshot, image, false);
          std::printf("ctex-viewer: saved %dx%d to %s after %d ticks (frame %d)\n", w, h,
                      screenshot.c_str(), ticks, viewer.layout().frame);
        }
        if (!layout_path.empty()) std::ofstream(layout_path) << viewer.LayoutText();
        break;
      }
      SDL_GL_SwapWindow(window);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ctex-viewer: %s\n", e.what());
    code = 1;
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplSDL2_Shutdown();
  ImGui::DestroyContext();
  SDL_GL_DeleteContext(gl);
  SDL_DestroyWindow(window);
  SDL_Quit();
  return code;
}
