# One GoogleTest executable per tests/<module>_*_test.cpp (or <module>_test.cpp),
# linked to meshwave_<module>; tests/cli_*_test.cpp link everything and run the
# tool. Every test runs with the Vulkan validation layer on, its
# synchronization validation included (MESHWAVE_VALIDATION=sync,
# host/gpu/context.h), and so does every run of the tool from a CLI test.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(meshwave_test_support STATIC support/test_main.cpp support/test_support.cpp)
target_link_libraries(meshwave_test_support PUBLIC GTest::gtest meshwave_gpu meshwave_common meshwave_generate  # generate: procedural test meshes every test may use
                      nlohmann_json::nlohmann_json)
target_include_directories(meshwave_test_support PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(meshwave_test_support PUBLIC
  MESHWAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  MESHWAVE_BINARY_DIR="${CMAKE_BINARY_DIR}"
  MESHWAVE_TOOL="$<TARGET_FILE:meshwave>")

# Only the validation switch goes through the environment (a list here would be
# split by gtest_discover_tests); the shared data folder, the glTF validator and
# python3 have compiled-in defaults in tests/support (MESHWAVE_SHARED_DATA,
# MESHWAVE_GLTF_VALIDATOR and MESHWAVE_PYTHON override them).

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(test_name ${source} NAME_WE)
  string(REGEX MATCH "^[a-z]+" module ${test_name})
  add_executable(${test_name} ${source})
  if(module STREQUAL "cli")
    target_link_libraries(${test_name} PRIVATE meshwave_test_support meshwave_pipeline meshwave_render nlohmann_json::nlohmann_json)
    add_dependencies(${test_name} meshwave)
  else()
    target_link_libraries(${test_name} PRIVATE meshwave_test_support meshwave_${module})
  endif()
  gtest_discover_tests(${test_name}
    PROPERTIES ENVIRONMENT MESHWAVE_VALIDATION=sync LABELS ${module}
    DISCOVERY_TIMEOUT 60)
endforeach()
# Tests that run a stage on files of the shared data read them with the I/O
# room (gltf_io/; no stage reads a file); the sampling tests take their
# surfaces from host/pipeline/surface_source.h (a mesh or a mesh file, then
# the parameterization, which the sampling module does not run).
target_link_libraries(mesh_cut_test PRIVATE meshwave_io)
target_link_libraries(proxy_shared_data_test PRIVATE meshwave_io)
target_link_libraries(sampling_equalize_test PRIVATE meshwave_pipeline)
target_link_libraries(sampling_realdata_test PRIVATE meshwave_pipeline)
# The stationary transform against the decimated Haar DWT averaged over every shift.
target_link_libraries(synth_stationary_test PRIVATE meshwave_wavelet)

# The large-block allocator both ways: malloc (the default) and, with
# MESHWAVE_HUGE_PAGES=1, separately mapped huge-page blocks
# (host/param/huge_pages.h); each run checks which one it got.
add_test(NAME param_huge_pages_mapped COMMAND param_huge_pages_test)
set_tests_properties(param_huge_pages_mapped PROPERTIES LABELS param
  ENVIRONMENT "MESHWAVE_HUGE_PAGES=1;MESHWAVE_EXPECT_HUGE_PAGES=1;MESHWAVE_VALIDATION=sync")

# The module graph of docs/ARCHITECTURE.md: every #include within the
# dependencies of its module (tools/check_layout.py), and a breach refused.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME layout COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout_test.py -v)
endif()

# The Python module (python/): its results against the CLI's on the same
# inputs, and its errors (tests/python_module_test.py). Two entries, so ctest
# -j2 runs them side by side.
if(TARGET meshwave_python)
  foreach(group CliComparison Api)
    add_test(NAME python_module_${group}
      COMMAND ${MESHWAVE_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_module_test.py -v ${group})
    set_tests_properties(python_module_${group} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MESHWAVE_VALIDATION=1;MESHWAVE_TOOL=$<TARGET_FILE:meshwave>;MESHWAVE_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endforeach()

  # The Blender add-on (tools/blender/meshwave_blender, docs/BLENDER.md) in
  # headless Blender 3.4: tests/blender_addon_test.py starts Blender itself,
  # fails on a Vulkan validation message in its output, and exits 77 (a
  # skip, with a message) where there is no Blender. RUN_SERIAL: it times an
  # update against a budget, so it runs with the machine to itself.
  find_program(MESHWAVE_BLENDER_EXECUTABLE blender)
  set(blender_environment "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MESHWAVE_VALIDATION=1;MESHWAVE_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  if(MESHWAVE_BLENDER_EXECUTABLE)
    list(APPEND blender_environment "MESHWAVE_BLENDER=${MESHWAVE_BLENDER_EXECUTABLE}")
  else()
    message(STATUS "meshwave: no blender found: blender_addon will skip (tools/setup.sh installs it)")
  endif()
  add_test(NAME blender_addon
    COMMAND ${MESHWAVE_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/blender_addon_test.py -v)
  set_tests_properties(blender_addon PROPERTIES LABELS blender SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
    TIMEOUT 300 ENVIRONMENT "${blender_environment}")
endif()
