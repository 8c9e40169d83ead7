target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/AbandonableWork.cpp
  ${CMAKE_CURRENT_LIST_DIR}/HugePageAllocator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/Progress.cpp
  ${CMAKE_CURRENT_LIST_DIR}/TextList.cpp)
