# Weather shift: wet to icy roads in rain with reduced visibility. The ranges are the
# conditions at full intensity (1); apply_shift interpolates each range's low and high
# linearly from the family's own range (intensity 0) to these.
name: weather
description: Wet to icy road (friction 0.38-0.82), rain and reduced visibility, from step 400.
intensity: 1.0
at_step: 400              # unannounced, 20 s into the ego's drive at 20 Hz

weather:
  friction: {low: 0.38, high: 0.82}          # the SPEC's adverse band
  visibility_m: {low: 80, high: 600}         # heavy rain / spray to light rain
  rain_intensity: {low: 0.3, high: 1.0}
