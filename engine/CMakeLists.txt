# DEM engine: particles, contact law, drum walls, neighbour search, integrator, filling.
# Knows no files, YAML, HDF5 or VTK.
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(drumseg_engine STATIC ${ENGINE_SOURCES})
target_include_directories(drumseg_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumseg_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# sqrt without errno and FP operations assumed not to trap: lets the contact law vectorise and
# if-convert; neither changes a computed value (IEEE results are the same bits).
target_compile_options(drumseg_engine PRIVATE -fno-math-errno -fno-trapping-math)
# The contact law is compiled for AVX-512, AVX2 and the baseline and picked at run time (GCC
# target_clones; identical bits, see engine/simulation.cpp). Off: baseline only.
option(DRUMSEG_ENGINE_CLONES "Runtime-dispatched AVX2/AVX-512 contact law in the engine" ON)
if(DRUMSEG_ENGINE_CLONES)
  target_compile_definitions(drumseg_engine PRIVATE DRUMSEG_ENGINE_CLONES)
endif()
# GCC's generic tuning emulates gathers with scalar loads and shuffles; the contact law gathers
# 20 values per contact, and real vgatherdpd makes it ~8 % faster (same values loaded, same bits).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mtune-ctrl=use_gather_2parts,use_gather_4parts,use_gather" DRUMSEG_HAS_GATHER_TUNE)
if(DRUMSEG_HAS_GATHER_TUNE)
  target_compile_options(drumseg_engine PRIVATE -mtune-ctrl=use_gather_2parts,use_gather_4parts,use_gather)
endif()
