%YAML:1.0
---
generator: furrow calibrate lidar
target: "chessboard 8x5, 0.100 m squares, 0.050 m margin (1.000 x 0.700 m)"
camera_from_lidar: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ -1.7674391266674024e-02, -9.9983866591895132e-01,
       3.2028154431727757e-03, 3.0715121968575732e-02,
       -1.0418462611819947e-02, -3.0189740971042541e-03,
       -9.9994116898555840e-01, -1.2609018711543768e-01,
       9.9978951361281954e-01, -1.7706719877253429e-02,
       -1.0363423229312274e-02, -5.1732432070109961e-02, 0., 0., 0., 1. ]
camera_from_lidar_sigma: !!opencv-matrix
   rows: 1
   cols: 6
   dt: d
   data: [ 9.2172866119363556e-04, 4.7516660590061696e-04,
       1.8973524017331742e-03, 1.1633987084973458e-03,
       3.0600720027320646e-03, 3.1006311041553226e-04 ]
camera_from_lidar_sigma_order: "rotation vector x y z (rad, left perturbation in the camera frame), translation x y z (m); -1 = unconstrained"
camera_from_lidar_covariance: !!opencv-matrix
   rows: 6
   cols: 6
   dt: d
   data: [ 8.4958372486581190e-07, -1.4104281703330078e-07,
       -1.3118833756537522e-07, 4.1892587298155206e-07,
       2.3629951767106208e-06, 7.9295267980537912e-08,
       -1.4104281703330078e-07, 2.2578330336311224e-07,
       -6.9222686220276341e-08, -4.6097496429761655e-07,
       -6.0384999955598930e-07, -5.1802010606459370e-08,
       -1.3118833756537522e-07, -6.9222686220276341e-08,
       3.5999461363626446e-06, 4.9329781274675092e-07,
       9.7266194540848602e-07, 7.4495034024020303e-08,
       4.1892587298155206e-07, -4.6097496429761655e-07,
       4.9329781274675092e-07, 1.3534965549332921e-06,
       1.8491483879886622e-06, 1.5460399805429229e-07,
       2.3629951767106208e-06, -6.0384999955598930e-07,
       9.7266194540848602e-07, 1.8491483879886622e-06,
       9.3640406619046283e-06, 3.9825867755065055e-07,
       7.9295267980537912e-08, -5.1802010606459370e-08,
       7.4495034024020303e-08, 1.5460399805429229e-07,
       3.9825867755065055e-07, 9.6139132440554542e-08 ]
rotation_sigma_deg: 1.2388764161535527e-01
translation_sigma_m: 3.2884154769856067e-03
range_offset_estimated: 0
range_offset_m: 0.
range_offset_sigma_m: 0.
intrinsics_uncertainty_included: 0
pixel_sigma_px: 4.4609081470857945e-02
lidar_plane_sigma_m: 1.9041514296183025e-02
poses_used: 10
warnings:
   - "3 poses have fewer than 7 rings on the board: expect a larger sigma"
