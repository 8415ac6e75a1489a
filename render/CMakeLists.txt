# Headless rendering (VTK + OSMesa): snapshots, field maps, charts, photo-like images, PNG I/O.
# Takes plain arrays; knows no YAML or HDF5.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER RENDER_SOURCES EXCLUDE REGEX ".*/glx_osmesa_shim\\.cpp$")
add_library(drumseg_render STATIC ${RENDER_SOURCES})
target_include_directories(drumseg_render PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(drumseg_render PRIVATE ${OSMESA_INCLUDE_DIR})
# PNG is read through libpng's simplified API directly (VTK's reader does not survive libpng
# errors); a JPEG's size is read with libjpeg's own header parser before VTK decodes it.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
target_link_libraries(drumseg_render PUBLIC ${OSMESA_LIBRARY} ${VTK_LIBRARIES} Eigen3::Eigen
                      PNG::PNG JPEG::JPEG)

# GLX stand-ins that route VTK's GLEW lookups to OSMesa. They must be linked, exported, into
# every executable that renders: link drumseg_render_gl and set ENABLE_EXPORTS on it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/glx_osmesa_shim.cpp)
  add_library(drumseg_render_gl OBJECT glx_osmesa_shim.cpp)
  target_include_directories(drumseg_render_gl PRIVATE ${OSMESA_INCLUDE_DIR})
endif()
