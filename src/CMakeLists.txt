# The library: one source per public header (include/stickslip/<concept>/<name>.hpp), listed
# (not globbed) so that a new file is a reviewed change to this list; *_2, *_3, *_dyn are the
# instantiations of a templated algorithm for 2, 3 and run-time-size states.
set(STICKSLIP_SOURCES
  bifurcation/chart.cpp
  bifurcation/collocation.cpp
  bifurcation/continuation.cpp
  bifurcation/cycles.cpp
  bifurcation/cyclic_solver_2.cpp
  bifurcation/cyclic_solver_3.cpp
  bifurcation/cyclic_solver_dyn.cpp
  bifurcation/floquet.cpp
  bifurcation/hopf.cpp
  bifurcation/hopf_curve.cpp
  bifurcation/lyapunov.cpp
  bifurcation/lyapunov_2.cpp
  bifurcation/lyapunov_3.cpp
  bifurcation/lyapunov_dyn.cpp
  bifurcation/periodic.cpp
  bifurcation/periodic_2.cpp
  bifurcation/periodic_3.cpp
  bifurcation/periodic_dyn.cpp
  bifurcation/scan.cpp
  core/input_text.cpp
  integrate/attractor.cpp
  integrate/attractor_map.cpp
  integrate/basin.cpp
  integrate/basin_records.cpp
  integrate/integrator.cpp
  integrate/lcp.cpp
  integrate/sweep.cpp
  io/chart_tables.cpp
  io/config.cpp
  io/integrate_json.cpp
  io/output.cpp
  io/results_json.cpp
  io/summaries.cpp
  linear/analysis.cpp
  linear/eigen_track.cpp
  linear/polynomial.cpp
  linear/spectrum_2.cpp
  linear/spectrum_3.cpp
  linear/spectrum_dyn.cpp
  model/parameters.cpp
  model/registry.cpp
  models/belt_coulomb.cpp
  models/belt_dahl.cpp
  models/belt_elastoplastic.cpp
  models/belt_lugre.cpp
  models/belt_lugre_vd.cpp
  models/chain_coulomb.cpp
  models/chain_dahl.cpp
  models/chain_elastoplastic.cpp
  models/chain_lugre.cpp
  models/chain_lugre_vd.cpp
  models/compiled_model.cpp
  models/compiled/cache.cpp
  models/compiled/compiler_run.cpp
  models/compiled/generator.cpp
  models/file_contact_model.cpp
  models/file_model.cpp
  models/friction_laws.cpp
  models/model_file.cpp
  models/model_file/grammar.cpp
  models/model_file/read.cpp
  models/model_file/text.cpp
  requests/analyze.cpp
  requests/basin.cpp
  requests/chart.cpp
  requests/cycles.cpp
  requests/eigen.cpp
  requests/field.cpp
  requests/hopf.cpp
  requests/hopf_curve.cpp
  requests/map.cpp
  requests/simulate.cpp
  requests/sweep.cpp
  study/reproduce.cpp
  sweep/chunks.cpp
  sweep/staged.cpp
)
add_library(stickslip ${STICKSLIP_SOURCES})
if(STICKSLIP_QUICK_MODEL_TUS)
  set(STICKSLIP_DYNAMIC_MODEL_SOURCES ${STICKSLIP_SOURCES})
  list(FILTER STICKSLIP_DYNAMIC_MODEL_SOURCES INCLUDE REGEX "^models/(chain_.*|file_model|file_contact_model)\\.cpp$")
  set_source_files_properties(${STICKSLIP_DYNAMIC_MODEL_SOURCES} PROPERTIES COMPILE_OPTIONS -O0)
endif()
add_library(stickslip::stickslip ALIAS stickslip)
target_include_directories(stickslip PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# fmt is PUBLIC: the templated algorithm headers that a model of one's own instantiates
# (model/model_impl.hpp, integrate/integrate_impl.hpp, ...) format their messages with it.
target_link_libraries(stickslip
  PUBLIC Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json Threads::Threads fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus)
# Siconos numerics (Debian's libsiconos-numerics-dev): the LCP solvers (lexicographic Lemke) that
# decide the modes of several set-valued contacts at one instant (integrate/lcp.hpp). Its headers
# for src/integrate/lcp.cpp only; the library itself is loaded there at the first LCP by its
# soname (dlopen, CMAKE_DL_LIBS below), not linked: linked, its BLAS starts threads before main
# that leave SIGTERM unblocked (src/integrate/lcp.cpp, docs/decisions.md).
get_target_property(_siconos_inc Siconos::numerics INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(_siconos_soname Siconos::numerics IMPORTED_SONAME_NONE)
if(NOT _siconos_soname)
  get_target_property(_siconos_soname Siconos::numerics IMPORTED_SONAME)
endif()
if(NOT _siconos_soname)
  set(_siconos_soname "libsiconos_numerics.so")
endif()
set_source_files_properties(integrate/lcp.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${_siconos_inc}"
  COMPILE_DEFINITIONS "STICKSLIP_SICONOS_NUMERICS_SONAME=\"${_siconos_soname}\"")
target_compile_options(stickslip PRIVATE ${STICKSLIP_WARNINGS})
set_target_properties(stickslip PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The compiled backend of model files (src/models/compiled_model.cpp) compiles generated C++ at
# run time with this build's compiler, flags, include folders and definitions; the shared object
# it loads binds to the library in the process, so every executable that links stickslip exports
# its symbols (-rdynamic; a Python module is promoted to the global scope at load instead).
string(TOUPPER "${CMAKE_BUILD_TYPE}" _stickslip_bt)
set(STICKSLIP_JIT_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_stickslip_bt}}")
set(_stickslip_jit_inc ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
set(_stickslip_jit_def "")
foreach(_dep Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json fmt::fmt)
  get_target_property(_inc ${_dep} INTERFACE_INCLUDE_DIRECTORIES)
  if(_inc)
    list(APPEND _stickslip_jit_inc ${_inc})
  endif()
  get_target_property(_def ${_dep} INTERFACE_COMPILE_DEFINITIONS)
  if(_def)
    list(APPEND _stickslip_jit_def ${_def})
  endif()
endforeach()
# Generator expressions (nlohmann_json's options) are not for a command line; the compiler's own
# folders (/usr/include) must not become -I (they would break libstdc++'s #include_next).
list(FILTER _stickslip_jit_def EXCLUDE REGEX "\\$<")
list(REMOVE_DUPLICATES _stickslip_jit_inc)
list(REMOVE_ITEM _stickslip_jit_inc ${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES})
set(STICKSLIP_JIT_CXX "${CMAKE_CXX_COMPILER}")
set(STICKSLIP_JIT_INCLUDES "${_stickslip_jit_inc}")
set(STICKSLIP_JIT_DEFINES "${_stickslip_jit_def}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/models/compiled_model_config.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/compiled_model_config.hpp @ONLY)
target_include_directories(stickslip PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(stickslip PRIVATE ${CMAKE_DL_LIBS})
target_link_options(stickslip INTERFACE
  $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-rdynamic>)
configure_file(${PROJECT_SOURCE_DIR}/include/stickslip/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/stickslip/version.hpp @ONLY)
# Installed and exported as stickslip::stickslip (the package rules are in the top CMakeLists.txt).
include(GNUInstallDirs)
set_target_properties(stickslip PROPERTIES EXPORT_NAME stickslip)
# The public headers need C++20; carried by the exported target so consumers get it too.
target_compile_features(stickslip PUBLIC cxx_std_20)
install(TARGETS stickslip EXPORT stickslipTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
