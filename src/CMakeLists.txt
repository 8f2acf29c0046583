# The library: one source per public header (include/stickslip/<concept>/<name>.hpp).
file(GLOB_RECURSE STICKSLIP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stickslip ${STICKSLIP_SOURCES})
if(STICKSLIP_QUICK_MODEL_TUS)
  file(GLOB STICKSLIP_DYNAMIC_MODEL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/models/chain_*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/models/file_model.cpp)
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
target_compile_options(stickslip PRIVATE ${STICKSLIP_WARNINGS})
set_target_properties(stickslip PROPERTIES POSITION_INDEPENDENT_CODE ON)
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
