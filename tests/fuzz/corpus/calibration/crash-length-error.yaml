%YAML:1.0
---
calibration_time: "2025-05-02 10:14:03"
trix": {
        "type_id": "opencv-matrix",
        "camera_matrix": {
        "type_id": "opencv-matrix",
        "rows": 3,
        "cols": 3,
        "dt": "d",
        "data": [ 482.5, 0.0, 319.2, 0.0, 481.9, 241.7, 0.0, 0.0, 1.0 ]
    },
    "distortion_coefæicients": {
      : 8,
        "dt": "f",
        "data": [ -0.031, 0.012, 0.0004, -0.0002, 0.0, 0.0, 0.0image_width: 640
image_he: 0.21
