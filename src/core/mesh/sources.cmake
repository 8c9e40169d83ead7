target_sources(hepatica_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/MeshTopology.cpp ${CMAKE_CURRENT_LIST_DIR}/LabelSurface.cpp)
