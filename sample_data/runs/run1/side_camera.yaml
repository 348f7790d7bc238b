%YAML:1.0
---
image_width: 720
image_height: 320
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 720., 0., 3.5950000000000000e+02, 0., 720.,
       1.5950000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
avg_reprojection_error: 0.
window_homography: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.3888888888888889e-03, 0., 1.4100694444444445e+01, 0.,
       -1.3888888888888889e-03, 1.6152777777777780e-01, 0., 0., 1. ]
