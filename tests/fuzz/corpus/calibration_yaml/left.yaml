%YAML:1.0
---
calibration_time: "2024-05-02 10:14:03"
image_width: 640
image_height: 480
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 482.5, 0., 319.2, 0., 481.9, 241.7, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.031, 0.012, 0.0004, -0.0002, 0. ]
avg_reprojection_error: 0.21
