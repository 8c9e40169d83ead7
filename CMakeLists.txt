cmake_minimum_required(VERSION 3.22)
# C is required: Debian's VTK config pulls in MPI::MPI_C.
project(Hepatica VERSION 0.1.0 DESCRIPTION "Liver surgery planning workbench" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(HEPATICA_BUILD_GUI "Build the Qt6 application and its modules" ON)
option(HEPATICA_BUILD_TESTS "Build the tests" ON)
option(HEPATICA_BUILD_BENCH "Build the benchmarks" ON)
option(HEPATICA_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

include(GNUInstallDirs)
# Build tree mirrors the install tree so the application finds its modules
# at <bin>/../lib/hepatica/modules in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(HEPATICA_MODULE_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/hepatica/modules)
set(HEPATICA_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/hepatica/modules)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}/hepatica;$ORIGIN/..;$ORIGIN")
set(HEPATICA_LIB_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/hepatica)

set(HEPATICA_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Public test data (tests skip where absent)")

include(cmake/HepaticaDependencies.cmake)

add_subdirectory(src/core)
add_subdirectory(src/cli)
if(HEPATICA_BUILD_GUI)
  add_subdirectory(src/app)
  add_subdirectory(src/modules)
endif()
if(HEPATICA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HEPATICA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HEPATICA_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(packaging/CPackConfig.cmake)
