# imupos::csv — the CSV files of imupos: the replay input (IMU.csv), the trajectory (TRAJ.csv,
# also the simulator's truth) and a generic numeric reader. Used by the offline tools, the
# clients (recordings in, the listener's TRAJ.csv out) and the tests; never by the service.
add_library(imupos_csv src/csv.cpp)
add_library(imupos::csv ALIAS imupos_csv)
target_include_directories(imupos_csv PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imupos_csv PUBLIC imupos::core PRIVATE imupos::build_flags)
