#include "render/context.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

namespace {

// A flat-shaded red sphere of radius 1 seen in an orthographic view 4 x 4 units wide covers
// pi r^2 / 16 of the image: proves the OSMesa context, the GLX stand-ins and the read-back work
// with DISPLAY unset.
TEST(OffscreenContext, RendersSphereWithoutDisplay) {
  unsetenv("DISPLAY");
  drumseg::render::OffscreenContext ctx(200, 200);
  auto* win = ctx.beginFigure(200, 200);
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetRadius(1.0);
  sphere->SetThetaResolution(64);
  sphere->SetPhiResolution(64);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(sphere->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(1.0, 0.0, 0.0);
  actor->GetProperty()->SetAmbient(1.0);
  actor->GetProperty()->SetDiffuse(0.0);
  auto ren = vtkSmartPointer<vtkRenderer>::New();
  ren->AddActor(actor);
  ren->SetBackground(0, 0, 0);
  win->AddRenderer(ren);
  auto* cam = ren->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetPosition(0, 0, 10);
  cam->SetFocalPoint(0, 0, 0);
  cam->SetViewUp(0, 1, 0);
  cam->SetParallelScale(2.0);  // half-height of the view, world units
  ren->ResetCameraClippingRange();
  auto image = ctx.capture();
  int dims[3];
  image->GetDimensions(dims);
  ASSERT_EQ(dims[0], 200);
  ASSERT_EQ(dims[1], 200);
  long red = 0;
  for (int y = 0; y < dims[1]; ++y)
    for (int x = 0; x < dims[0]; ++x) {
      auto* p = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
      if (p[0] > 128 && p[1] < 64 && p[2] < 64) ++red;
    }
  // Disc of radius 1 in a 4x4 view: share pi/16 = 0.196; edge pixels make +-1 px of radius
  // (50 px), i.e. +-4% of the area.
  const double share = static_cast<double>(red) / (dims[0] * dims[1]);
  EXPECT_NEAR(share, 3.14159265 / 16.0, 0.196 * 0.05);
  ctx.writePng(std::string(DRUMSEG_BINARY_DIR) + "/render_test_out/sphere.png");
}

}  // namespace
