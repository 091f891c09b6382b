# imupos-service: the DDS service executable (a small main over imupos::runtime).
add_executable(imupos-service main.cpp)
target_link_libraries(imupos-service PRIVATE imupos::runtime imupos::dds imupos::config imupos::cli
                                             imupos::build_flags)
install(TARGETS imupos-service RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
