find_package(benchmark REQUIRED)

add_executable(hepatica_bench_phantom phantom_bench.cpp)
target_link_libraries(hepatica_bench_phantom PRIVATE hepatica_core benchmark::benchmark)

# Slice-view scrolling speed (GUI; run under xvfb-run). Views engineer.
if(TARGET hepatica_gui)
  add_executable(slice_scroll_bench slice_scroll_bench.cpp)
  target_link_libraries(slice_scroll_bench PRIVATE hepatica_gui)
endif()

# SLIVER07 metrics on 512 x 512 x 200 masks. Evaluation engineer.
add_executable(hepatica_bench_evaluation evaluation_bench.cpp)
target_link_libraries(hepatica_bench_evaluation PRIVATE hepatica_core benchmark::benchmark)

# Liver segmentation speed and accuracy (segmentation engineer; docs/segmentation.md).
add_executable(hepatica_bench_segmentation segmentation_bench.cpp)
target_link_libraries(hepatica_bench_segmentation PRIVATE hepatica_core benchmark::benchmark ${VTK_LIBRARIES})

# Surface preparation: repair, smoothing, remeshing (surface engineer; docs/surface.md).
add_executable(hepatica_bench_surface surface_bench.cpp)
target_link_libraries(hepatica_bench_surface PRIVATE hepatica_core benchmark::benchmark)
target_compile_definitions(hepatica_bench_surface PRIVATE HEPATICA_SHARED_DATA_DIR="${HEPATICA_SHARED_DATA_DIR}")
# Which livers the repair's voxel rebuild and handle cutting prepare (map-prep; docs/surface.md, session 8).
add_executable(surface_fallback_bench surface_fallback_bench.cpp)
target_link_libraries(surface_fallback_bench PRIVATE hepatica_core)

# Spherical conformal map and FLASH speed/quality (mapping engineer; docs/mapping.md).
add_executable(hepatica_bench_mapping mapping_bench.cpp)
target_link_libraries(hepatica_bench_mapping PRIVATE hepatica_core benchmark::benchmark)
target_include_directories(hepatica_bench_mapping PRIVATE ${CMAKE_SOURCE_DIR}/tests)
# The same on the livers of ../shared/data prepared to 12k/50k/200k vertices (docs/mapping.md, acceptance).
add_executable(shared_liver_mapping_bench shared_liver_mapping_bench.cpp)
target_link_libraries(shared_liver_mapping_bench PRIVATE hepatica_core benchmark::benchmark)
target_compile_definitions(shared_liver_mapping_bench PRIVATE HEPATICA_SHARED_DATA_DIR="${HEPATICA_SHARED_DATA_DIR}")

# Segment editing and the review distance map (segment editor engineer; docs/editing.md).
add_executable(hepatica_bench_editing editing_bench.cpp)
target_link_libraries(hepatica_bench_editing PRIVATE hepatica_core benchmark::benchmark)
if(TARGET hepatica_gui AND TARGET hepatica_segmenteditor_logic)
  add_executable(segment_paint_bench segment_paint_bench.cpp)
  target_link_libraries(segment_paint_bench PRIVATE hepatica_gui hepatica_segmenteditor_logic)
endif()

# Automatic landmark proposal accuracy on phantom livers (landmarks engineer; docs/landmarks.md).
add_executable(landmark_proposal_bench landmark_proposal_bench.cpp)
target_link_libraries(landmark_proposal_bench PRIVATE hepatica_core)
target_include_directories(landmark_proposal_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)

# Hepatectomy planning: segments, skeletons, surface paths (resection engineer; docs/resection.md).
add_executable(hepatica_bench_resection resection_bench.cpp)
target_link_libraries(hepatica_bench_resection PRIVATE hepatica_core benchmark::benchmark)
target_include_directories(hepatica_bench_resection PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(hepatica_bench_resection PRIVATE HEPATICA_SHARED_DATA_DIR="${HEPATICA_SHARED_DATA_DIR}")

# Cross-individual projection validated on the tsmcn livers (issue 5; docs/resection.md "Validation on real livers").
add_executable(tsmcn_projection_bench tsmcn_projection_bench.cpp)
target_link_libraries(tsmcn_projection_bench PRIVATE hepatica_core)

# FLASH failures, landmark mismatch, distortion and time over many inputs (map-flash; docs/mapping.md "Session 5: FLASH robustness").
add_executable(flash_robustness_bench flash_robustness_bench.cpp)
target_link_libraries(flash_robustness_bench PRIVATE hepatica_core)
target_include_directories(flash_robustness_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
# FLASH on real tsmcn liver pairs (curve points as landmarks) at 12k/50k/200k (map-flash; docs/mapping.md "Session 8").
add_executable(real_flash_bench real_flash_bench.cpp)
target_link_libraries(real_flash_bench PRIVATE hepatica_core)

# Cancel latency of the segmentation stages (editing engineer; docs/segmentation.md "Cancel latency").
add_executable(cancel_latency_bench cancel_latency_bench.cpp)
target_link_libraries(cancel_latency_bench PRIVATE hepatica_core)

# The read / surface / write steps of `hepatica-cli segment` (hygiene; docs/segmentation.md "Seventh round C").
add_executable(segment_io_bench segment_io_bench.cpp)
target_link_libraries(segment_io_bench PRIVATE hepatica_core ${VTK_LIBRARIES})

# The bendable resection surface per handle drag (resection-features; docs/resection.md).
if(TARGET hepatica_resection_logic)
  add_executable(resection_surface_bench resection_surface_bench.cpp)
  target_link_libraries(resection_surface_bench PRIVATE hepatica_resection_logic benchmark::benchmark)
  target_include_directories(resection_surface_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
endif()
if(TARGET hepatica_gui AND TARGET hepatica_resection_logic)
  add_executable(resection_drag_bench resection_drag_bench.cpp)
  target_link_libraries(resection_drag_bench PRIVATE hepatica_gui hepatica_resection_logic)
  target_include_directories(resection_drag_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
endif()
