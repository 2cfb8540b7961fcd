# The Python module `reachcast` (pybind11): build/<preset>/python/reachcast/ holds the package, so
# PYTHONPATH=build/<preset>/python imports it; `cmake --install` puts it in the interpreter's
# site-packages path under the prefix (REACHCAST_PYTHON_INSTALL_DIR).

# The interpreter: the first python3 on the PATH that imports numpy (a pyenv or venv python3 in
# front of Debian's may lack it). -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE)
  include(${PROJECT_SOURCE_DIR}/cmake/python_with.cmake)
  reachcast_python_with(numpy with_numpy)
  if(with_numpy)
    set(Python3_EXECUTABLE "${with_numpy}" CACHE FILEPATH "Python of the reachcast module")
  endif()
endif()
if(DEFINED Python3_EXECUTABLE)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT DEFINED Python3_EXECUTABLE OR NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "reachcast: building without the Python module (needs a python3 with numpy, "
    "its headers and pybind11: Debian python3-numpy, python3-dev, pybind11-dev; "
    "run scripts/install-deps.sh and configure again, or -DREACHCAST_BUILD_PYTHON=OFF)")
  return()
endif()

pybind11_add_module(reachcast_python
  src/module.cpp
  src/core.cpp
  src/model.cpp
  src/io.cpp
  src/scene.cpp
  src/features.cpp
  src/learning.cpp
  src/prediction.cpp
  src/evaluation.cpp
  src/experiments.cpp)
set_target_properties(reachcast_python PROPERTIES OUTPUT_NAME _reachcast
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/reachcast)
target_compile_options(reachcast_python PRIVATE ${REACHCAST_WARNINGS})
target_compile_definitions(reachcast_python PRIVATE REACHCAST_VERSION="${PROJECT_VERSION}")
target_link_libraries(reachcast_python PRIVATE reachcast)
configure_file(reachcast/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/reachcast/__init__.py COPYONLY)

# Debian's python searches PREFIX/lib/python3.X/dist-packages (its sysconfig scheme adds local/);
# other interpreters PREFIX/lib/python3.X/site-packages.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; p = sysconfig.get_path('platlib', vars={'base': '/P', 'platbase': '/P'}); print(p.replace('/P/local/', '/P/')[3:])"
  OUTPUT_VARIABLE site_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
set(REACHCAST_PYTHON_INSTALL_DIR ${site_dir} CACHE STRING
  "Where `cmake --install` puts the Python package, relative to the prefix")
install(TARGETS reachcast_python LIBRARY DESTINATION ${REACHCAST_PYTHON_INSTALL_DIR}/reachcast)
install(FILES reachcast/__init__.py DESTINATION ${REACHCAST_PYTHON_INSTALL_DIR}/reachcast)
message(STATUS "reachcast: Python module for ${Python3_EXECUTABLE} ${Python3_VERSION} "
  "(build: ${CMAKE_CURRENT_BINARY_DIR}, install: <prefix>/${REACHCAST_PYTHON_INSTALL_DIR})")

set(REACHCAST_PYTHON_MODULE ON PARENT_SCOPE)

if(REACHCAST_BUILD_TESTS)
  # python/tests with pytest, one test per file; test_examples runs examples/python as scripts.
  foreach(file IN ITEMS model io features learning prediction online evaluation experiments examples)
    add_test(NAME Python.${file}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
        ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${file}.py
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Python.${file} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};REACHCAST_CLI=$<TARGET_FILE:reachcast_cli>;REACHCAST_SOURCE_DIR=${PROJECT_SOURCE_DIR};REACHCAST_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
  endforeach()
endif()
