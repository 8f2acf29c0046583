# The reference site: `cmake --build build --target docs` -> build/docs/html/index.html. Doxygen
# reads the public headers (docs/api/Doxyfile.in) into XML; Sphinx (docs/conf.py) renders the
# pages of docs/ (MyST), the C++ API from that XML (Breathe) and the Python API from the built
# module (autodoc), with warnings as errors. Doxygen's warnings (an undocumented public entity, a
# malformed comment) fail the target too: tools/check_docs.sh counts them, and zero is the rule.
# Debian: doxygen, python3-sphinx, python3-breathe, python3-myst-parser, furo (tools/setup.sh).
# Not part of `all`: tools/ci.sh builds it.
find_program(STICKSLIP_DOXYGEN doxygen)
if(NOT STICKSLIP_DOXYGEN OR NOT TARGET stickslip_python)
  message(STATUS "stickslip: no docs target (needs doxygen and the Python module)")
  return()
endif()
set(STICKSLIP_DOXYGEN_OUT ${CMAKE_CURRENT_BINARY_DIR}/doxygen)
set(STICKSLIP_DOXYGEN_WARNINGS ${CMAKE_CURRENT_BINARY_DIR}/doxygen-warnings.log)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/api/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
add_custom_target(docs
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${STICKSLIP_DOXYGEN_OUT} ${CMAKE_CURRENT_BINARY_DIR}/html
  COMMAND ${STICKSLIP_DOXYGEN} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_docs.sh ${STICKSLIP_DOXYGEN_WARNINGS} ${PROJECT_SOURCE_DIR}
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python STICKSLIP_VERSION=${PROJECT_VERSION}
          STICKSLIP_DOXYGEN_XML=${STICKSLIP_DOXYGEN_OUT}/xml PYTHONDONTWRITEBYTECODE=1
          ${STICKSLIP_PYTHON} -m sphinx -W --keep-going -q -b html -d ${CMAKE_CURRENT_BINARY_DIR}/doctrees
          ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/html
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "docs: Doxygen, then Sphinx -> ${CMAKE_CURRENT_BINARY_DIR}/html/index.html"
  VERBATIM)
add_dependencies(docs stickslip_python)
