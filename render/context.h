// An offscreen OpenGL context for VTK with no X server: an OSMesa context made current by us
// and a vtkGenericOpenGLRenderWindow that renders into it. One per process is enough; every
// figure function takes it and reuses it, resizing as needed. Use it from one thread (OpenGL
// contexts are per thread); several contexts may take turns, each figure makes its own current.
//
// Needs the GLX stand-ins (render/glx_osmesa_shim.cpp, CMake object library
// drumseg_render_gl) linked, exported, into the executable.
#pragma once

#include <filesystem>
#include <memory>

#include <vtkSmartPointer.h>

class vtkGenericOpenGLRenderWindow;
class vtkImageData;
class vtkRenderer;

namespace drumseg::render {

class OffscreenContext {
 public:
  // Throws std::invalid_argument for a size outside [1, 16384] px, render::OutOfMemory
  // (render/memory_guard.h) when the address space the renderer needs is not there, and
  // std::runtime_error when OSMesa cannot give an OpenGL 3.2 core context.
  OffscreenContext(int width_px, int height_px);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  // Start a new figure of the given size: removes every renderer left from the last figure,
  // resizes the colour buffer and the window. Returns the window to add renderers to.
  vtkGenericOpenGLRenderWindow* beginFigure(int width_px, int height_px);

  vtkGenericOpenGLRenderWindow* window() const;
  int width_px() const;
  int height_px() const;

  // Render the window and read its pixels back (RGB, 8 bit, row 0 at the bottom as VTK does).
  vtkSmartPointer<vtkImageData> capture();

  // Render and write the window as PNG, atomically (path.tmp, then rename). Creates the
  // parent folder. Throws std::runtime_error naming the path when writing fails.
  void writePng(const std::filesystem::path& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Write an image to PNG atomically (path.tmp, then rename); creates the parent folder.
void writePngAtomic(vtkImageData* image, const std::filesystem::path& path);

// Read a PNG (tests, composing panels). Throws std::runtime_error naming the path.
vtkSmartPointer<vtkImageData> readPng(const std::filesystem::path& path);

}  // namespace drumseg::render
