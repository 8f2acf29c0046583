# test_requests: every command's CLI options are its request's fields (requests/field.hpp). It
# builds the CLI's subcommands from the command objects (apps/stickslip, as the fuzz harness
# does) and walks their options, so it is not in the list of plain library tests. The CLI's progress
# line (test_progress.cpp) is tested in the same executable: it links the commands too.
if(TARGET stickslip_cli_commands)
  add_executable(test_requests ${CMAKE_CURRENT_SOURCE_DIR}/test_requests.cpp
                               ${CMAKE_CURRENT_SOURCE_DIR}/test_progress.cpp)
  target_link_libraries(test_requests PRIVATE stickslip_cli_commands GTest::gtest_main fmt::fmt)
  target_compile_options(test_requests PRIVATE ${STICKSLIP_WARNINGS})
  gtest_discover_tests(test_requests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()
