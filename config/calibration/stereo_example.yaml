%YAML:1.0
---
# Example stereo calibration of a 640x480 pair (made-up but consistent values)
# in OpenCV FileStorage format, as a cv::stereoCalibrate + cv::stereoRectify
# program writes it. Read by xhmap::stereo::LoadOpenCvStereoCalibration:
#   K1, D1, K2, D2  camera matrices and plumb-bob distortion (k1 k2 p1 p2 k3);
#                   M1/M2 are accepted for K1/K2
#   R1, R2, P1, P2  rectification (CALIB_ZERO_DISPARITY, alpha 0)
#   image_width, image_height  [px]
# R, T (right camera relative to the left, T in metres) and Q are extra
# entries the reader ignores. Rectified geometry: f = P1[0,0] = 455.9 px,
# cx = 315.6, cy = 239.6, baseline B = -P2[0,3] / P2[0,0] = 0.1200 m.
image_width: 640
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 4.8819999999999999e+02, 0., 3.2239999999999998e+02, 0.,
       4.8760000000000002e+02, 2.3690000000000001e+02, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.8100000000000003e-01, 9.2100000000000001e-02,
       4.2000000000000002e-04, -3.1000000000000000e-04,
       -1.2699999999999999e-02 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 4.8689999999999998e+02, 0., 3.1680000000000001e+02, 0.,
       4.8630000000000001e+02, 2.4209999999999999e+02, 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.7600000000000002e-01, 8.8700000000000001e-02,
       -2.7000000000000000e-04, 5.5000000000000003e-04,
       -1.1900000000000001e-02 ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9997423514673134e-01, -2.3139137237013878e-03,
       -6.7952075751165197e-03, 2.2860338824776429e-03,
       9.9998895006292965e-01, -4.1077732566247678e-03,
       6.8046375214127867e-03, 4.0921333456943746e-03,
       9.9996847517953447e-01 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -1.1995000000000000e-01, 6.2000000000000000e-04,
       -1.0399999999999999e-03 ]
R1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9997047473451695e-01, -7.4468176412729259e-03,
       1.8959341345608956e-03, 7.4507145163435935e-03,
       9.9997012800081786e-01, -2.0566864670965028e-03,
       -1.8805617301522258e-03, 2.0707518068609318e-03,
       9.9999608772961368e-01 ]
R2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9994905866950734e-01, -5.1685570352212017e-03,
       8.6698376074699924e-03, 5.1506535587663325e-03,
       9.9998455938133102e-01, 2.0860888866235717e-03,
       -8.6804858092046182e-03, -2.0413272885533382e-03,
       9.9996024028409103e-01 ]
P1: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 4.5590612316385796e+02, 0., 3.1559122085571289e+02, 0., 0.,
       4.5590612316385796e+02, 2.3960218811035156e+02, 0., 0., 0., 1.,
       0. ]
P2: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 4.5590612316385796e+02, 0., 3.1559122085571289e+02,
       -5.4688725389939087e+01, 0., 4.5590612316385796e+02,
       2.3960218811035156e+02, 0., 0., 0., 1., 0. ]
Q: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., -3.1559122085571289e+02, 0., 1., 0.,
       -2.3960218811035156e+02, 0., 0., 0., 4.5590612316385796e+02, 0.,
       0., 8.3363823148770919e+00, 0. ]
