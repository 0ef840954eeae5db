# The Python module `kpe`: the compiled part kpe._kpe (pybind11) and the
# package around it, assembled in build/python/kpe (PYTHONPATH=build/python)
# and installed by `cmake --install` below the install prefix (see
# KPE_PYTHON_INSTALL_DIR). Built only when pybind11 and the Python headers are
# found, for the interpreter given as -DPython3_EXECUTABLE (setup.py passes
# the one running `pip install`), else an active virtual environment's, else
# Debian's /usr/bin/python3 when it exists (a python3 earlier on PATH, such as
# a pyenv shim, may lack NumPy and pytest), else the first python3 found.
option(KPE_BUILD_PYTHON "Build the Python module kpe (needs pybind11-dev, python3-dev)" ON)
if(NOT KPE_BUILD_PYTHON)
  return()
endif()
if(NOT Python3_EXECUTABLE AND NOT DEFINED ENV{VIRTUAL_ENV} AND EXISTS /usr/bin/python3)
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
  encoder.cpp
  devices.cpp
  find.cpp
  errors.cpp
  extract.cpp
  joint_space.cpp
  joint_space_model.cpp
  kpg.cpp
  module.cpp
  motion_input.cpp
  view.cpp
)
target_link_libraries(kpe_python PRIVATE kpe_host_extract kpe_host_kpg kpe_host_describe kpe_host_find kpe_host_decode kpe_host_encode kpe_host_joint kpe_engine_joint kpe_host_view)
set_target_properties(kpe_python PROPERTIES OUTPUT_NAME _kpe LIBRARY_OUTPUT_DIRECTORY ${KPE_PYTHON_DIR}/kpe)

# The pure-Python parts, copied beside the compiled module.
set(KPE_PYTHON_FILES __init__.py __init__.pyi __main__.py kpg.py kpg.pyi py.typed)
set(KPE_PYTHON_COPIES)
foreach(file IN LISTS KPE_PYTHON_FILES)
  add_custom_command(OUTPUT ${KPE_PYTHON_DIR}/kpe/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/kpe/${file} ${KPE_PYTHON_DIR}/kpe/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kpe/${file})
  list(APPEND KPE_PYTHON_COPIES ${KPE_PYTHON_DIR}/kpe/${file})
endforeach()
add_custom_target(kpe_python_package ALL DEPENDS ${KPE_PYTHON_COPIES})
add_dependencies(kpe_python kpe_python_package)

# The interpreter's platlib taken below the prefix it implies: its last three
# parts (lib/python3.11/dist-packages for Debian's python3, whose platlib is
# /usr/local/lib/python3.11/dist-packages: the default prefix /usr/local puts
# the package where it looks; lib/python3.11/site-packages for a venv's).
# Relative, so that `cmake --install --prefix P` and DESTDIR move it with
# bin/kpe.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import pathlib, sysconfig; print(*pathlib.PurePath(sysconfig.get_path('platlib')).parts[-3:], sep='/')"
  OUTPUT_VARIABLE KPE_PYTHON_PLATLIB_TAIL OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(KPE_PYTHON_INSTALL_DIR ${KPE_PYTHON_PLATLIB_TAIL} CACHE STRING
  "where `cmake --install` puts the package kpe (relative: below the install prefix)")
install(DIRECTORY ${KPE_PYTHON_DIR}/kpe DESTINATION ${KPE_PYTHON_INSTALL_DIR} PATTERN __pycache__ EXCLUDE)
set(KPE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter kpe._kpe is built for")
