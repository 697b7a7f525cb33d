# End-to-end tests of the `autocage` executable: exit codes, messages, files left alone.
add_test(NAME cli_generate_check
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/generate_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS})
add_test(NAME cli_bad_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS})
add_test(NAME cli_degenerate_models
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/degenerate_test.sh $<TARGET_FILE:autocage>)
set_tests_properties(cli_generate_check cli_bad_input cli_degenerate_models PROPERTIES TIMEOUT 900)
add_test(NAME cli_nested
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nested_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS})
add_test(NAME cli_batch
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/batch_test.sh $<TARGET_FILE:autocage> ${AUTOCAGE_ASSETS})
set_tests_properties(cli_nested cli_batch PROPERTIES TIMEOUT 900)
