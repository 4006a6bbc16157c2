%YAML:1.0
sensor_type: imu
comment: thinobs synthetic IMU

T_BS:
  cols: 4
  rows: 4
  data: [1, 0, 0, 0,
         0, 1, 0, 0,
         0, 0, 1, 0,
         0, 0, 0, 1]
rate_hz: 200

gyroscope_noise_density: 0.00016967999999999999     # [ rad / s / sqrt(Hz) ]
gyroscope_random_walk: 1.9392999999999999e-05       # [ rad / s^2 / sqrt(Hz) ]
accelerometer_noise_density: 0.002  # [ m / s^2 / sqrt(Hz) ]
accelerometer_random_walk: 0.0030000000000000001    # [ m / s^3 / sqrt(Hz) ]
