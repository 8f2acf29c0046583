# Every ready configuration in configs/ must be a valid input for every command: run each command
# (with a small problem size given on the command line, which wins over the config's command
# tables) on each configs/*.toml and require exit 0 (outputs go to <build>/config_runs). Then its
# summary.json is compared with the answer file tests/answers/configs/<config>_<command>.json
# (tests/answers/compare_answers.cpp: numbers to 1e-9 relative, plus 1e-15 absolute for values
# that cancel to rounding; the run's date, command line, version and timings are not compared).
# After a change of the numbers that is understood, rewrite the answers with
#   cmake --build build --target update_config_answers
# and say why in the commit. When a command is added, add one line to the list below.
if(TARGET stickslip_cli)
  if(STICKSLIP_ANSWER_TESTS)
    add_executable(compare_answers ${CMAKE_CURRENT_SOURCE_DIR}/answers/compare_answers.cpp)
    target_link_libraries(compare_answers PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
  endif()
  set(STICKSLIP_ANSWER_IGNORE "created_utc,argv,version,seconds")
  set(STICKSLIP_ANSWER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/answers/configs)
  set(update_commands "")
  set(STICKSLIP_CONFIG_COMMANDS
      "analyze"
      "hopf --n 201"
      "eigen --n 21"
      "chart --nx 11 --ny 11"
      "hopf-curve --max-step 0.05"
      "simulate --t-end 1"
      "sweep --n 2 --t-end 1"
      "basin --samples 4 --box y:0:0.002 --t-end 5 --threads 1 --no-figures"
      "map --nx 3 --ny 2 --t-end 5 --threads 1 --no-figures"
      "cycles --ntst 20 --max-steps 5"
      "reproduce --no-figures")
  file(GLOB STICKSLIP_CONFIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.toml)
  foreach(cfg ${STICKSLIP_CONFIGS})
    get_filename_component(cfg_name ${cfg} NAME_WE)
    foreach(cmd ${STICKSLIP_CONFIG_COMMANDS})
      separate_arguments(cmd_args UNIX_COMMAND "${cmd}")
      list(GET cmd_args 0 cmd_name)
      set(run_dir ${PROJECT_BINARY_DIR}/config_runs/${cfg_name}_${cmd_name})
      set(answer ${STICKSLIP_ANSWER_DIR}/${cfg_name}_${cmd_name}.json)
      add_test(NAME config_${cfg_name}_${cmd_name}
               COMMAND $<TARGET_FILE:stickslip_cli> ${cmd_args} --config ${cfg} --quiet
                       --out ${run_dir})
      set_tests_properties(config_${cfg_name}_${cmd_name} PROPERTIES
                           FIXTURES_SETUP config_run_${cfg_name}_${cmd_name})
      if(STICKSLIP_ANSWER_TESTS)
        add_test(NAME answers_${cfg_name}_${cmd_name}
                 COMMAND compare_answers ${run_dir}/summary.json ${answer} --rel 1e-9 --abs 1e-15
                         --ignore ${STICKSLIP_ANSWER_IGNORE})
        set_tests_properties(answers_${cfg_name}_${cmd_name} PROPERTIES
                             FIXTURES_REQUIRED config_run_${cfg_name}_${cmd_name} LABELS answers)
        list(APPEND update_commands COMMAND compare_answers ${run_dir}/summary.json ${answer}
                    --update --ignore ${STICKSLIP_ANSWER_IGNORE})
      endif()
      # The reproduce runs first (COST: CTest starts the costliest first when it has no timings of
      # its own, as on a fresh machine), so that the longest do not run alone at the end.
      if(cmd_name STREQUAL "reproduce")
        set_tests_properties(config_${cfg_name}_${cmd_name} PROPERTIES COST 100)
      endif()
      # No reproduce in the sanitized build: with the curves of cycles each takes five minutes there
      # (296 s for Table 1 on 9543350); the study's parts (chart, sweeps, cycle branch, curves) run
      # there through their own tests.
      if(cmd_name STREQUAL "reproduce")
        set_tests_properties(config_${cfg_name}_${cmd_name} PROPERTIES LABELS reproduce)
        if(STICKSLIP_ANSWER_TESTS)
          set_tests_properties(answers_${cfg_name}_${cmd_name} PROPERTIES LABELS "answers;reproduce")
        endif()
      endif()
    endforeach()
  endforeach()
  # Rewrites every answer file from the last test run's outputs (run ctest -R '^config_' first).
  if(STICKSLIP_ANSWER_TESTS)
    add_custom_target(update_config_answers
                    COMMAND ${CMAKE_COMMAND} -E make_directory ${STICKSLIP_ANSWER_DIR}
                    ${update_commands}
                    COMMENT "tests/answers/configs/*.json from build/config_runs")
  endif()
endif()
