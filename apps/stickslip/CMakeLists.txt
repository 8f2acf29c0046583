# The command-line tool. main.cpp only dispatches; each subcommand lives in cmd_<name>.cpp and
# registers itself through commands.hpp. Everything but main.cpp is an OBJECT library, so that the
# fuzz harness (fuzz/fuzz_cli.cpp) links the same commands; objects, not a static library, because
# the commands register themselves from static initialisers that a linker would drop.
find_package(CLI11 REQUIRED)  # command line parsing, --help (PRIVATE to the tool)
set(STICKSLIP_CLI_SOURCES
  cmd_analyze.cpp
  cmd_basin.cpp
  cmd_chart.cpp
  cmd_cycle_curve.cpp
  cmd_cycles.cpp
  cmd_eigen.cpp
  cmd_hopf.cpp
  cmd_hopf_curve.cpp
  cmd_map.cpp
  cmd_models.cpp
  cmd_reproduce.cpp
  cmd_simulate.cpp
  cmd_sweep.cpp
  commands.cpp
  distributed.cpp
  staging.cpp
)
add_library(stickslip_cli_commands OBJECT ${STICKSLIP_CLI_SOURCES})
target_link_libraries(stickslip_cli_commands PUBLIC stickslip::stickslip CLI11::CLI11 fmt::fmt
                      Threads::Threads)
target_include_directories(stickslip_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# One precompiled header for the commands: CLI11 (header-only in Debian's 2.1), nlohmann-json, fmt
# and the result headers are most of each command's compile time (18 s a file without it).
target_precompile_headers(stickslip_cli_commands PRIVATE
  <CLI/CLI.hpp> <nlohmann/json.hpp> <fmt/format.h> <Eigen/Core>
  "${PROJECT_SOURCE_DIR}/include/stickslip/io/results_json.hpp"
  "${PROJECT_SOURCE_DIR}/include/stickslip/io/integrate_json.hpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/commands.hpp")
# MPI (its C API, through CMake's CXX component; top-level option STICKSLIP_MPI): only
# distributed.cpp calls it.
if(STICKSLIP_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    target_link_libraries(stickslip_cli_commands PUBLIC MPI::MPI_CXX)
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/distributed.cpp PROPERTIES
                                COMPILE_DEFINITIONS STICKSLIP_HAVE_MPI SKIP_PRECOMPILE_HEADERS ON)
    set(STICKSLIP_HAVE_MPI ON CACHE INTERNAL "the CLI runs under mpirun")
  else()
    message(WARNING "STICKSLIP_MPI: no MPI found (install openmpi-bin libopenmpi-dev); basin and map use threads only")
    set(STICKSLIP_HAVE_MPI OFF CACHE INTERNAL "")
  endif()
else()
  set(STICKSLIP_HAVE_MPI OFF CACHE INTERNAL "")
endif()
target_compile_options(stickslip_cli_commands PRIVATE ${STICKSLIP_WARNINGS})
# The sanitized CI build compiles the callers at -O0 (top-level STICKSLIP_QUICK_CALLERS): the
# commands only parse, call the library and write files; reproduce's computation is the library's
# (study/reproduce.hpp), which keeps the build's -O1.
if(STICKSLIP_QUICK_CALLERS)
  target_compile_options(stickslip_cli_commands PRIVATE -O0)
endif()
target_compile_definitions(stickslip_cli_commands PRIVATE
  STICKSLIP_PYTHON="${STICKSLIP_PYTHON}"
  STICKSLIP_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")

add_executable(stickslip_cli main.cpp)
set_target_properties(stickslip_cli PROPERTIES OUTPUT_NAME stickslip
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(stickslip_cli PRIVATE stickslip_cli_commands)
target_compile_options(stickslip_cli PRIVATE ${STICKSLIP_WARNINGS})
