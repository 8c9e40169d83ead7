# hepatica::io — file formats. ItkImageIO.cpp is the only file including ITK.
target_sources(hepatica_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/IOCommon.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ItkImageIO.cpp
  ${CMAKE_CURRENT_LIST_DIR}/VolumeIO.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SegmentationIO.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ModelIO.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MarkupsIO.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SceneBundle.cpp
  ${CMAKE_CURRENT_LIST_DIR}/TextFile.cpp)
# GDCM's own headers (to silence its console trace) are not on ITK's include path.
find_path(HEPATICA_GDCM_INCLUDE_DIR gdcmTrace.h PATH_SUFFIXES gdcm-3.0)
if(HEPATICA_GDCM_INCLUDE_DIR)
  set_property(SOURCE ${CMAKE_CURRENT_LIST_DIR}/ItkImageIO.cpp APPEND PROPERTY
    INCLUDE_DIRECTORIES ${HEPATICA_GDCM_INCLUDE_DIR})
endif()
