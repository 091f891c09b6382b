# The offline room: the CSV files (imupos::csv), the simulator (imupos::sim, imupos-sim), the
# evaluation (imupos::eval, imupos-eval, imupos-naive) and the replay (imupos-replay). Built on
# the core; none of it is linked into imupos-service (docs/architecture.md).
add_subdirectory(csv)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(replay)
