-- SPDX-License-Identifier: MIT
-- LÖVE 11 configuration of the ctex sample (samples/love/README.md).
function love.conf(t)
  t.identity = "ctex-sample"
  t.version = "11.0"
  t.window.title = "ctex: a character from a .ctex asset"
  t.window.width = 800
  t.window.height = 600
  t.window.vsync = 1
  -- Nothing here plays sound or reads joysticks; without them it also runs where no audio
  -- device exists (Xvfb under ctest).
  t.modules.audio = false
  t.modules.sound = false
  t.modules.joystick = false
  t.modules.physics = false
  t.modules.touch = false
  t.modules.video = false
end
