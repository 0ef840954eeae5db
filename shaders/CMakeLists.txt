# Shader libraries: GLSL compiled to SPIR-V at build time and embedded in C++
# (see cmake/KpeShaders.cmake), one folder and one C++ namespace per library.
include(${PROJECT_SOURCE_DIR}/cmake/KpeShaders.cmake)
add_subdirectory(kp)
add_subdirectory(decode)
