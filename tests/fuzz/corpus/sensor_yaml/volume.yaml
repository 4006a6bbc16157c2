%YAML:1.0
# obstacle volume S in the left camera frame [m] (x right, y down, z forward)
x_min: -0.29999999999999999
x_max: 0.29999999999999999
y_min: -0.45000000000000001
y_max: 0.27000000000000002
z_min: 0.25
z_max: 1.5
