#include "render/context.h"
#include "render/memory_guard.h"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <vtkAutoInit.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkRendererCollection.h>
#include <vtkWindowToImageFilter.h>

// Register the OpenGL2 implementations behind vtkRenderer::New(), vtkActor::New() and friends,
// the FreeType text renderer and the 2D-context (chart) device. CMake's vtk_module_autoinit
// would do the same through compile definitions; doing it here keeps every executable that
// links this file correct without any build-system help. Without it vtkRenderer::New() is the
// abstract base and renders nothing, silently.
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingFreeType);
VTK_MODULE_INIT(vtkRenderingContextOpenGL2);
VTK_MODULE_INIT(vtkInteractionStyle);

namespace drumseg::render {

namespace {

constexpr int kMaxSide_px = 16384;

void checkSize(int width_px, int height_px) {
  if (width_px < 1 || width_px > kMaxSide_px || height_px < 1 || height_px > kMaxSide_px)
    throw std::invalid_argument("render image size " + std::to_string(width_px) + "x" +
                                std::to_string(height_px) + " px: each side must be in [1, " +
                                std::to_string(kMaxSide_px) + "]");
}

}  // namespace

struct OffscreenContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // RGBA colour buffer OSMesa draws into
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
  int width_px = 0;
  int height_px = 0;

  // Makes our context current on this thread with a colour buffer of w x h (reallocated only
  // when the size changes). Done at every figure so that several contexts can take turns.
  void bind(int w, int h) {
    const std::size_t bytes = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4;
    if (buffer.size() != bytes) buffer.assign(bytes, 0);
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, w, h))
      throw std::runtime_error("OSMesaMakeCurrent failed for " + std::to_string(w) + "x" +
                               std::to_string(h) + " px");
    width_px = w;
    height_px = h;
  }
};

OffscreenContext::OffscreenContext(int width_px, int height_px) : impl_(std::make_unique<Impl>()) {
  checkSize(width_px, height_px);
  // VTK 9.1's OpenGL2 backend needs OpenGL 3.2 core.
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         2,
                         0};
  // llvmpipe crashes rather than failing when the address space runs out: ask first.
  requireAddressSpace(kRendererAddressSpace, "the OpenGL renderer (OSMesa)");
  reportCrashesUnderMemoryLimit();
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->context == nullptr)
    throw std::runtime_error("OSMesa could not create an OpenGL 3.2 core context");
  impl_->bind(width_px, height_px);

  auto& win = impl_->window;
  win = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  // The context is ours and always current: tell VTK so, and let it render into its own
  // offscreen framebuffer, which vtkWindowToImageFilter reads.
  win->SetOwnContext(false);
  win->SetIsCurrent(true);
  win->SetIsDirect(true);
  win->SetSupportsOpenGL(true);
  win->SetReadyForRendering(true);
  win->SetMapped(true);
  win->SetOffScreenRendering(true);
  win->SetMultiSamples(0);
  win->SetScreenSize(width_px, height_px);
  win->SetSize(width_px, height_px);
}

OffscreenContext::~OffscreenContext() {
  if (impl_->window) {
    impl_->window->GetRenderers()->RemoveAllItems();
    impl_->window->Finalize();  // releases GL resources while the context is still current
    impl_->window = nullptr;
  }
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

vtkGenericOpenGLRenderWindow* OffscreenContext::beginFigure(int width_px, int height_px) {
  checkSize(width_px, height_px);
  auto* win = impl_->window.Get();
  win->GetRenderers()->RemoveAllItems();
  const bool resized = width_px != impl_->width_px || height_px != impl_->height_px;
  impl_->bind(width_px, height_px);
  if (resized) {
    win->SetScreenSize(width_px, height_px);
    win->SetSize(width_px, height_px);
  }
  return win;
}

vtkGenericOpenGLRenderWindow* OffscreenContext::window() const { return impl_->window.Get(); }
int OffscreenContext::width_px() const { return impl_->width_px; }
int OffscreenContext::height_px() const { return impl_->height_px; }

vtkSmartPointer<vtkImageData> OffscreenContext::capture() {
  auto* win = impl_->window.Get();
  win->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(win);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

void OffscreenContext::writePng(const std::filesystem::path& path) {
  auto image = capture();
  writePngAtomic(image, path);
}

void writePngAtomic(vtkImageData* image, const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  if (path.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec)
      throw std::runtime_error("cannot create folder " + path.parent_path().string() + ": " +
                               ec.message());
  }
  fs::path tmp = path;
  tmp += ".tmp";
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  writer->SetFileName(tmp.string().c_str());
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0 || !fs::exists(tmp))
    throw std::runtime_error("cannot write PNG " + tmp.string());
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string());
}

vtkSmartPointer<vtkImageData> readPng(const std::filesystem::path& path) {
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  if (!std::filesystem::exists(path) || !reader->CanReadFile(path.string().c_str()))
    throw std::runtime_error("cannot read PNG " + path.string());
  reader->SetFileName(path.string().c_str());
  reader->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(reader->GetOutput());
  return image;
}

}  // namespace drumseg::render
