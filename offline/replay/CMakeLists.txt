# Offline tools built on the core: imupos-replay.
add_executable(imupos-replay replay_main.cpp)
target_link_libraries(imupos-replay PRIVATE imupos::core imupos::config imupos::csv imupos::cli
                                            imupos::build_flags)
install(TARGETS imupos-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
