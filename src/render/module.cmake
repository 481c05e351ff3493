# Render module: GL prototypes come straight from libOSMesa (it exports every entry point),
# and the shaders in shaders/*.glsl are embedded into the library at build time.
target_compile_definitions(pba_render PRIVATE GL_GLEXT_PROTOTYPES)

file(GLOB pba_shader_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.glsl)
list(SORT pba_shader_files)
set(pba_embedded_cpp ${CMAKE_BINARY_DIR}/generated/render/embedded_shaders.cpp)
string(REPLACE ";" "|" pba_shader_arg "${pba_shader_files}")
add_custom_command(
  OUTPUT ${pba_embedded_cpp}
  COMMAND ${CMAKE_COMMAND} "-DSHADERS=${pba_shader_arg}" -DOUTPUT=${pba_embedded_cpp}
          -P ${CMAKE_SOURCE_DIR}/src/render/embed_shaders.cmake
  DEPENDS ${pba_shader_files} ${CMAKE_SOURCE_DIR}/src/render/embed_shaders.cmake
  COMMENT "Embedding shaders"
  VERBATIM)
target_sources(pba_render PRIVATE ${pba_embedded_cpp})
