# libFuzzer targets for every reader (HEPATICA_BUILD_FUZZERS=ON, clang only):
#   cmake -DHEPATICA_BUILD_FUZZERS=ON -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 ...
#   ninja fuzz_nrrd && ./bin/fuzz_nrrd -max_total_time=20 <scratch-corpus> ../fuzz/corpus/nrrd
# The same target logic runs over fuzz/corpus in the normal test suite
# (tests/core/io/FuzzCorpusTest.cpp), so no clang is needed there.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "HEPATICA_BUILD_FUZZERS needs clang (libFuzzer); fuzz targets skipped")
  return()
endif()

# Instrument the library under test for coverage and AddressSanitizer.
target_compile_options(hepatica_core PRIVATE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
# Debian's ITK headers reject clang; see itk_clang_shim.h.
target_compile_options(hepatica_core PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/itk_clang_shim.h
  -Wno-builtin-macro-redefined)
target_link_options(hepatica_core PRIVATE -fsanitize=address)

set(HEPATICA_FUZZ_TARGETS nrrd nifti mha segnrrd vtk vtp stl obj ply mrkjson csv scenejson scenezip)
foreach(name IN LISTS HEPATICA_FUZZ_TARGETS)
  add_executable(fuzz_${name} FuzzMain.cpp FuzzTargets.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE HEPATICA_FUZZ_TARGET="${name}")
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address -fno-omit-frame-pointer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address)
  target_link_libraries(fuzz_${name} PRIVATE hepatica_core)
endforeach()
