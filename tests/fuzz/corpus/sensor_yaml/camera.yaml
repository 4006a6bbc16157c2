%YAML:1.0
sensor_type: camera
comment: thinobs synthetic left camera

T_BS:
  cols: 4
  rows: 4
  data: [0, 0, 1, 0.10000000000000001,
         -1, 0, 0, 0.059999999999999998,
         0, -1, 0, 0.29999999999999999,
         0, 0, 0, 1]

rate_hz: 20
resolution: [640, 480]
camera_model: pinhole
intrinsics: [500, 500, 319.5, 239.5] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [0, 0, 0, 0]
