%YAML:1.0
---
# Side-window camera of the Clarkson flume: PLACEHOLDER geometry, not a measured calibration.
# Made by 'wavetank synth video' (960x420, ideal lens, window x 14.1-15.1 m at 1.04 mm/px, z up
# from calm water) so runs have a loadable file; replace with 'wavetank calibrate camera' and
# 'wavetank calibrate window' from images taken at the tank (see docs/video.md).
image_width: 960
image_height: 420
Camera_Matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 960., 0., 4.7950000000000000e+02, 0., 960.,
       2.0950000000000000e+02, 0., 0., 1. ]
Distortion_Coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
Avg_Reprojection_Error: 0.
window_homography: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.0416666666666667e-03, 0., 1.4100520833333333e+01, 0.,
       -1.0416666666666667e-03, 1.5822916666666667e-01, 0., 0., 1. ]
water_homography: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.0e-03, 0., 14.1, 0., -1.1e-03, 0.158, 0., 0., 1. ]
