# Recording tier: the estimator and imupos-replay on the real recordings in ../shared/data.
# Every test here skips, saying so, when the data folder is absent.
add_executable(imupos_recording_tests recordings_test.cpp)
target_link_libraries(imupos_recording_tests PRIVATE imupos::core imupos::csv imupos::eval
                                                     GTest::gtest_main imupos::build_flags)
target_compile_definitions(imupos_recording_tests
                           PRIVATE IMUPOS_SHARED_DATA_DIR="${IMUPOS_SHARED_DATA_DIR}")
gtest_discover_tests(imupos_recording_tests PROPERTIES LABELS recordings DISCOVERY_TIMEOUT 60)

add_test(NAME ReplayTool.RunsOnEveryRecordingAndReportsRejects
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_tool_test.sh $<TARGET_FILE:imupos-replay>
                 ${IMUPOS_SHARED_DATA_DIR})
set_tests_properties(ReplayTool.RunsOnEveryRecordingAndReportsRejects
                     PROPERTIES LABELS recordings SKIP_RETURN_CODE 77)

get_filename_component(IMUPOS_SHARED_TOOLS_DIR "${IMUPOS_SHARED_DATA_DIR}/../tools" ABSOLUTE)
add_test(NAME Recordings.EveryRecordingHoldsItsMarginOverThePlainStrapdown
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plain_strapdown_test.sh ${CMAKE_BINARY_DIR}
                 ${IMUPOS_SHARED_DATA_DIR} ${IMUPOS_SHARED_TOOLS_DIR})
set_tests_properties(Recordings.EveryRecordingHoldsItsMarginOverThePlainStrapdown
                     PROPERTIES LABELS recordings SKIP_RETURN_CODE 77 TIMEOUT 600
                                DEPENDS "ReplayTool.RunsOnEveryRecordingAndReportsRejects")
