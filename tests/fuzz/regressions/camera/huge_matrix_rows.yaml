%YAML:1.0
---
image_width: 64
image_height: 48
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 64., 0., 3.1500000000000000e+01, 0., 64.,
       2.3500000000000000e+01, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 1.0000000000000001e-01, 0., 0., 0., 0. ]
avg_reprojection_error: 0.
window_homography: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.5625000000000000e-02, 0., 1.4107812500000000e+01, 0.,
       -1.5625000000000000e-02, 3.0718750000000000e-01, 0., 0., 1. ]
