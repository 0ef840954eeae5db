# Extraction kernels: one per profile and class-store width, generated from
# the engine catalog.
add_executable(kp_shader_gen kp_shader_gen.cpp)
target_link_libraries(kp_shader_gen PRIVATE kpe_engine)

set(kp_extract_sources "")
foreach(profile paper official)
  foreach(store int32 int64)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/kp_extract_${profile}_${store}.comp)
    add_custom_command(OUTPUT ${out}
                       COMMAND kp_shader_gen ${profile} ${store} ${out}
                       DEPENDS kp_shader_gen
                       COMMENT "Generating kp_extract_${profile}_${store}.comp")
    list(APPEND kp_extract_sources ${out})
  endforeach()
endforeach()
kpe_add_spirv_library(kpe_kp_shaders
                      SOURCES ${kp_extract_sources}
                      INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kp_extract_common.glsl)
