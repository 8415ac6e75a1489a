# GoogleTest suites mirror the source tree: one test binary per folder.
include(GoogleTest)

function(drumseg_test_binary name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    DRUMSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DRUMSEG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200)
endfunction()

drumseg_test_binary(engine_tests engine drumseg_engine)
drumseg_test_binary(analysis_tests study/analysis drumseg_analysis_obj)
if(TARGET drumseg_render_gl)
  drumseg_test_binary(render_tests render drumseg_render_gl ${OSMESA_LIBRARY} drumseg_render)
  drumseg_test_binary(imaging_tests study/imaging drumseg_render_gl ${OSMESA_LIBRARY}
    drumseg_imaging_obj drumseg_analysis_obj drumseg_render)
  drumseg_test_binary(study_tests study drumseg_render_gl ${OSMESA_LIBRARY} drumseg_study)
  # The end-to-end test runs the drumseg command itself.
  # The fuzz targets' entry functions, replayed over their corpora (study/fuzz_replay_test.cpp).
  if(TARGET study_tests)
    target_sources(study_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_entries.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_generated_text.cpp)
  endif()
  if(TARGET study_tests AND TARGET drumseg)
    add_dependencies(study_tests drumseg)
  endif()
  foreach(t render_tests imaging_tests study_tests)
    if(TARGET ${t})
      set_target_properties(${t} PROPERTIES ENABLE_EXPORTS ON)
    endif()
  endforeach()
endif()

# The set-up script's ParaView conflict check, with stand-ins for dpkg-query and apt-get.
add_test(NAME Setup.DepsParaviewConflict COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup/deps_paraview_test.sh)

# End to end against a real single-node Slurm (the script starts and stops its own daemons).
# After the EndToEnd test, whose make-made folder it compares with, when both run.
add_test(NAME Slurm.SubmitCancelResubmitMatchesMake
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_e2e_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(Slurm.SubmitCancelResubmitMatchesMake PROPERTIES TIMEOUT 2400 LABELS slurm
  RESOURCE_LOCK single_node_slurm
  DEPENDS EndToEnd.CiStudyGivesRunsAnalysesFiguresAndThePapersTrends)

# drumseg calibrate --slurm against the same single-node Slurm: a cancelled run task does not
# leave the calibration waiting (tests/slurm/calibrate_slurm_test.sh).
add_test(NAME Slurm.CalibrateSurvivesACancelledRunTask
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/calibrate_slurm_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(Slurm.CalibrateSurvivesACancelledRunTask PROPERTIES TIMEOUT 1800 LABELS slurm
  RESOURCE_LOCK single_node_slurm)

# drumseg calibrate: the calibration file's errors and the interval maths (fast), and the known-
# answer calibration that runs the drumseg command on a small drum (label slow: `make test-slow`).
if(TARGET drumseg_render_gl AND TARGET drumseg)
  drumseg_test_binary(calibrate_tests study/calibrate drumseg_render_gl ${OSMESA_LIBRARY} drumseg_study)
  set_target_properties(calibrate_tests PROPERTIES ENABLE_EXPORTS ON)
endif()
if(TARGET drumseg_render_gl AND TARGET drumseg)
  file(GLOB calib_slow_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/calibrate_slow/*.cpp)
  add_executable(calibrate_slow_tests ${calib_slow_srcs})
  target_link_libraries(calibrate_slow_tests PRIVATE drumseg_render_gl ${OSMESA_LIBRARY} drumseg_study
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(calibrate_slow_tests PRIVATE
    DRUMSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DRUMSEG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(calibrate_slow_tests PROPERTIES ENABLE_EXPORTS ON)
  add_dependencies(calibrate_slow_tests drumseg)
  gtest_discover_tests(calibrate_slow_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 3000 LABELS slow)
endif()
