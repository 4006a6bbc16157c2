%YAML:1.0
# a camera file cut short in the middle of a list
sensor_type: camera
resolution: [640, 480
intrinsics: [500, 500, 319.5, 239.5]
