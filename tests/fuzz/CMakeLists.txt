# libFuzzer harnesses (configured with -DMESHWAVE_FUZZ=ON and clang; built and
# run by tools/fuzz.sh in build-fuzz/). The parsers are compiled once here
# from their sources beside the io and param libraries, so the fuzz build
# stays small (none of the GPU, sampling or pipeline modules).
set(src ${CMAKE_SOURCE_DIR}/host)
add_library(meshwave_fuzz_parsers OBJECT ${src}/pipeline/edits.cpp ${src}/pipeline/prepare_cache.cpp
            ${src}/pipeline/filter_source.cpp ${src}/synth/filter.cpp ${src}/synth/spectrum_layout.cpp)
target_link_libraries(meshwave_fuzz_parsers PUBLIC meshwave_io meshwave_param nlohmann_json::nlohmann_json)
target_compile_options(meshwave_fuzz_parsers PRIVATE -fsanitize=fuzzer-no-link)

set(harnesses fuzz_gltf fuzz_off_obj_ply fuzz_edits fuzz_filter fuzz_prepare_cache)
foreach(name ${harnesses})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE meshwave_fuzz_parsers)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# The seed corpora (a plain program: no libFuzzer main).
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE meshwave_fuzz_parsers)

add_custom_target(fuzzers DEPENDS ${harnesses} make_seeds)
