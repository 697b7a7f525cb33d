# End-to-end tests of the `autocage` executable: exit codes, messages, files left alone.
add_test(NAME cli_generate_check
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/generate_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS})
add_test(NAME cli_bad_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS})
add_test(NAME cli_degenerate_models
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/degenerate_test.sh $<TARGET_FILE:autocage>)
# The project's own readers and writers as a tool, to give the format test its inputs.
add_executable(mesh_convert mesh_convert.cpp)
target_link_libraries(mesh_convert PRIVATE autocage::core autocage_warnings)
add_test(NAME cli_formats
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/formats_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS}
          $<TARGET_FILE:mesh_convert>)
add_test(NAME cli_any_mesh
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/any_mesh_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS})
# A command's time limit: a sanitizer build runs the exact geometric tests many times slower (the
# needle fan's contraction most of all), so it gets longer.
if(AUTOCAGE_SANITIZE)
  set(AUTOCAGE_COMMAND_TIMEOUT 900)
else()
  set(AUTOCAGE_COMMAND_TIMEOUT 300)
endif()
# bench/survey.py over the assets and the hostile models: every one valid, none crashed or slow.
add_test(NAME cli_survey
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/survey.py ${AUTOCAGE_ASSETS} --hostile --faces 300
          --timeout ${AUTOCAGE_COMMAND_TIMEOUT} --build ${PROJECT_BINARY_DIR} --expect-all-valid)
# 40 random hostile models of bench/random_models.py at 100 faces: each a valid cage of exactly
# the budget, or a clear refusal.
add_test(NAME cli_survey_random
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/survey.py --random 40 --seed 1
          --faces 100 --timeout ${AUTOCAGE_COMMAND_TIMEOUT} --build ${PROJECT_BINARY_DIR}
          --expect-all-valid --allow-refused)
set_tests_properties(cli_generate_check cli_bad_input cli_degenerate_models cli_formats cli_any_mesh
  cli_survey cli_survey_random PROPERTIES TIMEOUT 1800 ENVIRONMENT "AUTOCAGE_COMMAND_TIMEOUT=${AUTOCAGE_COMMAND_TIMEOUT}")
add_test(NAME cli_nested
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nested_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS})
add_test(NAME cli_batch
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/batch_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS})
set_tests_properties(cli_nested cli_batch PROPERTIES TIMEOUT 900)
