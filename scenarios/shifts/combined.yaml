# Combined shift: adverse road and weather, unseen driver behaviour, and camera and lidar
# corruption, all switched on at step 400. At intensity 1 on nominal-urban this gives the
# conditions of the combined-shift family.
name: combined
description: Adverse road, held-out drivers and camera and lidar corruption together, from step 400.
intensity: 1.0
at_step: 400

weather:
  friction: {low: 0.38, high: 0.82}
  visibility_m: {low: 150, high: 1000}
  rain_intensity: {low: 0.2, high: 0.8}

behaviour:
  eval_profiles: {hesitant: 0.4, erratic: 0.6, tailgater: 1.0}
  aggressive_probability: {low: 0.05, high: 0.45}

sensors:
  camera_dropout: {low: 0.05, high: 0.35}
  camera_luminance: {low: 0.35, high: 0.85}
  camera_blur: {low: 0.1, high: 0.6}
  lidar_dropout_scale: {low: 0.2, high: 0.8}
