%YAML:1.0
---
# OpenCV stereo calibration (cv::stereoCalibrate, written with cv::FileStorage) of
# the EuRoC V1_01 excerpt: R, T take a point of cam0 into cam1 (X1 = R X0 + T), in metres.
image_width: 752
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 458.654, 0, 367.21499999999997, 0, 457.29599999999999, 248.375, 0, 0, 1 ]
D1: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ -0.28340810999999999, 0.073959070000000002, 0.00019358999999999999, 1.7618711400000001e-05 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 457.58699999999999, 0, 379.99900000000002, 0, 456.13400000000001, 255.238, 0, 0, 1 ]
D2: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ -0.28368365000000001, 0.074512839999999997, -0.00010473, -3.5559070000000001e-05 ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0.99999725647744975, 0.0023120671924201593, 0.00037600810235099286, -0.0023171357232846185, 0.99989804850652764, 0.01408983584669731, -0.00034339312058882798, -0.014090668452670353, 0.99990066263817945 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.11007380812713924, 0.00039912154701445685, -0.00085370250335131941 ]
