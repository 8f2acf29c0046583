# The user-model example (examples/cpp/user_model): a model written outside the library, built
# against the INSTALLED package (the prefix of consumer.cmake's install), run, and checked by an
# independent numpy/scipy script (oracle.py).
set(STICKSLIP_USER_MODEL_DIR ${PROJECT_BINARY_DIR}/user_model)
add_test(NAME user_model_configure
         COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/examples/cpp/user_model
                 -B ${STICKSLIP_USER_MODEL_DIR} -G ${CMAKE_GENERATOR} -DCMAKE_BUILD_TYPE=Release
                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 # The same flags as this build (consumer.cmake: a sanitized library needs a
                 # sanitized executable, else the link misses the sanitizer runtime).
                 "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 -DCMAKE_PREFIX_PATH=${PROJECT_BINARY_DIR}/consumer/prefix
                 -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
add_test(NAME user_model_build COMMAND ${CMAKE_COMMAND} --build ${STICKSLIP_USER_MODEL_DIR})
add_test(NAME user_model_oracle
         COMMAND ${STICKSLIP_PYTHON} ${PROJECT_SOURCE_DIR}/examples/cpp/user_model/oracle.py
                 ${STICKSLIP_USER_MODEL_DIR}/user_model)
set_tests_properties(user_model_configure PROPERTIES FIXTURES_REQUIRED consumer_installed
                     FIXTURES_SETUP user_model_configured RESOURCE_LOCK stickslip_consumer)
set_tests_properties(user_model_build PROPERTIES
                     FIXTURES_REQUIRED "consumer_installed;user_model_configured"
                     FIXTURES_SETUP user_model_built TIMEOUT 600 RESOURCE_LOCK stickslip_consumer
                     COST 60)
set_tests_properties(user_model_oracle PROPERTIES
                     FIXTURES_REQUIRED "consumer_installed;user_model_built" TIMEOUT 300)
# The example's build compiles the integrator and the field's slots for its model (the analyses
# are the installed library's); the sanitized build skips it: the consumer test covers the
# installed package there.
set_tests_properties(user_model_configure user_model_build user_model_oracle PROPERTIES LABELS heavy)
