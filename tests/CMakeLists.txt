# One GoogleTest executable per tests/test_*.cpp (one test file per header or concept), so a
# failing compile in one area does not hide the others. Registered with CTest by discovery.
find_package(GTest REQUIRED)
include(GoogleTest)
set(STICKSLIP_TEST_SOURCES
  test_answers.cpp
  test_autodiff.cpp
  test_basin.cpp
  test_basin_cli.cpp
  test_chart.cpp
  test_cli.cpp
  test_cli_hardening.cpp
  test_cli_reproduce.cpp
  test_config.cpp
  test_config_tables.cpp
  test_continuation.cpp
  test_coulomb.cpp
  test_coulomb_cli.cpp
  test_coulomb_limits.cpp
  test_coulomb_siconos.cpp
  test_cycle_accuracy.cpp
  test_cycle_curve.cpp
  test_cycle_convergence.cpp
  test_cycle_segments.cpp
  test_cycles_from_simulation.cpp
  test_hybrid_cycles.cpp
  test_condensation.cpp
  test_cyclic_solver.cpp
  test_golden.cpp
  test_hopf.cpp
  test_hopf_curve.cpp
  test_integrate.cpp
  test_integrate_attractor.cpp
  test_integrate_cli.cpp
  test_integrate_fused.cpp
  test_integrate_highorder.cpp
  test_linear.cpp
  test_lyapunov.cpp
  test_model.cpp
  test_model_cache.cpp
  test_model_compiled.cpp
  test_model_file.cpp
  test_forced_responses.cpp
  test_model_file_contacts.cpp
  test_model_file_limits.cpp
  test_models.cpp
  test_periodic.cpp
  test_periodic_belt.cpp
  test_periodic_bifurcations.cpp
  test_periodic_cli.cpp
  test_properties.cpp
  test_robustness.cpp
  test_simulate_request.cpp
  test_staged.cpp
)
# Files that join another test's executable (one executable per area; a file stays under 500
# lines): test_X_*.cpp named here link into test_X.
set(STICKSLIP_TEST_PARTS_test_basin test_basin_records.cpp)
set(STICKSLIP_TEST_PARTS_test_cycle_segments test_cycle_segments_branches.cpp)
foreach(src ${STICKSLIP_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(NOT STICKSLIP_HEAVY_TESTS AND (name STREQUAL "test_cycle_convergence" OR
                                    name STREQUAL "test_cycle_segments"))
    continue()
  endif()
  if(NOT STICKSLIP_COMPILED_TESTS AND name STREQUAL "test_model_compiled")
    continue()
  endif()
  if(NOT STICKSLIP_ANSWER_TESTS AND name STREQUAL "test_answers")
    continue()
  endif()
  add_executable(${name} ${src} ${STICKSLIP_TEST_PARTS_${name}})
  target_link_libraries(${name} PRIVATE stickslip::stickslip GTest::gtest_main fmt::fmt)
  target_compile_options(${name} PRIVATE ${STICKSLIP_WARNINGS})
  if(STICKSLIP_QUICK_CALLERS)
    target_compile_options(${name} PRIVATE -O0)
  elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
    # -O1: a test's time is in the library it calls (-O3), its own code is set-up and checks;
    # a third less compile time than -O3, the same IEEE arithmetic (no fast-math, no FMA
    # contraction on x86-64), so every value is the one -O3 gives (docs/decisions.md).
    target_compile_options(${name} PRIVATE -O1)
  endif()
  # One precompiled header for every test (gtest, Eigen, fmt, json and the most included
  # headers of the library): built with the first test, reused by the others.
  if(NOT _stickslip_test_pch)
    set(_stickslip_test_pch ${name})
    target_precompile_headers(${name} PRIVATE
      <gtest/gtest.h> <Eigen/Dense> <fmt/format.h> <nlohmann/json.hpp>
      <algorithm> <array> <cmath> <complex> <filesystem> <fstream> <functional> <map> <memory>
      <numbers> <sstream> <string> <vector>
      "${PROJECT_SOURCE_DIR}/include/stickslip/linear/analysis.hpp"
      "${PROJECT_SOURCE_DIR}/include/stickslip/integrate/attractor.hpp"
      "${PROJECT_SOURCE_DIR}/include/stickslip/bifurcation/cycles.hpp"
      "${PROJECT_SOURCE_DIR}/include/stickslip/bifurcation/hopf.hpp"
      "${PROJECT_SOURCE_DIR}/include/stickslip/model/registry.hpp")
  else()
    target_precompile_headers(${name} REUSE_FROM ${_stickslip_test_pch})
  endif()
  target_compile_definitions(${name} PRIVATE
    STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STICKSLIP_CLI="$<TARGET_FILE:stickslip_cli>"
    STICKSLIP_PYTHON="${STICKSLIP_PYTHON}")
  # Label "reproduce": tests that run `stickslip reproduce` several times, each a minute in the
  # sanitized build, which skips them (tools/ci.sh; configs.cmake keeps one reproduce run there).
  # Label "heavy": long numerical convergence studies (minutes in the sanitized build, which skips
  # them too; their code paths run there through other tests).
  set(labels "")
  if(name STREQUAL "test_cli_reproduce")
    set(labels LABELS reproduce)
  elseif(name STREQUAL "test_cycle_convergence" OR name STREQUAL "test_cycle_segments")
    set(labels LABELS heavy)
  elseif(name STREQUAL "test_properties" OR name STREQUAL "test_periodic_belt")
    # The longest in the sanitized build (10-40 s): started first (configs.cmake: COST).
    set(labels COST 20)
  elseif(name STREQUAL "test_answers")
    # Label "answers": results against stored answer files (tests/answers/); the numbers are the
    # normal build's to check, the sanitized run skips them (tools/ci.sh).
    set(labels LABELS answers)
  elseif(name STREQUAL "test_model_compiled")
    # Label "compiled": each test compiles a model file's C++ (about 20 s; the sanitized run
    # skips them, tools/ci.sh); the lock keeps two from compiling the same model at once.
    set(labels LABELS compiled RESOURCE_LOCK model_cache)
  endif()
  # Compiled model files go to the build's own cache, not the user's (models/compiled_model.hpp).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${labels}
                       ENVIRONMENT "STICKSLIP_CACHE_DIR=${PROJECT_BINARY_DIR}/model-cache")
endforeach()
# The MPI cases of test_basin_cli.cpp run mpirun (as tests/basin_cli.cmake does).
if(TARGET test_basin_cli AND STICKSLIP_HAVE_MPI)
  target_compile_definitions(test_basin_cli PRIVATE STICKSLIP_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# Extra CMake for tests that need more (CLI answer files, Python, the installed package).
file(GLOB STICKSLIP_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${STICKSLIP_TEST_CMAKE})
  include(${f})
endforeach()
