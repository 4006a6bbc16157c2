%YAML:1.0
sensor_type: sonar_ring
count: 9
yaw_deg: [0, 40, 80, 120, 160, 200, 240, 280, 320]  # REP-103, counter-clockwise, 0 = ahead
ring_radius: 0.17000000000000001
height: 0.40000000000000002
max_range: 5
rate_hz: 10
