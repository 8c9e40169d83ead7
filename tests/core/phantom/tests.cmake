hepatica_add_gtest(hepatica_test_phantom
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/PhantomTest.cpp ${CMAKE_CURRENT_LIST_DIR}/PhantomMeshTest.cpp
  LIBS hepatica_core)
find_package(OpenMP REQUIRED)
target_link_libraries(hepatica_test_phantom PRIVATE OpenMP::OpenMP_CXX)
