# One Google Benchmark program per bench/bench_*.cpp. Results and the commands that produce them
# are recorded in bench/README.md. Benchmarks never assert timings.
find_package(benchmark REQUIRED)
# SUNDIALS CVODE and Boost.Odeint are the reference integrators the simulation benchmarks compare
# against in the same binary (work-precision diagrams); they are used by benchmarks only.
find_package(SUNDIALS QUIET)
set(STICKSLIP_BENCH_SOURCES
  bench_basin.cpp
  bench_core.cpp
  bench_integrate.cpp
  bench_lyapunov.cpp
  bench_model_file.cpp
  bench_models.cpp
  bench_periodic.cpp
  bench_python_overhead.cpp
)
foreach(src ${STICKSLIP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  # The sweep benchmarks are part of bench_integrate (one program; each file under 500 lines).
  if(name STREQUAL "bench_integrate")
    add_executable(${name} ${src} bench_integrate_sweep.cpp)
  else()
    add_executable(${name} ${src})
  endif()
  target_link_libraries(${name} PRIVATE stickslip::stickslip benchmark::benchmark fmt::fmt)
  # tests/subprocess.hpp: running the Python references without a shell.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" STICKSLIP_PYTHON="${STICKSLIP_PYTHON}")
  if(SUNDIALS_FOUND)
    target_link_libraries(${name} PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial)
    target_compile_definitions(${name} PRIVATE STICKSLIP_HAVE_SUNDIALS=1)
  endif()
endforeach()
