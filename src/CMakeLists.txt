# The library: one source per public header (include/stickslip/<concept>/<name>.hpp), listed
# (not globbed) so that a new file is a reviewed change to this list; *_2, *_3, *_dyn are the
# instantiations of a templated algorithm for 2, 3 and run-time-size states (the analyses on the
# erased field, model/field.hpp; models/*.cpp compile what stays per model: model/model_impl.hpp).
set(STICKSLIP_SOURCES
  bifurcation/chart.cpp
  bifurcation/chart_2.cpp
  bifurcation/chart_3.cpp
  bifurcation/chart_dyn.cpp
  bifurcation/collocation.cpp
  bifurcation/condensation.cpp
  bifurcation/continuation.cpp
  bifurcation/cycle_curve.cpp
  bifurcation/cycles.cpp
  bifurcation/hybrid_continuation.cpp
  bifurcation/hybrid_cycles.cpp
  bifurcation/cycles_2.cpp
  bifurcation/cycles_3.cpp
  bifurcation/cycles_dyn.cpp
  bifurcation/cyclic_solver_2.cpp
  bifurcation/cyclic_solver_3.cpp
  bifurcation/cyclic_solver_dyn.cpp
  bifurcation/floquet.cpp
  bifurcation/hopf.cpp
  bifurcation/hopf_2.cpp
  bifurcation/hopf_3.cpp
  bifurcation/hopf_dyn.cpp
  bifurcation/hopf_curve.cpp
  bifurcation/hopf_curve_2.cpp
  bifurcation/hopf_curve_3.cpp
  bifurcation/hopf_curve_dyn.cpp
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
  integrate/forced.cpp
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
  linear/analysis_2.cpp
  linear/analysis_3.cpp
  linear/analysis_dyn.cpp
  linear/eigen_track.cpp
  linear/polynomial.cpp
  linear/spectrum_2.cpp
  linear/spectrum_3.cpp
  linear/spectrum_dyn.cpp
  model/parameters.cpp
  model/registry.cpp
  models/compiled_model.cpp
  models/compiled/cache.cpp
  models/compiled/compiler_run.cpp
  models/compiled/generator.cpp
  models/file_contact_model.cpp
  models/file_model.cpp
  models/file_model_2.cpp
  models/file_model_3.cpp
  models/friction_laws.cpp
  models/model_file.cpp
  models/model_file/grammar.cpp
  models/model_file/read.cpp
  models/model_file/text.cpp
  requests/analyze.cpp
  requests/basin.cpp
  requests/chart.cpp
  requests/cycle_curve.cpp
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
# The library's friction laws, one line each: the law's header in include/stickslip/models/ and
# its class. Each law is a model of every structure (belt, belt_chain): a translation
# unit per structure and law, generated from models/structure_model.cpp.in, and the registry's
# list of laws (models/friction_law_list.hpp.in). A new law is its header and its line here.
set(STICKSLIP_FRICTION_LAWS
  "lugre.hpp LuGre"
  "lugre_vd.hpp LuGreVd"
  "dahl.hpp Dahl"
  "elastoplastic.hpp ElastoPlastic"
  "coulomb.hpp Coulomb")
# The structures: the name of their models' translation units, their header and class.
set(STICKSLIP_STRUCTURES
  "belt belt.hpp Belt"
  "chain belt_chain.hpp BeltChain"
  "belt_harmonic harmonic.hpp HarmonicBelt"
  "chain_harmonic harmonic.hpp HarmonicChain")
set(STICKSLIP_MODEL_SOURCES "")
set(LAW_INCLUDES "")
set(_law_classes "")
set(FACTORIES ${CMAKE_CURRENT_SOURCE_DIR}/models/factories.hpp)
foreach(_law ${STICKSLIP_FRICTION_LAWS})
  separate_arguments(_law)
  list(GET _law 0 LAW_HEADER)
  list(GET _law 1 LAW_CLASS)
  string(REGEX REPLACE "\\.hpp$" "" LAW ${LAW_HEADER})
  string(APPEND LAW_INCLUDES "#include \"stickslip/models/${LAW_HEADER}\"\n")
  list(APPEND _law_classes "models::${LAW_CLASS}")
  foreach(_structure ${STICKSLIP_STRUCTURES})
    separate_arguments(_structure)
    list(GET _structure 0 STRUCTURE)
    list(GET _structure 1 STRUCTURE_HEADER)
    list(GET _structure 2 STRUCTURE_CLASS)
    set(_tu ${CMAKE_CURRENT_BINARY_DIR}/models/${STRUCTURE}_${LAW}.cpp)
    configure_file(models/structure_model.cpp.in ${_tu} @ONLY)
    list(APPEND STICKSLIP_MODEL_SOURCES ${_tu})
  endforeach()
endforeach()
list(JOIN _law_classes ", " LAW_CLASSES)
configure_file(models/friction_law_list.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/friction_law_list.hpp
               @ONLY)
add_library(stickslip ${STICKSLIP_SOURCES} ${STICKSLIP_MODEL_SOURCES})
if(STICKSLIP_QUICK_MODEL_TUS)
  set(STICKSLIP_DYNAMIC_MODEL_SOURCES ${STICKSLIP_SOURCES} ${STICKSLIP_MODEL_SOURCES})
  list(FILTER STICKSLIP_DYNAMIC_MODEL_SOURCES INCLUDE REGEX "(^|/)models/(chain_.*|belt_harmonic_.*|file_model|file_model_[23]|file_contact_model)\\.cpp$")
  # Without the library's precompiled header (built at the build's -O1): clang refuses a header
  # precompiled with another optimisation level (__OPTIMIZE__).
  set_source_files_properties(${STICKSLIP_DYNAMIC_MODEL_SOURCES} PROPERTIES COMPILE_OPTIONS -O0
                              SKIP_PRECOMPILE_HEADERS ON)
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
# One precompiled header for the library's ~100 translation units: Eigen, fmt, nlohmann-json,
# Boost.Math's roots and the library's most included headers were parsed again in each (about 2 s
# a unit: docs/decisions.md, "Build time").
target_precompile_headers(stickslip PRIVATE
  <Eigen/Dense> <fmt/format.h> <nlohmann/json.hpp> <boost/math/tools/roots.hpp>
  <algorithm> <array> <cmath> <complex> <functional> <limits> <map> <memory> <optional>
  <string> <string_view> <utility> <vector>
  "${PROJECT_SOURCE_DIR}/include/stickslip/core/error.hpp"
  "${PROJECT_SOURCE_DIR}/include/stickslip/core/autodiff.hpp"
  "${PROJECT_SOURCE_DIR}/include/stickslip/model/parameters.hpp"
  "${PROJECT_SOURCE_DIR}/include/stickslip/model/field.hpp"
  "${PROJECT_SOURCE_DIR}/include/stickslip/model/model_concept.hpp"
  "${PROJECT_SOURCE_DIR}/include/stickslip/linear/analysis.hpp"
  "${PROJECT_SOURCE_DIR}/include/stickslip/bifurcation/hopf.hpp"
  "${PROJECT_SOURCE_DIR}/include/stickslip/bifurcation/chart.hpp")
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
