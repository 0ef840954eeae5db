# The Python module `kpe`: the compiled part kpe._kpe (pybind11) and the
# package around it, assembled in build/python/kpe (PYTHONPATH=build/python)
# and installed into the platlib of the interpreter it was built for.
# Built for Debian's /usr/bin/python3 when it exists (a python3 earlier on
# PATH may lack NumPy), and only when pybind11 and the Python headers are
# found.
option(KPE_BUILD_PYTHON "Build the Python module kpe (needs pybind11-dev, python3-dev)" ON)
if(NOT KPE_BUILD_PYTHON)
  return()
endif()
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module kpe not built: needs pybind11 and the Python headers (apt-get install pybind11-dev python3-dev)")
  return()
endif()

set(KPE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "where the package kpe is assembled")
pybind11_add_module(kpe_python MODULE
  array_input.cpp
  catalog.cpp
  corpus.cpp
  decoder.cpp
  describe.cpp
  devices.cpp
  errors.cpp
  extract.cpp
  kpg.cpp
  module.cpp
  motion_input.cpp
)
target_link_libraries(kpe_python PRIVATE kpe_host kpe_host_kpg kpe_host_decode)
set_target_properties(kpe_python PROPERTIES OUTPUT_NAME _kpe LIBRARY_OUTPUT_DIRECTORY ${KPE_PYTHON_DIR}/kpe)

# The pure-Python parts, copied beside the compiled module.
set(KPE_PYTHON_FILES __init__.py __init__.pyi kpg.py kpg.pyi py.typed)
set(KPE_PYTHON_COPIES)
foreach(file IN LISTS KPE_PYTHON_FILES)
  add_custom_command(OUTPUT ${KPE_PYTHON_DIR}/kpe/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/kpe/${file} ${KPE_PYTHON_DIR}/kpe/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kpe/${file})
  list(APPEND KPE_PYTHON_COPIES ${KPE_PYTHON_DIR}/kpe/${file})
endforeach()
add_custom_target(kpe_python_package ALL DEPENDS ${KPE_PYTHON_COPIES})
add_dependencies(kpe_python kpe_python_package)

execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE KPE_PYTHON_PLATLIB OUTPUT_STRIP_TRAILING_WHITESPACE)
install(DIRECTORY ${KPE_PYTHON_DIR}/kpe DESTINATION ${KPE_PYTHON_PLATLIB} PATTERN __pycache__ EXCLUDE)
set(KPE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter kpe._kpe is built for")