poses:
   -
      name: "image_000.png + cloud_000.pcd"
      used: 1
      rings: 9
      lidar_points: 1161
      plane_rms_mm: 1.9910991100002970e+01
      width_error_mm: 2.6319563537661850e+01
      height_error_mm: 3.9137385921196085e+01
      image_rms_px: 5.1152299205833814e-02
      normal_angle_deg: 2.5140777924058527e-01
      centroid_distance_m: 9.8481604324988144e-05
      corner_reprojection_px: 9.7085520507549496e+00
      leave_one_out_rotation_deg: 3.9264385268583245e-02
      leave_one_out_translation_m: 1.1759859677462582e-03
      warnings:
         []
   -
      name: "image_001.png + cloud_001.pcd"
      used: 1
      rings: 8
      lidar_points: 651
      plane_rms_mm: 1.9554797736727132e+01
      width_error_mm: 2.1846992227999351e+01
      height_error_mm: 9.8790537081229417e+01
      image_rms_px: 4.4755848247064842e-02
      normal_angle_deg: 1.4526411099185357e-01
      centroid_distance_m: 1.1793826310006056e-05
      corner_reprojection_px: 3.5813579155655262e+00
      leave_one_out_rotation_deg: 2.9276777597346936e-02
      leave_one_out_translation_m: 4.1439773980439157e-04
      warnings:
         []
   -
      name: "image_002.png + cloud_002.pcd"
      used: 1
      rings: 6
      lidar_points: 517
      plane_rms_mm: 1.9334610806226074e+01
      width_error_mm: 2.0894048854551706e+01
      height_error_mm: 2.6029306492263760e+01
      image_rms_px: 4.5515335067387586e-02
      normal_angle_deg: 1.3215137929968390e-01
      centroid_distance_m: 4.1937486738836136e-04
      corner_reprojection_px: 3.9977419852566514e+00
      leave_one_out_rotation_deg: 2.9092335524632518e-02
      leave_one_out_translation_m: 2.3941718596014693e-04
      warnings:
         - "only 6 rings on the board (7 or more recommended): bring it closer"
   -
      name: "image_003.png + cloud_003.pcd"
      used: 1
      rings: 7
      lidar_points: 590
      plane_rms_mm: 1.8140944465559986e+01
      width_error_mm: 2.5667950503931891e+01
      height_error_mm: 1.1581042942273456e+02
      image_rms_px: 7.3351720168766177e-02
      normal_angle_deg: 3.0642562874997964e-01
      centroid_distance_m: 1.4163141932819080e-04
      corner_reprojection_px: 5.1006594823984175e+00
      leave_one_out_rotation_deg: 3.3965871714502598e-02
      leave_one_out_translation_m: 9.9592107342698789e-04
      warnings:
         []
   -
      name: "image_004.png + cloud_004.pcd"
      used: 1
      rings: 7
      lidar_points: 586
      plane_rms_mm: 2.0526202562580849e+01
      width_error_mm: 2.2531805937292759e+01
      height_error_mm: 8.1178865791633797e+01
      image_rms_px: 3.7865150923658310e-02
      normal_angle_deg: 2.7932356983082945e-01
      centroid_distance_m: 1.1959967803461691e-05
      corner_reprojection_px: 1.6099147524477040e+01
      leave_one_out_rotation_deg: 2.1983911687507129e-02
      leave_one_out_translation_m: 1.9889329283694364e-04
      warnings:
         []
   -
      name: "image_005.png + cloud_005.pcd"
      used: 1
      rings: 8
      lidar_points: 689
      plane_rms_mm: 1.9969784543399324e+01
      width_error_mm: 1.5462633018814120e+01
      height_error_mm: 1.0264903430160244e+02
      image_rms_px: 4.0109869585905629e-02
      normal_angle_deg: 2.2843220206567844e-01
      centroid_distance_m: 2.1569919211093347e-04
      corner_reprojection_px: 3.2269442201881597e+00
      leave_one_out_rotation_deg: 1.7417171159758757e-02
      leave_one_out_translation_m: 1.9002656182878845e-04
      warnings:
         []
   -
      name: "image_006.png + cloud_006.pcd"
      used: 1
      rings: 8
      lidar_points: 879
      plane_rms_mm: 1.8910772261073330e+01
      width_error_mm: 2.5676447767106758e+01
      height_error_mm: 7.4174230065599417e+01
      image_rms_px: 7.0544997344011290e-02
      normal_angle_deg: 1.7946109825933976e-01
      centroid_distance_m: 2.2295072670838918e-04
      corner_reprojection_px: 2.4202241414322918e+00
      leave_one_out_rotation_deg: 1.1031400557249774e-02
      leave_one_out_translation_m: 1.0741120659320827e-04
      warnings:
         []
   -
      name: "image_007.png + cloud_007.pcd"
      used: 1
      rings: 6
      lidar_points: 375
      plane_rms_mm: 1.8058538043628371e+01
      width_error_mm: 2.0214096034624205e+01
      height_error_mm: 1.4080033098104350e+01
      image_rms_px: 9.2374393711686750e-02
      normal_angle_deg: 2.4707129398836172e-01
      centroid_distance_m: 4.0731669057051702e-04
      corner_reprojection_px: 1.3368577144251464e+01
      leave_one_out_rotation_deg: 1.3126843243641880e-02
      leave_one_out_translation_m: 3.4214260720763804e-04
      warnings:
         - "only 6 rings on the board (7 or more recommended): bring it closer"
   -
      name: "image_008.png + cloud_008.pcd"
      used: 1
      rings: 10
      lidar_points: 1084
      plane_rms_mm: 1.7318719964312752e+01
      width_error_mm: 2.7724165695542482e+01
      height_error_mm: 8.9167211765172283e+01
      image_rms_px: 7.3121210903645359e-02
      normal_angle_deg: 1.5926468320504997e-01
      centroid_distance_m: 1.2459595976557075e-04
      corner_reprojection_px: 4.6052900564341286e+00
      leave_one_out_rotation_deg: 5.8360969988490149e-02
      leave_one_out_translation_m: 1.1232814080368999e-03
      warnings:
         []
   -
      name: "image_009.png + cloud_009.pcd"
      used: 1
      rings: 6
      lidar_points: 506
      plane_rms_mm: 1.8438004757984164e+01
      width_error_mm: 2.8695471567135922e+01
      height_error_mm: 4.9430502146087242e+01
      image_rms_px: 5.3327061460743452e-02
      normal_angle_deg: 2.1255599106827175e-01
      centroid_distance_m: 9.7797113532080166e-05
      corner_reprojection_px: 5.1021150074427331e+00
      leave_one_out_rotation_deg: 1.2118640495069383e-02
      leave_one_out_translation_m: 7.0955235161736425e-04
      warnings:
         - "only 6 rings on the board (7 or more recommended): bring it closer"
