# imupos::eval — accuracy metrics against simulator truth, BROAD ground truth and closed loops,
# SVG plots and a naive strapdown baseline; the imupos-eval and imupos-naive tools. Used by the
# accuracy report and the tests, never by the service.
add_library(imupos_eval
  src/metrics.cpp
  src/naive.cpp
  src/svg.cpp
  src/plots.cpp)
add_library(imupos::eval ALIAS imupos_eval)
target_include_directories(imupos_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imupos_eval PUBLIC imupos::core imupos::csv Eigen3::Eigen
                                  PRIVATE imupos::build_flags)

add_executable(imupos-eval tool/eval_main.cpp)
target_link_libraries(imupos-eval PRIVATE imupos::eval imupos::cli imupos::build_flags)
add_executable(imupos-naive tool/naive_main.cpp)
target_link_libraries(imupos-naive PRIVATE imupos::eval imupos::cli imupos::build_flags)
