header:
  seq: 0
  frame_id: camera_depth_optical_frame
height: 240
width: 320
distortion_model: plumb_bob
D: [0.0, 0.0, 0.0, 0.0, 0.0]
K: [285.2, 0.0, 159.5, 0.0, 285.2, 119.5, 0.0, 0.0, 1.0]
