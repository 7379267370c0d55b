# `import otaform` (python/otaform/): the package's Python part and its C++ core _otaform
# (otaform_module.cc), built with pybind11 and numpy from Debian's packages (pybind11-dev,
# python3-dev, python3-numpy; tools/setup.sh installs them). Where they are missing the module is
# left out and said so. The package is assembled in build/python/otaform: PYTHONPATH=build/python,
# or pip install from the checkout (pyproject.toml, docs/python.md).
set(PYBIND11_FINDPYTHON ON)
# Debian's Python, for which tools/setup.sh installs numpy, scipy and pytest, unless one is named
# (-DPython3_EXECUTABLE=...): a python3 of pyenv or conda first on the PATH would not have them.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "otaform: no Python 3 development files or pybind11: the Python module is not "
                 "built (apt-get install python3-dev pybind11-dev python3-numpy)")
  return()
endif()

# The libraries the module links are static: in a shared module their code must be position
# independent.
set_target_properties(otaform_core otaform_config otaform_output otaform_sim otaform_analysis
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)
# NO_EXTRAS: no link-time optimisation (the libraries are not built for it) or stripping.
pybind11_add_module(_otaform NO_EXTRAS otaform_module.cc)
target_link_libraries(_otaform PRIVATE otaform::sim otaform::analysis otaform::config
                                       otaform::output otaform::core otaform_warnings)
target_include_directories(_otaform PRIVATE ${PROJECT_SOURCE_DIR})
set(otaform_python_dir ${CMAKE_BINARY_DIR}/python/otaform)
set_target_properties(_otaform PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${otaform_python_dir})
add_custom_command(TARGET _otaform POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/otaform/__init__.py
          ${otaform_python_dir}/__init__.py
  COMMENT "the otaform Python package in ${otaform_python_dir}")

if(OTAFORM_BUILD_TESTS)
  # pytest (python3-pytest; scipy and matplotlib for H_k and the example's figure): the module
  # against `otaform sim`, analyze and sweep, and the example script (python/tests/).
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                               ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;OTAFORM_BIN=${CMAKE_BINARY_DIR}/bin;OTAFORM_SOURCE=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
endif()
