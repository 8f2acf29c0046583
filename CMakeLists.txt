# stickslip: stability and bifurcation analysis of friction-induced vibration
# (belt oscillator with LuGre friction and the Stribeck effect).
cmake_minimum_required(VERSION 3.25)
project(stickslip VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Stability and bifurcation analysis of friction-induced vibration")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STICKSLIP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STICKSLIP_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(STICKSLIP_BUILD_APPS "Build the stickslip command-line tool" ON)
option(STICKSLIP_BUILD_PYTHON "Build the Python package stickslip (pybind11, numpy)" ON)
option(STICKSLIP_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; tools/ci.sh)" OFF)
# The sanitized CI build (tools/ci.sh) turns these on for its 30-minute budget: the run-time-size
# model translation units (each instantiates every algorithm; 60 s each with the sanitizers at
# -O1, 25 s at -O0) and the forced belt's (few sanitized tests run them) at -O0, the tests at -O0 (a third of that build's time; what they run is the
# library's code; the CLI commands stay at -O1: reproduce computes in cmd_reproduce.cpp and took
# 163 s instead of 65 at -O0), and no binaries for the tests it does not run (label "heavy").
option(STICKSLIP_QUICK_MODEL_TUS "Compile src/models/chain_*.cpp, belt_harmonic_*.cpp and the file models at -O0" OFF)
option(STICKSLIP_QUICK_CALLERS "Compile the tests and the CLI commands at -O0 (their run time is in the library)" OFF)
option(STICKSLIP_HEAVY_TESTS "Build the tests labelled heavy (tests/test_cycle_convergence.cpp)" ON)
# The compiled backend's tests compile model files at run time (20-40 s each): the sanitized CI
# run neither builds nor runs them (label "compiled").
# Open MPI (Debian's openmpi-bin, libopenmpi-dev): `mpirun -n K stickslip basin|map` splits the
# work over processes (apps/stickslip/distributed.cpp). Without it the commands use threads and
# refuse to run as several processes.
option(STICKSLIP_MPI "Distribute basin and map over MPI processes (Open MPI)" ON)
option(STICKSLIP_COMPILED_TESTS "Build tests/test_model_compiled.cpp (label compiled)" ON)
# Results against stored answer files (tests/answers/, label "answers"): the normal build's
# arithmetic is the one to check; the sanitized CI build neither builds nor runs them.
option(STICKSLIP_ANSWER_TESTS "Build tests/test_answers.cpp and the config answer comparisons" ON)

# Every script and test uses Debian's interpreter: it is the one that has python3-numpy,
# python3-matplotlib and python3-pytest. The python3 first on PATH may be another one.
set(STICKSLIP_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter with numpy and matplotlib")

# --- dependencies (all Debian packages; see tools/setup.sh) -------------------------------
# Eigen 3.4: fixed-size linear algebra, eigenvalues (EigenSolver), LU and QR. The forward-mode
# automatic differentiation that derives every Jacobian from the one templated vector field is
# core/autodiff.hpp's own nesting dual numbers (docs/numerics.md says why not Eigen's
# AutoDiffScalar). PUBLIC: the public headers are templates on Eigen types.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Boost (headers only): toms748 bracketed root refinement for Hopf points. PUBLIC because the
# header-only templates that refine roots include it.
find_package(Boost 1.74 REQUIRED)
# fmt: shortest round-trip formatting of doubles in CSV/JSON writers and the messages of errors.
# PUBLIC: the templated algorithm headers a model of one's own instantiates (model/model_impl.hpp,
# integrate/integrate_impl.hpp, linear/liu.hpp, ...) format their messages with it.
find_package(fmt REQUIRED)
# nlohmann-json: the JSON summaries (a public contract, docs/json.md). PUBLIC: io/output.hpp,
# io/integrate_json.hpp and integrate/basin.hpp return nlohmann::json objects.
find_package(nlohmann_json 3.10 REQUIRED)
# toml++: config files with file/line diagnostics. PRIVATE to the library.
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)
# Siconos numerics: the LCP solvers of the contact modes (its headers at build time; the library
# is loaded at run time, see src/CMakeLists.txt). Its package file sets CMAKE_CXX_STANDARD to 11 in the caller's scope; the
# function keeps that out of ours (the imported target Siconos::numerics is visible all the same).
include(cmake/siconos.cmake)
stickslip_find_siconos()

set(STICKSLIP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# libFuzzer needs clang; the sanitizers come with CMAKE_CXX_FLAGS (tools/ci.sh), the coverage
# instrumentation of the code the harnesses reach is added in fuzz/CMakeLists.txt.
if(STICKSLIP_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "STICKSLIP_FUZZ needs clang (libFuzzer)")
endif()

add_subdirectory(src)
if(STICKSLIP_BUILD_APPS)
  add_subdirectory(apps/stickslip)
endif()
if(STICKSLIP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(STICKSLIP_BUILD_APPS)
    add_subdirectory(fuzz)  # the harnesses' regression inputs run in the test suite
  endif()
endif()
if(STICKSLIP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(STICKSLIP_BUILD_PYTHON)
  add_subdirectory(python)  # after apps and tests: its pytest tests run the CLI
endif()
add_subdirectory(docs)  # the reference site, target docs (after python: autodoc imports the module)

# What a user runs: the library, the CLI and the Python package. tools/setup.sh (the README's first
# command) builds this target only, so a new user waits for no test, benchmark or fuzzer (a third
# of the whole build); tools/ci.sh builds everything after it.
add_custom_target(stickslip_user)
foreach(_user_target stickslip stickslip_cli stickslip_python stickslip_python_files)
  if(TARGET ${_user_target})
    add_dependencies(stickslip_user ${_user_target})
  endif()
endforeach()

# --- the installed CMake package (docs/cpp_package.md) -------------------------------------
# cmake --install installs the headers (with the generated version.hpp), the library with the
# exported target stickslip::stickslip, stickslipConfig.cmake and stickslipConfigVersion.cmake,
# so that other projects can `find_package(stickslip)`. (src/CMakeLists.txt adds the target to the
# export set.)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/stickslip DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/stickslip/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stickslip)
set(STICKSLIP_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/stickslip)
install(EXPORT stickslipTargets NAMESPACE stickslip:: DESTINATION ${STICKSLIP_CMAKE_INSTALL_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/stickslipConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/stickslipConfig.cmake
                              INSTALL_DESTINATION ${STICKSLIP_CMAKE_INSTALL_DIR})
# 0.x: minor versions may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stickslipConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/stickslipConfig.cmake
              ${PROJECT_BINARY_DIR}/stickslipConfigVersion.cmake
        DESTINATION ${STICKSLIP_CMAKE_INSTALL_DIR})
if(TARGET stickslip_cli)
  install(TARGETS stickslip_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
