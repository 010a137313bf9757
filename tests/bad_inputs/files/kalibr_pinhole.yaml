cam0:
  camera_model: pinhole
  intrinsics: [461.6, 460.3, 366.3, 249.0]
  distortion_model: radtan
  distortion_coeffs: [-0.27, 0.06, 0.0, 0.0]
  resolution: [752, 480]
