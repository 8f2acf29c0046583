# The Python package `stickslip`: the compiled module stickslip._core (pybind11) plus the pure
# Python files of python/stickslip/. Both are placed in ${PROJECT_BINARY_DIR}/python/stickslip, so
#     PYTHONPATH=<build>/python /usr/bin/python3 -c "import stickslip"
# works right after `cmake --build` (the .py files are copied on every build, never edited there).
#
# pybind11 (Debian pybind11-dev, python3-pybind11; python3-dev for Python.h) and numpy
# (python3-numpy): the bindings and the zero-copy arrays of the results. The interpreter is ${STICKSLIP_PYTHON} (Debian's /usr/bin/python3,
# the one with numpy); pybind11's FindPython must not pick another one from PATH.
set(Python_EXECUTABLE "${STICKSLIP_PYTHON}")
set(Python3_EXECUTABLE "${STICKSLIP_PYTHON}")
set(PYTHON_EXECUTABLE "${STICKSLIP_PYTHON}")
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

set(STICKSLIP_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/stickslip)

# One binding file per area (bind_*.cpp, each self-registering; see src/bindings.hpp).
set(STICKSLIP_PY_SOURCES
  src/bind_analyze.cpp
  src/bind_basin.cpp
  src/bind_chart.cpp
  src/bind_cycles.cpp
  src/bind_eigen.cpp
  src/bind_hopf.cpp
  src/bind_cycle_curve.cpp
  src/bind_hopf_curve.cpp
  src/bind_model.cpp
  src/bind_parameters.cpp
  src/bind_simulate.cpp
  src/bind_sweep.cpp
  src/module.cpp
  src/request_binding.cpp
)
# NO_EXTRAS: no link-time optimisation (it triples the link time on CI); the module is a thin
# layer and the work runs in libstickslip, compiled with the project's flags.
pybind11_add_module(stickslip_python MODULE NO_EXTRAS ${STICKSLIP_PY_SOURCES})
# One precompiled header for the bindings: pybind11 is most of each file's compile time.
target_precompile_headers(stickslip_python PRIVATE
  <pybind11/pybind11.h> <pybind11/numpy.h> <pybind11/stl.h> <pybind11/complex.h>
  <nlohmann/json.hpp> <fmt/format.h> <Eigen/Core>)
set_target_properties(stickslip_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${STICKSLIP_PYTHON_PACKAGE_DIR})
target_link_libraries(stickslip_python PRIVATE stickslip::stickslip fmt::fmt)
target_compile_options(stickslip_python PRIVATE ${STICKSLIP_WARNINGS})

# The pure Python modules (including the plotting module stickslip/plot.py when it exists),
# copied next to the compiled module at build time.
file(GLOB STICKSLIP_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stickslip/*.py)
set(STICKSLIP_PY_COPIES "")
foreach(f ${STICKSLIP_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${STICKSLIP_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${STICKSLIP_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${f} COMMENT "python package: ${name}" VERBATIM)
  list(APPEND STICKSLIP_PY_COPIES ${STICKSLIP_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(stickslip_python_files ALL DEPENDS ${STICKSLIP_PY_COPIES})
add_dependencies(stickslip_python stickslip_python_files)

# `cmake --install`: the package goes to <prefix>/${STICKSLIP_PYTHON_INSTALL_DIR}/stickslip.
set(STICKSLIP_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Install folder of the Python package, relative to the prefix")
install(TARGETS stickslip_python LIBRARY DESTINATION ${STICKSLIP_PYTHON_INSTALL_DIR}/stickslip
        COMPONENT python)
install(FILES ${STICKSLIP_PY_FILES} DESTINATION ${STICKSLIP_PYTHON_INSTALL_DIR}/stickslip
        COMPONENT python)

# pytest suite: one CTest test per python/tests/test_*.py, against the built package and CLI.
if(STICKSLIP_BUILD_TESTS)
  file(GLOB STICKSLIP_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${STICKSLIP_PYTESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${STICKSLIP_PYTHON} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set(env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
            "STICKSLIP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
            "STICKSLIP_CACHE_DIR=${PROJECT_BINARY_DIR}/model-cache")
    if(TARGET stickslip_cli)
      list(APPEND env "STICKSLIP_CLI=$<TARGET_FILE:stickslip_cli>")
    endif()
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120 COST 10)
    if(name STREQUAL "test_model_file")  # compiles a model file (tests/CMakeLists.txt, "compiled")
      set_tests_properties(python_${name} PROPERTIES RESOURCE_LOCK model_cache LABELS compiled)
    endif()
  endforeach()
  # The notebooks of examples/notebooks, each run in a fresh kernel (tests/run_notebook.py; they
  # assert their own results).
  file(GLOB STICKSLIP_NOTEBOOKS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/notebooks/*.ipynb)
  foreach(nb ${STICKSLIP_NOTEBOOKS})
    get_filename_component(name ${nb} NAME_WE)
    add_test(NAME notebook_${name} COMMAND ${STICKSLIP_PYTHON} ${PROJECT_SOURCE_DIR}/tests/run_notebook.py ${nb})
    set_tests_properties(notebook_${name} PROPERTIES TIMEOUT 600 COST 10 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
  endforeach()
  # `pip install .` (pyproject.toml, setup.py) into a temporary virtual environment, the module
  # built in this build folder.
  add_test(NAME python_pip_install
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/pip_install.sh ${STICKSLIP_PYTHON} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip_install)
  set_tests_properties(python_pip_install PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()
