  gyro_mean_sigmas: 6.0
, so that
