# cmake -DSPV=x.spv -DOUT=x.spv.cpp -DNAME=x -DNAMESPACE=ns -DSOURCE=path/x.comp
#       -DTARGET_ENV=vulkan1.1 [-DDEFINES="-DA -DB=1"] [-DSPIRV_VAL=spirv-val]
#       -P KpeEmbedSpirv.cmake
# Validates SPV with spirv-val (when given) for TARGET_ENV and writes its
# SPIR-V words as a C++ array returned by kpe::shaders::NAMESPACE::NAME().
if(SPIRV_VAL)
  execute_process(COMMAND "${SPIRV_VAL}" --target-env ${TARGET_ENV} "${SPV}" RESULT_VARIABLE invalid)
  if(invalid)
    # A valid-looking .spv left behind would count as up to date.
    file(REMOVE "${SPV}")
    message(FATAL_ERROR "${SOURCE}: spirv-val rejected the compiled SPIR-V")
  endif()
endif()
file(READ "${SPV}" hex HEX)
string(LENGTH "${hex}" length)
math(EXPR remainder "${length} % 8")
if(length EQUAL 0 OR NOT remainder EQUAL 0)
  message(FATAL_ERROR "${SPV}: not a SPIR-V module (size is not a positive multiple of 4 bytes)")
endif()
# SPIR-V files are little-endian words: bytes b0 b1 b2 b3 -> 0xb3b2b1b0.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," words "${hex}")
# Eight words a line (CMake regexes have no {n} repetition).
set(word "0x[0-9a-f]+u,")
string(REGEX REPLACE "(${word}${word}${word}${word}${word}${word}${word}${word})" "\\1\n"
       words "${words}")
file(WRITE "${OUT}"
"// Generated from ${SOURCE} ${DEFINES} by kpe_add_spirv_library; do not edit.
#include <cstdint>
#include <span>

namespace kpe::shaders::${NAMESPACE} {
namespace {
const uint32_t kWords[] = {
${words}
};
}  // namespace

std::span<const uint32_t> ${NAME}() { return kWords; }

}  // namespace kpe::shaders::${NAMESPACE}
")
