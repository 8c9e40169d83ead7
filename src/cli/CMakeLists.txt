# hepatica-cli: every algorithm as a batch subcommand.
add_executable(hepatica_cli
  main.cpp CliSupport.cpp
  InfoCommand.cpp ConvertCommand.cpp PhantomCommand.cpp DemoCommand.cpp
  EvaluateCommand.cpp
  SurfaceCommand.cpp LandmarksCommand.cpp
  SegmentCommand.cpp
  MapCommand.cpp RegisterCommand.cpp
  ResectionCommand.cpp ProjectCommand.cpp LearnLandmarksCommand.cpp
  AtlasCommand.cpp CurveModelCommand.cpp)
target_link_libraries(hepatica_cli PRIVATE hepatica_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(hepatica_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(hepatica_cli PRIVATE HEPATICA_VERSION="${PROJECT_VERSION}")
target_compile_options(hepatica_cli PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(hepatica_cli PROPERTIES OUTPUT_NAME hepatica-cli)
install(TARGETS hepatica_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
