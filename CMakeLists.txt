cmake_minimum_required(VERSION 3.22)
project(meshwave VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every module is position-independent and hides its symbols, so the modules
# link into one shared libmeshwave.so that exports only the public API
# (include/meshwave/, MESHWAVE_API); the CLI and the tests link the same
# archives statically.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MESHWAVE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MESHWAVE_BUILD_TESTS "Build the GoogleTest suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 false positive on std::string concatenation at -O2 (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(MESHWAVE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The libFuzzer harnesses of tests/fuzz (tools/fuzz.sh): clang only; every
# target is built with ASan and UBSan, and the libraries the harnesses reach
# (common, mesh, io, plot, param; below) with the fuzzer's coverage
# instrumentation too. The same build serves the sanitized test stage
# (tools/test_sanitized.sh): the instrumentation's callbacks are in the ASan
# runtime, and the GPU modules and the tests stay uninstrumented, so the
# tests run at ASan's speed.
option(MESHWAVE_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang)" OFF)
if(MESHWAVE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MESHWAVE_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies: Debian packages only, nothing downloaded ----------------
find_package(Vulkan REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
# Debian 12's SuiteSparse 5 ships no pkg-config or CMake files for UMFPACK.
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(meshwave_umfpack INTERFACE)
target_include_directories(meshwave_umfpack INTERFACE ${UMFPACK_INCLUDE_DIR})
target_link_libraries(meshwave_umfpack INTERFACE ${UMFPACK_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})
# METIS (libmetis-dev) orders the parameterization's sparse solve by nested dissection.
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
target_include_directories(meshwave_umfpack INTERFACE ${METIS_INCLUDE_DIR})
target_link_libraries(meshwave_umfpack INTERFACE ${METIS_LIBRARY})
find_package(Threads REQUIRED)
# Compressed glTF in (gltf_io/decompress.h): Debian's libdraco-dev and libmeshoptimizer-dev.
find_package(draco CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

include(GNUInstallDirs)
include(cmake/Meshwave.cmake)

# ---- the library: one static library per pipeline stage ---------------------
# Each module globs host/<module>/*.cpp and embeds shaders/<module>_*.comp.
meshwave_module(common DEPS glm::glm)
target_compile_definitions(meshwave_common PRIVATE MESHWAVE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
meshwave_module(gpu DEPS meshwave_common Vulkan::Vulkan Threads::Threads)
meshwave_module(plot DEPS meshwave_common)
# Optional: zlib's deflate for PNGs (about 30% smaller than stb_image_write's own).
find_package(ZLIB)
if(ZLIB_FOUND)
  target_link_libraries(meshwave_plot PRIVATE ZLIB::ZLIB)
  target_compile_definitions(meshwave_plot PRIVATE MESHWAVE_HAVE_ZLIB=1)
endif()
meshwave_module(mesh DEPS meshwave_common)
# The I/O room: every file format in and out (gltf_io/; glTF, .glb,
# OFF/OBJ/PLY). It depends on the mesh, never the other way round; no stage
# reads a file, the pipeline and the CLI do.
meshwave_module(io DIR gltf_io DEPS meshwave_mesh OpenMeshCore TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
                draco::draco meshoptimizer::meshoptimizer)
meshwave_module(generate DEPS meshwave_mesh)
meshwave_module(param DEPS meshwave_mesh meshwave_plot Eigen3::Eigen meshwave_umfpack)
meshwave_module(proxy DEPS meshwave_param OpenMeshCore OpenMeshTools)
meshwave_module(sampling DEPS meshwave_mesh meshwave_gpu meshwave_plot)
meshwave_module(wavelet DEPS meshwave_gpu meshwave_plot)
meshwave_module(synth DEPS meshwave_gpu nlohmann_json::nlohmann_json)
find_package(kissfft CONFIG REQUIRED COMPONENTS SHARED)  # Debian ships only the shared float build
meshwave_module(fourier DEPS meshwave_gpu meshwave_wavelet meshwave_synth kissfft::kissfft-float)
meshwave_module(pipeline DEPS meshwave_fourier meshwave_synth meshwave_proxy meshwave_sampling meshwave_wavelet meshwave_generate
                meshwave_io)
meshwave_module(render DEPS meshwave_gpu meshwave_io meshwave_plot)
if(MESHWAVE_FUZZ)
  foreach(fuzzed meshwave_common meshwave_mesh meshwave_io meshwave_plot meshwave_param)
    target_compile_options(${fuzzed} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()

# ---- the public library: one shared libmeshwave.so -------------------------
# host/api implements include/meshwave/meshwave.h over the modules, which
# link in statically (position-independent, hidden), so the library exports
# only MESHWAVE_API and a consumer needs none of the dependencies' headers.
file(GLOB api_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/api/*.cpp)
add_library(meshwave_shared SHARED ${api_sources})
add_library(meshwave::meshwave ALIAS meshwave_shared)
target_link_libraries(meshwave_shared PRIVATE meshwave_pipeline meshwave_io)
target_include_directories(meshwave_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(meshwave_shared PRIVATE MESHWAVE_VERSION="${PROJECT_VERSION}")
target_compile_features(meshwave_shared INTERFACE cxx_std_17)
# Nothing of the static archives' dependencies leaks: no undefined symbol is
# left for the program to provide.
if(NOT MESHWAVE_SANITIZE AND NOT MESHWAVE_FUZZ)  # the sanitizers' runtimes are the program's
  target_link_options(meshwave_shared PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)
endif()
set_target_properties(meshwave_shared PROPERTIES
  OUTPUT_NAME meshwave EXPORT_NAME meshwave
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

add_subdirectory(tools)
add_subdirectory(python)
if(MESHWAVE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(MESHWAVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- install: the CLI, libmeshwave.so, its headers and a CMake package ------
# find_package(meshwave CONFIG REQUIRED) gives meshwave::meshwave
# (examples/consumer). Internal headers are not installed.
include(CMakePackageConfigHelpers)
install(TARGETS meshwave RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS meshwave_shared EXPORT meshwaveTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/meshwave/meshwave.h include/meshwave/errors.h include/meshwave/export.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/meshwave)
set(MESHWAVE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/meshwave)
install(EXPORT meshwaveTargets NAMESPACE meshwave:: DESTINATION ${MESHWAVE_CMAKE_DIR})
configure_package_config_file(cmake/meshwaveConfig.cmake.in ${CMAKE_BINARY_DIR}/meshwaveConfig.cmake
  INSTALL_DESTINATION ${MESHWAVE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/meshwaveConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/meshwaveConfig.cmake ${CMAKE_BINARY_DIR}/meshwaveConfigVersion.cmake
  DESTINATION ${MESHWAVE_CMAKE_DIR})
