# imupos::cli — what every imupos program shares on its command line and in its main loop: the
# main itself (RunProgram: parse, run, exit codes), the strict number parsers, the SIGINT/SIGTERM
# stop flag and terminal detection. Standard library only; used by imupos-service, the clients and
# the offline tools.
add_library(imupos_cli src/parse.cpp src/program.cpp src/stop_signal.cpp src/terminal.cpp)
add_library(imupos::cli ALIAS imupos_cli)
target_include_directories(imupos_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imupos_cli PRIVATE imupos::build_flags)
