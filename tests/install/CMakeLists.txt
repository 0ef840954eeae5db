# The installs a user makes, run from outside the checkout (pytest under the
# interpreter the module is built for; label `install`, `ctest -L install`):
# install.cmake_install, `cmake --install` of this build (bin/kpe, its help
# text, the module below the prefix); install.pip_venv, `pip install
# --no-build-isolation` of the checkout into a fresh venv, a whole build of
# kpe and kpe_python (ccache makes a rebuild cheap): alone (RUN_SERIAL), with
# a timeout for a cold build on two loaded cores.
if(NOT TARGET kpe_python OR KPE_NO_PYTEST)
  return()
endif()
foreach(name cmake_install pip_venv)
  add_test(NAME install.${name}
    COMMAND ${KPE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_install.py::test_${name})
  set_tests_properties(install.${name} PROPERTIES LABELS install ENVIRONMENT
    "PYTHONDONTWRITEBYTECODE=1;KPE_SOURCE_DIR=${PROJECT_SOURCE_DIR};KPE_BUILD_DIR_UNDER_TEST=${CMAKE_BINARY_DIR};KPE_PYTHON_INSTALL_DIR=${KPE_PYTHON_INSTALL_DIR};KPE_PIP_BUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}/pip-build;KPE_VERSION=${PROJECT_VERSION};CMAKE_COMMAND=${CMAKE_COMMAND}")
endforeach()
set_tests_properties(install.cmake_install PROPERTIES TIMEOUT 300)
set_tests_properties(install.pip_venv PROPERTIES TIMEOUT 3600 RUN_SERIAL TRUE)
