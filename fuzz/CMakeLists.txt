# Fuzzing: libFuzzer harnesses of the config loader (fuzz_config.cpp), of the
# command-line parsing of every command (fuzz_cli.cpp, parse-only mode of apps/stickslip) and of
# the model-file reader (fuzz_model.cpp).
#
# Always built, with any compiler: fuzz_<name>_replay, the harness with regression_driver.cpp,
# which the test suite runs over fuzz/regressions/<name>/ (every crash input found is kept there)
# and over the seed corpus that make_seeds.py draws from configs/ and docs/.
# With STICKSLIP_FUZZ=ON (clang; tools/ci.sh): fuzz_<name>, linked with -fsanitize=fuzzer.
set(STICKSLIP_FUZZ_SEEDS ${PROJECT_BINARY_DIR}/fuzz_seeds)

# Coverage feedback (-fsanitize=fuzzer-no-link) only where parsing happens: the commands, the
# config loader, the model-file reader and the checks they call in the library. Instrumenting the numerics too would
# cost ~15% more compile time of the sanitized build for code the parse-only harness never runs.
if(STICKSLIP_FUZZ)
  target_compile_options(stickslip_cli_commands PRIVATE -fsanitize=fuzzer-no-link)
  file(GLOB parsing_sources ${PROJECT_SOURCE_DIR}/src/io/*.cpp ${PROJECT_SOURCE_DIR}/src/model/*.cpp
       ${PROJECT_SOURCE_DIR}/src/core/*.cpp ${PROJECT_SOURCE_DIR}/src/models/model_file.cpp
       ${PROJECT_SOURCE_DIR}/src/integrate/simulate_request.cpp ${PROJECT_SOURCE_DIR}/src/bifurcation/scan.cpp)
  # Without the library's precompiled header: clang refuses one built without this feature.
  set_source_files_properties(${parsing_sources} DIRECTORY ${PROJECT_SOURCE_DIR}/src
                              PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link
                                         SKIP_PRECOMPILE_HEADERS ON)
endif()
add_test(NAME fuzz_make_seeds
         COMMAND ${STICKSLIP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.py ${PROJECT_SOURCE_DIR}
                 ${STICKSLIP_FUZZ_SEEDS})
set_tests_properties(fuzz_make_seeds PROPERTIES FIXTURES_SETUP fuzz_seeds)

foreach(harness config cli model)
  add_executable(fuzz_${harness}_replay fuzz_${harness}.cpp regression_driver.cpp)
  set(targets fuzz_${harness}_replay)
  if(STICKSLIP_FUZZ)
    add_executable(fuzz_${harness} fuzz_${harness}.cpp)
    target_compile_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
    list(APPEND targets fuzz_${harness})
  endif()
  foreach(t ${targets})
    target_compile_options(${t} PRIVATE ${STICKSLIP_WARNINGS})
    target_compile_definitions(${t} PRIVATE STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(harness STREQUAL "cli")
      target_link_libraries(${t} PRIVATE stickslip_cli_commands)
    else()
      target_link_libraries(${t} PRIVATE stickslip::stickslip)
    endif()
  endforeach()
  add_test(NAME fuzz_regressions_${harness}
           COMMAND fuzz_${harness}_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness})
  add_test(NAME fuzz_seeds_${harness}
           COMMAND fuzz_${harness}_replay ${STICKSLIP_FUZZ_SEEDS}/${harness})
  set_tests_properties(fuzz_seeds_${harness} PROPERTIES FIXTURES_REQUIRED fuzz_seeds)
endforeach()
