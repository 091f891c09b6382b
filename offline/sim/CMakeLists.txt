# imupos::sim — IMU simulator with exact truth (trajectories, datasheet sensor models, seeded
# deterministic noise, the truth as TRAJ.csv rows) and the imupos-sim tool. Used by tests and
# tools, never by the service.
add_library(imupos_sim
  src/det_math.cpp
  src/rng.cpp
  src/trajectory.cpp
  src/scenarios.cpp
  src/sensor_model.cpp
  src/imu_simulator.cpp
  src/truth_rows.cpp)
add_library(imupos::sim ALIAS imupos_sim)
target_include_directories(imupos_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imupos_sim PUBLIC imupos::core imupos::csv Eigen3::Eigen
                                 PRIVATE imupos::build_flags)
# Bit-identical output across platforms: no fused multiply-add may change a rounding.
target_compile_options(imupos_sim PRIVATE -ffp-contract=off)

add_executable(imupos-sim tool/imupos_sim_main.cpp)
target_link_libraries(imupos-sim PRIVATE imupos::sim imupos::csv imupos::cli imupos::build_flags)
