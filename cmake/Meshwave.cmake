# Helpers shared by the build: modules, embedded SPIR-V.

set(MESHWAVE_SPIRV_DIR ${CMAKE_BINARY_DIR}/spirv)
file(MAKE_DIRECTORY ${MESHWAVE_SPIRV_DIR}/meshwave/spirv)

# meshwave_embed_shader(<out-var> <file.comp|vert|frag>)
# Compiles GLSL to SPIR-V with glslangValidator at build time and emits a header
# <meshwave/spirv/NAME.h> holding `static const uint32_t NAME[]` (NAME = file name
# with the extension's dot replaced by '_'). Nothing is read at run time.
function(meshwave_embed_shader out_var source)
  get_filename_component(stem ${source} NAME_WE)
  get_filename_component(ext ${source} EXT)
  string(REPLACE "." "" ext ${ext})
  set(var ${stem}_${ext})
  set(header ${MESHWAVE_SPIRV_DIR}/meshwave/spirv/${var}.h)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${GLSLANG_VALIDATOR} --quiet --target-env vulkan1.1 -Os --vn ${var}
            -I${CMAKE_SOURCE_DIR}/shaders -o ${header} ${source}
    DEPENDS ${source} ${MESHWAVE_SHADER_INCLUDES}
    COMMENT "glslangValidator ${stem}.${ext}"
    VERBATIM)
  set(${out_var} ${header} PARENT_SCOPE)
endfunction()

file(GLOB MESHWAVE_SHADER_INCLUDES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.glsl)

# meshwave_module(<name> DEPS <targets...> [DIR <dir>])
# Static library meshwave_<name> from host/<name>/*.cpp (or <dir>/*.cpp) and
# the shaders shaders/<name>_*.{comp,vert,frag}.
function(meshwave_module name)
  cmake_parse_arguments(ARG "" "DIR" "DEPS" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR host/${name})
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${ARG_DIR}/*.cpp)
  file(GLOB shaders CONFIGURE_DEPENDS
       ${CMAKE_SOURCE_DIR}/shaders/${name}_*.comp
       ${CMAKE_SOURCE_DIR}/shaders/${name}_*.vert
       ${CMAKE_SOURCE_DIR}/shaders/${name}_*.frag)
  set(headers)
  foreach(shader ${shaders})
    meshwave_embed_shader(header ${shader})
    list(APPEND headers ${header})
  endforeach()
  if(NOT sources)
    # A module with no code yet is an interface target, so dependents link.
    add_library(meshwave_${name} INTERFACE)
    target_link_libraries(meshwave_${name} INTERFACE ${ARG_DEPS})
    target_include_directories(meshwave_${name} INTERFACE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/include ${MESHWAVE_SPIRV_DIR})
    return()
  endif()
  add_library(meshwave_${name} STATIC ${sources} ${headers})
  target_include_directories(meshwave_${name} PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/include ${MESHWAVE_SPIRV_DIR}
                             ${STB_INCLUDE_DIR})
  target_link_libraries(meshwave_${name} PUBLIC ${ARG_DEPS})
  target_compile_definitions(meshwave_${name} PUBLIC _USE_MATH_DEFINES)
endfunction()
