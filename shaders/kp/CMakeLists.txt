# Extraction kernels: one source per profile, generated from the engine
# catalog, compiled once per class-store width (int64 stores two class words
# at a time, for devices with shaderInt64).
add_executable(kp_shader_gen kp_shader_gen.cpp)
target_link_libraries(kp_shader_gen PRIVATE kpe_engine_motion_kp)

set(kp_extract_sources "")
foreach(profile paper official)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/kp_extract_${profile}.comp)
  add_custom_command(OUTPUT ${out}
                     COMMAND kp_shader_gen ${profile} ${out}
                     DEPENDS kp_shader_gen
                     COMMENT "Generating kp_extract_${profile}.comp")
  list(APPEND kp_extract_sources ${out})
endforeach()
kpe_add_spirv_library(kpe_kp_shaders NAMESPACE kp
                      SOURCES ${kp_extract_sources}
                      VARIANTS "int32" "int64 KP_STORE_INT64"
                      INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kp_extract_common.glsl
                              ${CMAKE_CURRENT_SOURCE_DIR}/kp_extract_layout.h)
