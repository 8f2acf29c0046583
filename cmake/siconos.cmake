# stickslip_find_siconos(): find Siconos (its numerics component, Siconos::numerics) without its
# package file's side effects on the caller (it sets CMAKE_CXX_STANDARD 11 and prepends to
# CMAKE_MODULE_PATH): variables set inside a function stay there, imported targets do not.
function(stickslip_find_siconos)
  if(TARGET Siconos::numerics)
    return()
  endif()
  find_package(siconos CONFIG QUIET)
  if(NOT TARGET Siconos::numerics)
    message(FATAL_ERROR "Siconos numerics not found: install Debian's libsiconos-numerics-dev "
                        "(tools/setup.sh does)")
  endif()
endfunction()
