#include "workbench/render/offscreen.h"

#include <GL/osmesa.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkFreeTypeTools.h>
#include <vtkSmartPointer.h>
#include <vtkVersion.h>
#include <png.h>

#include <cstring>
#include <vector>

namespace beams::render {

namespace {

constexpr int kMaxSide = 8192;

bool SizeOk(int width, int height, std::string* why) {
  if (width >= 1 && height >= 1 && width <= kMaxSide && height <= kMaxSide) return true;
  if (why)
    *why = "a frame size of 1.." + std::to_string(kMaxSide) + " pixels per side, found " + std::to_string(width) +
           "x" + std::to_string(height);
  return false;
}

}  // namespace

struct OffscreenWindow::Impl {
  OSMesaContext context = nullptr;
  std::vector<uint8_t> buffer;  // OSMesa's colour buffer, bottom row first
  int width = 0;
  int height = 0;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
  vtkSmartPointer<vtkCallbackCommand> make_current;
  vtkSmartPointer<vtkCallbackCommand> is_current;
  std::string renderer;

  bool Bind() {
    return OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height) == GL_TRUE;
  }

  ~Impl() {
    window = nullptr;  // VTK releases its GL resources while the context still exists
    if (context) OSMesaDestroyContext(context);
  }
};

OffscreenWindow::OffscreenWindow() : impl_(std::make_unique<Impl>()) { (void)GlxShimAnchor(); }

OffscreenWindow::~OffscreenWindow() {
  if (impl_->context && impl_->window) {
    impl_->Bind();
    impl_->window->Finalize();
  }
}

bool OffscreenWindow::Init(int width, int height, std::string* why) {
  if (!SizeOk(width, height, why)) return false;
  if (impl_->context) return Resize(width, height, why);
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 2, 0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) {
    if (why) *why = "OSMesa could not create a core 3.2 context (is libOSMesa from Mesa >= 11 installed?)";
    return false;
  }
  impl_->width = width;
  impl_->height = height;
  impl_->buffer.assign(static_cast<size_t>(width) * height * 4, 0);
  if (!impl_->Bind()) {
    if (why) *why = "OSMesaMakeCurrent failed";
    return false;
  }
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  impl_->renderer = std::string(renderer ? renderer : "?") + " / OpenGL " + (version ? version : "?");

  auto& win = impl_->window;
  win = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  // the window asks us to make the context current and whether it is.
  impl_->make_current = vtkSmartPointer<vtkCallbackCommand>::New();
  impl_->make_current->SetClientData(impl_.get());
  impl_->make_current->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<Impl*>(self)->Bind();
  });
  impl_->is_current = vtkSmartPointer<vtkCallbackCommand>::New();
  impl_->is_current->SetClientData(impl_.get());
  impl_->is_current->SetCallback([](vtkObject*, unsigned long, void* self, void* data) {
    *static_cast<bool*>(data) = OSMesaGetCurrentContext() == static_cast<Impl*>(self)->context;
  });
  win->AddObserver(vtkCommand::WindowMakeCurrentEvent, impl_->make_current);
  win->AddObserver(vtkCommand::WindowIsCurrentEvent, impl_->is_current);
  win->SetMultiSamples(0);
  win->SetSize(width, height);
  win->SetScreenSize(width, height);
  win->SetIsDirect(1);
  win->SetSupportsOpenGL(1);
  win->SetMapped(1);
  win->SetReadyForRendering(true);
  win->SetFrameBlitModeToBlitToCurrent();
  if (!win->InitializeFromCurrentContext()) {
    if (why) *why = "VTK could not initialise OpenGL on the OSMesa context (" + impl_->renderer + ")";
    return false;
  }
  return true;
}

bool OffscreenWindow::Resize(int width, int height, std::string* why) {
  if (!impl_->context) return Init(width, height, why);
  if (!SizeOk(width, height, why)) return false;
  if (width == impl_->width && height == impl_->height) return true;
  impl_->width = width;
  impl_->height = height;
  impl_->buffer.assign(static_cast<size_t>(width) * height * 4, 0);
  if (!impl_->Bind()) {
    if (why) *why = "OSMesaMakeCurrent failed after a resize";
    return false;
  }
  impl_->window->SetSize(width, height);
  impl_->window->SetScreenSize(width, height);
  return true;
}

int OffscreenWindow::width() const { return impl_->width; }
int OffscreenWindow::height() const { return impl_->height; }
vtkGenericOpenGLRenderWindow* OffscreenWindow::window() const { return impl_->window; }

void OffscreenWindow::DropRenderer(vtkRenderer* renderer) {
  vtkGenericOpenGLRenderWindow* win = impl_->window;
  if (!win) return;
  vtkRendererCollection* all = win->GetRenderers();
  if (renderer) {
    renderer->ReleaseGraphicsResources(win);
    all->RemoveItem(renderer);
    return;
  }
  all->InitTraversal();
  while (vtkRenderer* r = all->GetNextItem()) r->ReleaseGraphicsResources(win);
  all->RemoveAllItems();
}

bool OffscreenWindow::MakeCurrent(std::string* why) {
  if (impl_->context && impl_->Bind()) return true;
  if (why) *why = "no OSMesa context (OffscreenWindow::Init was not called or failed)";
  return false;
}

bool OffscreenWindow::Render(RgbaImage* frame, std::string* why) {
  if (!MakeCurrent(why)) return false;
  impl_->window->Render();
  glFinish();
  // OSMesa's buffer is bottom row first; frames are top row first.
  const int w = impl_->width, h = impl_->height;
  frame->width = w;
  frame->height = h;
  frame->rgba.resize(static_cast<size_t>(w) * h * 4);
  const size_t row = static_cast<size_t>(w) * 4;
  for (int y = 0; y < h; ++y)
    std::memcpy(frame->rgba.data() + static_cast<size_t>(y) * row,
                impl_->buffer.data() + static_cast<size_t>(h - 1 - y) * row, row);
  return true;
}

std::string OffscreenWindow::GlRendererString() const { return impl_->renderer; }

bool RendererVersions(std::string* text, std::string* why) {
  OffscreenWindow window;
  if (!window.Init(16, 16, why)) return false;
  const std::string gl = window.GlRendererString();
  // the number after `key` in the GL strings ("Mesa 22.3.6", "LLVM 15.0.6,").
  auto after = [&gl](const std::string& key) {
    const size_t at = gl.find(key);
    if (at == std::string::npos) return std::string("unknown");
    const size_t start = at + key.size();
    return gl.substr(start, gl.find_first_of(",) ", start) - start);
  };
  FT_Int major = 0, minor = 0, patch = 0;
  FT_Library* library = vtkFreeTypeTools::GetInstance()->GetLibrary();
  if (library) FT_Library_Version(*library, &major, &minor, &patch);
  *text = "mesa " + after("Mesa ") + "\nllvm " + after("LLVM ") + "\ngl " + gl + "\nfreetype " + std::to_string(major) + "." +
          std::to_string(minor) + "." + std::to_string(patch) + "\nvtk " + vtkVersion::GetVTKVersion() + "\nlibpng " +
          png_get_libpng_ver(nullptr) + "\n";
  return true;
}

}  // namespace beams::render
