# Hardening tests driven by Python: the kill tests of the output transaction
# (tests/kill_test.py: SIGKILL and SIGTERM at random moments, seeded, the seed printed) and a full
# disk on a tmpfs of its own (tests/enospc_test.py; skipped, exit 77, without a mount namespace).
if(TARGET stickslip_cli)
  add_test(NAME cli_kill_test
           COMMAND ${STICKSLIP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.py
                   $<TARGET_FILE:stickslip_cli> ${PROJECT_BINARY_DIR}/kill_test --budget 30
                   --part simulate)
  set_tests_properties(cli_kill_test PROPERTIES COST 60)  # started early (configs.cmake: COST)
  # reproduce killed while plot.py draws (label "reproduce": a minute in the sanitized build).
  add_test(NAME cli_kill_test_reproduce
           COMMAND ${STICKSLIP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.py
                   $<TARGET_FILE:stickslip_cli> ${PROJECT_BINARY_DIR}/kill_test_reproduce
                   --part reproduce)
  # The kill moments are drawn against the measured length of a run, so a slower build (the
  # sanitized one) or a busy machine changes where they fall, not what is checked.
  set_tests_properties(cli_kill_test cli_kill_test_reproduce PROPERTIES TIMEOUT 600
                       ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  set_tests_properties(cli_kill_test_reproduce PROPERTIES LABELS reproduce)
  add_test(NAME cli_enospc_test
           COMMAND ${STICKSLIP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/enospc_test.py
                   $<TARGET_FILE:stickslip_cli>)
  set_tests_properties(cli_enospc_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
