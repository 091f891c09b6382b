# The offline tools as whole programs on inputs too large for the unit tier (label offline):
# imupos-replay on a generated recording of about 50 MB, its peak memory measured by the kernel.
add_executable(imupos_offline_tests replay_memory_test.cpp)
target_link_libraries(imupos_offline_tests PRIVATE GTest::gtest imupos::build_flags)
add_dependencies(imupos_offline_tests imupos-replay)
add_test(NAME Replay.MemoryStaysBoundedWhateverTheFileSize
         COMMAND imupos_offline_tests $<TARGET_FILE:imupos-replay>
                 --gtest_filter=Replay.MemoryStaysBoundedWhateverTheFileSize)
set_tests_properties(Replay.MemoryStaysBoundedWhateverTheFileSize
                     PROPERTIES LABELS offline TIMEOUT 300)
