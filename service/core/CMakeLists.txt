# imupos::core — the estimator. Eigen and the standard library only: no DDS, no YAML, no clocks,
# no threads, no logging. Time arrives with the samples.
add_library(imupos_core
  src/types.cpp
  src/sample_gate.cpp
  src/rest_detector.cpp
  src/window_statistic_detector.cpp
  src/step_difference_detector.cpp
  src/force_gates.cpp
  src/sorted_blocks.cpp
  src/rest_window.cpp
  src/attitude.cpp
  src/rest_estimates.cpp
  src/levelling.cpp
  src/gyro_calibration.cpp
  src/strapdown.cpp
  src/published_tilt.cpp
  src/velocity_dedrift.cpp
  src/learned_state.cpp
  src/drift_covariance.cpp
  src/mount.cpp
  src/estimator.cpp)
add_library(imupos::core ALIAS imupos_core)
target_include_directories(imupos_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imupos_core PUBLIC Eigen3::Eigen PRIVATE imupos::build_flags)
