find_package(GTest REQUIRED)
include(GoogleTest)

# hepatica_add_gtest(NAME SOURCES a.cpp b.cpp LIBS x y [GUI])
# GUI tests carry the label "gui"; each runs (and lists itself) on an Xvfb of
# its own through tests/gui-test-launcher.sh, so plain `ctest` works without a
# display and parallel tests never share an X server.
function(hepatica_add_gtest name)
  cmake_parse_arguments(T "GUI" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    HEPATICA_SHARED_DATA_DIR="${HEPATICA_SHARED_DATA_DIR}"
    HEPATICA_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}/tests"
    HEPATICA_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set(labels core)
  set(discovery POST_BUILD)
  if(T_GUI)
    set(labels gui)
    # GUI tests need a display even to list themselves: list them when ctest
    # runs (through the launcher), not at build time.
    set(discovery PRE_TEST)
    # gtest_discover_tests prefixes the emulator to the listing and to every
    # test; CMake >= 3.29 reads TEST_LAUNCHER instead outside cross-builds.
    set_target_properties(${name} PROPERTIES
      CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/tests/gui-test-launcher.sh
      TEST_LAUNCHER ${CMAKE_SOURCE_DIR}/tests/gui-test-launcher.sh)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 DISCOVERY_MODE ${discovery}
    PROPERTIES LABELS "${labels}" TIMEOUT 300)
endfunction()

include(core/scene/tests.cmake OPTIONAL)
include(core/io/tests.cmake OPTIONAL)
include(core/phantom/tests.cmake OPTIONAL)
include(core/mesh/tests.cmake)
include(core/segmentation/tests.cmake OPTIONAL)
include(core/evaluation/tests.cmake OPTIONAL)
include(core/editing/tests.cmake OPTIONAL)
include(core/mapping/tests.cmake OPTIONAL)
include(core/resection/tests.cmake OPTIONAL)
include(core/landmarks/tests.cmake OPTIONAL)
include(core/plot/tests.cmake OPTIONAL)
include(core/util/tests.cmake OPTIONAL)
include(cli/tests.cmake OPTIONAL)
if(HEPATICA_BUILD_GUI)
  include(app/tests.cmake OPTIONAL)
  include(app/shell/tests.cmake OPTIONAL)
  include(modules/tests.cmake OPTIONAL)
  include(modules/landmarks/tests.cmake OPTIONAL)
endif()
