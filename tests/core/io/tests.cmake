# hepatica::io tests (shared-data tests skip where ../shared/data is absent).
hepatica_add_gtest(hepatica_io_tests
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/VolumeIOTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/SegmentationIOTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/ModelIOTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/MarkupsIOTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/SceneBundleTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/MalformedInputTest.cpp
    ${CMAKE_CURRENT_LIST_DIR}/FuzzCorpusTest.cpp
    ${CMAKE_SOURCE_DIR}/fuzz/FuzzTargets.cpp
  LIBS hepatica_core)
target_include_directories(hepatica_io_tests PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)
target_compile_definitions(hepatica_io_tests PRIVATE HEPATICA_FUZZ_CORPUS_DIR="${CMAKE_SOURCE_DIR}/fuzz/corpus")
