image_width: 1280
image_height: 720
camera_name: camera
camera_matrix:
  rows: 3
  cols: 3
  data: [915.29999999999995, 0, 642.70000000000005, 0, 914.10000000000002, 357.89999999999998, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.20999999999999999, 0.12, 0.00080000000000000004, -0.00050000000000000001, -0.029999999999999999]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [915.29999999999995, 0, 642.70000000000005, 0, 0, 914.10000000000002, 357.89999999999998, 0, 0, 0, 1, 0]
