// The one render path (docs/design.md "Rendering"; docs/rendering.md "The off-screen path"):
// VTK 9.1 draws through a vtkGenericOpenGLRenderWindow into an OSMesa context (llvmpipe,
// core profile 3.2) that this class creates and makes current, with no X server. Scenes,
// charts, snapshot tests and the interactive window all take their frames from here, as
// an RGBA buffer (and PNG only on top of that). Multisampling is off so frames are
// reproducible bit for bit.
#pragma once

#include <memory>
#include <string>

#include "workbench/render/image.h"

class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace beams::render {

class OffscreenWindow {
 public:
  OffscreenWindow();
  ~OffscreenWindow();
  OffscreenWindow(const OffscreenWindow&) = delete;
  OffscreenWindow& operator=(const OffscreenWindow&) = delete;

  // create the OSMesa context and its buffer (width x height pixels, 1..8192 each) and
  // the VTK window bound to it. False and *why on failure.
  bool Init(int width, int height, std::string* why);
  // new frame size; keeps the context.
  bool Resize(int width, int height, std::string* why);

  int width() const;
  int height() const;

  // the VTK window: add renderers to it, give it to an interactor or a vtkContextView.
  vtkGenericOpenGLRenderWindow* window() const;

  // take a renderer out of the window for good, its GL resources released first: VTK 9.1's
  // order-independent translucency pass frees its final-blend quad only there, so a renderer
  // dropped without it leaks that quad (and its GL objects) every frame. nullptr: all of them.
  void DropRenderer(vtkRenderer* renderer);

  // make the context current (before any VTK call that may touch GL).
  bool MakeCurrent(std::string* why);
  // render every renderer of the window and read the frame back, top row first.
  bool Render(RgbaImage* frame, std::string* why);

  // "Mesa 22.3.6 / llvmpipe (LLVM 15.0.6, 256 bits)" once Init has succeeded.
  std::string GlRendererString() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// what turns a scene into pixels, whose upgrades can change them (llvmpipe rasterises,
// FreeType draws the glyphs): lines "mesa 22.3.6", "llvm 15.0.6", "gl <renderer string>",
// "freetype 2.12.1", "vtk 9.1.0", "libpng 1.6.39", as this process runs them. False and
// *why when no GL context can be made.
bool RendererVersions(std::string* text, std::string* why);

// keeps the GLX shim linked into every program that renders (referenced by offscreen.cpp).
int GlxShimAnchor();

}  // namespace beams::render
