# Build-time GLSL -> SPIR-V -> C++ embedding, so no shader file is needed at
# run time.
#
#   kpe_add_spirv_library(<target> NAMESPACE <ns> SOURCES a.comp b.comp ...
#                         [VARIANTS "<suffix> [DEFINE[=VALUE] ...]" ...]
#                         [TARGET_ENV vulkan1.1]
#                         [INCLUDE_DIRS dir ...] [DEPENDS file-or-target ...])
#
# (`kpe_add_spirv_library(TARGET <target> ...)` is accepted too.)
#
# Each source is compiled with glslangValidator for TARGET_ENV (default
# vulkan1.1; spirv-val, when SPIRV_VAL is set, checks against the same
# environment) and embedded as a uint32_t array. The static library <target>
# gets a generated header "<target>.h" on its include path declaring, per
# shader, `std::span<const uint32_t> kpe::shaders::<ns>::<stem>()`.
#
# VARIANTS compiles every source once per entry (a shader permutation, as
# google/uVkCompute's uvkc_glsl_shader_permutation): the first word is the
# suffix of the embedded name, the rest are preprocessor defines, e.g.
#   VARIANTS "int32" "int64 KP_STORE_INT64"
# turns kp_extract_paper.comp into kp_extract_paper_int32() and
# kp_extract_paper_int64(), the latter compiled with -DKP_STORE_INT64.
#
# Sources may be OUTPUTs of add_custom_command (generated in the binary dir):
# pass them by absolute path. Relative paths are taken from the current
# source dir. Included files are tracked through glslang's depfile; DEPENDS
# adds further files or targets (e.g. the generator of a generated source).

set(KPE_EMBED_SPIRV_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/KpeEmbedSpirv.cmake")

function(kpe_add_spirv_library)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "TARGET;NAMESPACE;TARGET_ENV"
                        "SOURCES;VARIANTS;INCLUDE_DIRS;DEPENDS")
  set(target "${ARG_TARGET}")
  if(NOT target)
    list(POP_FRONT ARG_UNPARSED_ARGUMENTS target)
  endif()
  if(NOT target OR ARG_UNPARSED_ARGUMENTS OR NOT ARG_SOURCES OR NOT ARG_NAMESPACE)
    message(FATAL_ERROR "kpe_add_spirv_library(<target> NAMESPACE <ns> SOURCES ... [VARIANTS ...] "
                        "[TARGET_ENV ...] [INCLUDE_DIRS ...] [DEPENDS ...])")
  endif()
  _kpe_check_identifier("${ARG_NAMESPACE}" "kpe_add_spirv_library(${target}): NAMESPACE")
  set(env "${ARG_TARGET_ENV}")
  if(NOT env)
    set(env vulkan1.1)
  endif()
  # No VARIANTS: one compilation without defines or suffix.
  set(variants "${ARG_VARIANTS}")
  if(NOT variants)
    set(variants "<none>")
  endif()

  set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/${target}")
  file(MAKE_DIRECTORY "${gen_dir}")
  set(include_flags "")
  foreach(dir IN LISTS ARG_INCLUDE_DIRS)
    get_filename_component(dir "${dir}" ABSOLUTE)
    list(APPEND include_flags "-I${dir}")
  endforeach()

  set(cpp_files "")
  set(names "")
  foreach(source IN LISTS ARG_SOURCES)
    get_filename_component(source "${source}" ABSOLUTE)
    get_filename_component(stem "${source}" NAME_WE)
    foreach(variant IN LISTS variants)
      set(name "${stem}")
      set(define_flags "")
      if(NOT variant STREQUAL "<none>")
        separate_arguments(words UNIX_COMMAND "${variant}")
        list(POP_FRONT words suffix)
        set(name "${stem}_${suffix}")
        foreach(define IN LISTS words)
          list(APPEND define_flags "-D${define}")
        endforeach()
      endif()
      _kpe_check_identifier("${name}" "shader ${source}: name")
      if(name IN_LIST names)
        message(FATAL_ERROR "shader ${source}: another shader in the library is also named '${name}'")
      endif()
      list(APPEND names "${name}")
      _kpe_add_spirv_command("${source}" "${name}" "${gen_dir}" "${env}" "${define_flags}"
                             "${include_flags}" "${ARG_NAMESPACE}" "${ARG_DEPENDS}")
      list(APPEND cpp_files "${gen_dir}/${name}.spv.cpp")
    endforeach()
  endforeach()

  _kpe_write_shader_header("${gen_dir}/include/${target}.h" "${ARG_NAMESPACE}" "${names}")
  add_library(${target} STATIC ${cpp_files} "${gen_dir}/include/${target}.h")
  target_include_directories(${target} PUBLIC "${gen_dir}/include")
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

# Names become C++ identifiers (functions, namespaces).
function(_kpe_check_identifier name what)
  if(NOT name MATCHES "^[A-Za-z_][A-Za-z0-9_]*$")
    message(FATAL_ERROR "${what} '${name}' is not a C++ identifier")
  endif()
endfunction()

# One command compiles, validates and embeds. The .spv is listed first among
# the OUTPUTs because glslang's depfile names it; the embedding script deletes
# it when validation fails, so the next build retries.
function(_kpe_add_spirv_command source name gen_dir env define_flags include_flags namespace depends)
  set(spv "${gen_dir}/${name}.spv")
  set(cpp "${gen_dir}/${name}.spv.cpp")
  file(RELATIVE_PATH shown "${PROJECT_SOURCE_DIR}" "${source}")
  string(REPLACE ";" " " defines_shown "${define_flags}")
  add_custom_command(
    OUTPUT "${spv}" "${cpp}"
    COMMAND "${GLSLANG_VALIDATOR}" -V --target-env ${env} ${define_flags} ${include_flags}
            --depfile "${spv}.d" -o "${spv}" "${source}"
    COMMAND "${CMAKE_COMMAND}" -DSPV=${spv} -DOUT=${cpp} -DNAME=${name} -DNAMESPACE=${namespace}
            -DSOURCE=${shown} -DDEFINES=${defines_shown} -DTARGET_ENV=${env}
            -DSPIRV_VAL=${SPIRV_VAL} -P "${KPE_EMBED_SPIRV_SCRIPT}"
    MAIN_DEPENDENCY "${source}"
    DEPENDS "${KPE_EMBED_SPIRV_SCRIPT}" ${depends}
    DEPFILE "${spv}.d"
    COMMENT "SPIR-V ${name} (${shown} ${defines_shown})"
    VERBATIM)
endfunction()

function(_kpe_write_shader_header path namespace names)
  set(decls "")
  foreach(name IN LISTS names)
    string(APPEND decls "std::span<const uint32_t> ${name}();\n")
  endforeach()
  file(CONFIGURE OUTPUT "${path}" @ONLY CONTENT
"// Generated by kpe_add_spirv_library; do not edit.
#pragma once

#include <cstdint>
#include <span>

namespace kpe::shaders::@namespace@ {

@decls@
}  // namespace kpe::shaders::@namespace@
")
endfunction()
