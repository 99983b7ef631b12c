# The `meshwave` command line: main + one tools/cmd_<name>.cpp per command,
# each registering itself, and the stages of `meshwave bench`, one
# tools/bench/<stage>.cpp each, registering themselves the same way (all
# compiled straight into the executable, so the static registrars are kept).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
add_executable(meshwave meshwave.cpp cli.cpp ${command_sources} ${bench_sources})
target_link_libraries(meshwave PRIVATE
  meshwave_common meshwave_gpu meshwave_plot meshwave_mesh meshwave_io meshwave_generate meshwave_param
  meshwave_proxy meshwave_sampling meshwave_wavelet meshwave_synth meshwave_pipeline meshwave_render
  nlohmann_json::nlohmann_json)
target_include_directories(meshwave PRIVATE ${CMAKE_SOURCE_DIR})
