# stickslip basin and map through the CLI: threads, MPI (mpirun -n 1, 2, 3, as root with
# Open MPI's two variables, oversubscribed on two cores), kill -9 and --resume (tests/basin_cli.sh).
if(TARGET stickslip_cli)
  if(STICKSLIP_HAVE_MPI)
    set(_mpiexec "${MPIEXEC_EXECUTABLE}")
  else()
    set(_mpiexec none)
  endif()
  add_test(NAME basin_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/basin_cli.sh $<TARGET_FILE:stickslip_cli>
                   ${CMAKE_CURRENT_BINARY_DIR}/basin_cli ${_mpiexec})
  set_tests_properties(basin_cli PROPERTIES TIMEOUT 600 LABELS mpi
                       ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
endif()
