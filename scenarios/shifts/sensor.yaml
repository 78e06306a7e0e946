# Sensor shift: camera frame loss, attenuation and localised blur, and range-dependent
# lidar dropout. Road, weather and drivers stay the family's own.
name: sensor
description: Camera dropout (up to 35 %), attenuation and blur plus lidar dropout, from step 400.
intensity: 1.0
at_step: 400

sensors:
  camera_dropout: {low: 0.05, high: 0.35}    # frame loss, up to the grid's 35 %
  camera_luminance: {low: 0.35, high: 0.85}  # attenuated
  camera_blur: {low: 0.1, high: 0.6}         # localised blur
  lidar_dropout_scale: {low: 0.2, high: 0.8} # range-dependent dropout
