%YAML:1.0
---
calibration_time: furrow
camera_model: pinhole
board_width: 8
board_height: 5
square_size: 1.0000000000000001e-01
nr_of_frames: 0
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.1529999999999995e+02, 0., 6.4270000000000005e+02, 0.,
       9.1410000000000002e+02, 3.5789999999999998e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -2.0999999999999999e-01, 1.2000000000000000e-01,
       8.0000000000000004e-04, -5.0000000000000001e-04,
       -2.9999999999999999e-02 ]
avg_reprojection_error: 0.
per_view_reprojection_errors: !!opencv-matrix
   rows: 0
   cols: 1
   dt: d
   data: []
extrinsic_parameters: !!opencv-matrix
   rows: 0
   cols: 6
   dt: d
   data: []
view_names:
   []
camera_matrix_sigma: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0., 0., 0., 0., 0., 0., 0., 0., 0. ]
distortion_coefficients_sigma: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
intrinsics_sigma: !!opencv-matrix
   rows: 1
   cols: 9
   dt: d
   data: [ 0., 0., 0., 0., 0., 0., 0., 0., 0. ]
rejection_threshold: 0.
rejected_views:
   []
rejected_view_reasons:
   []
warnings:
   []
