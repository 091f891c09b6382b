# imupos-replay on malformed input: every bad file is refused with its line number.
add_test(NAME ReplayTool.RejectsMalformedInputWithLineNumber
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_bad_input_test.sh
                 $<TARGET_FILE:imupos-replay>)
set_tests_properties(ReplayTool.RejectsMalformedInputWithLineNumber PROPERTIES LABELS unit)

# A renamed key given under its old name is read, with a notice at start.
add_test(NAME ReplayTool.ReadsARenamedKeyAndSaysSo
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_config_notice_test.sh
                 $<TARGET_FILE:imupos-replay>)
set_tests_properties(ReplayTool.ReadsARenamedKeyAndSaysSo PROPERTIES LABELS unit)
