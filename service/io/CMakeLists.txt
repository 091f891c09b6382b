# imupos::io — CSV files of the offline tools (replay input, trajectories, truth), the strict
# command-line number parsers and the SIGINT/SIGTERM stop flag every imupos process shares.
add_library(imupos_io src/csv.cpp src/parse.cpp src/stop_signal.cpp)
add_library(imupos::io ALIAS imupos_io)
target_include_directories(imupos_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imupos_io PUBLIC imupos::core PRIVATE imupos::build_flags)
