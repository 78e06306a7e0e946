# Driver behaviour profiles of the background traffic.
#
# Each profile is a distribution over SUMO vType parameters: every parameter is a uniform
# range {low, high}, and each background vehicle draws its own values from it. The SUMO
# attribute a key sets is given on its first use below. Units: seconds, metres, m/s^2.
#
#   split: train  - may be used by training episodes of any family;
#   split: eval   - held out: never used in training; behaviour-shift families
#                   (behaviour, combined) evaluate only on these.
#   aggressive: true - selected by a family's behaviour.aggressive_probability.
#
# Values are checked against SUMO's meaning: time_headway_s must not be below the largest
# response delay (action_step_s), and action_step_s is rounded to the 0.05 s step.
profiles:
  # ---- training profiles -------------------------------------------------------------
  nominal:
    split: train
    description: Ordinary driver, close to SUMO's Krauss defaults.
    time_headway_s: {low: 1.0, high: 1.4}            # tau
    min_gap_m: {low: 2.0, high: 3.0}                 # minGap
    junction_gap_s: {low: 0.8, high: 1.2}            # jmTimegapMinor
    drive_after_red_s: {low: -1, high: -1}           # jmDriveAfterRedTime; -1: never
    accel_noise: {low: 0.3, high: 0.5}               # sigma
    action_step_s: {low: 0.2, high: 0.4}             # actionStepLength (response delay)
    lane_change_assertiveness: {low: 0.9, high: 1.3} # lcAssertive
    speed_factor: {low: 0.95, high: 1.1}             # speedFactor
    accel_mps2: {low: 2.2, high: 2.8}                # accel
    decel_mps2: {low: 4.0, high: 4.8}                # decel
  cautious:
    split: train
    description: Keeps long gaps, waits for generous gaps at junctions, drives a bit slow.
    time_headway_s: {low: 1.6, high: 2.2}
    min_gap_m: {low: 2.8, high: 4.0}
    junction_gap_s: {low: 1.4, high: 2.2}
    drive_after_red_s: {low: -1, high: -1}
    accel_noise: {low: 0.2, high: 0.4}
    action_step_s: {low: 0.3, high: 0.6}
    lane_change_assertiveness: {low: 0.6, high: 0.9}
    speed_factor: {low: 0.85, high: 0.98}
    accel_mps2: {low: 1.6, high: 2.2}
    decel_mps2: {low: 3.2, high: 4.0}
  aggressive:
    split: train
    aggressive: true
    description: Short headways and gaps, late through amber/red, fast and assertive.
    time_headway_s: {low: 0.6, high: 0.9}
    min_gap_m: {low: 1.0, high: 1.8}
    junction_gap_s: {low: 0.4, high: 0.8}
    drive_after_red_s: {low: 0.5, high: 2.0}
    accel_noise: {low: 0.4, high: 0.6}
    action_step_s: {low: 0.1, high: 0.3}
    lane_change_assertiveness: {low: 1.5, high: 2.5}
    speed_factor: {low: 1.1, high: 1.3}
    accel_mps2: {low: 2.8, high: 3.5}
    decel_mps2: {low: 4.8, high: 6.0}

  # ---- held-out evaluation profiles (never used in training) ----------------------------
  hesitant:
    split: eval
    description: Very long headways and accepted gaps, slow to respond, slow and timid.
    time_headway_s: {low: 2.2, high: 3.0}
    min_gap_m: {low: 3.5, high: 5.0}
    junction_gap_s: {low: 2.4, high: 3.5}
    drive_after_red_s: {low: -1, high: -1}
    accel_noise: {low: 0.3, high: 0.5}
    action_step_s: {low: 0.6, high: 1.0}
    lane_change_assertiveness: {low: 0.3, high: 0.6}
    speed_factor: {low: 0.75, high: 0.9}
    accel_mps2: {low: 1.2, high: 1.8}
    decel_mps2: {low: 2.6, high: 3.4}
  tailgater:
    split: eval
    aggressive: true
    description: Follows far closer than any training driver, forces gaps, runs reds.
    time_headway_s: {low: 0.35, high: 0.6}
    min_gap_m: {low: 0.6, high: 1.2}
    junction_gap_s: {low: 0.2, high: 0.5}
    drive_after_red_s: {low: 1.0, high: 3.0}
    accel_noise: {low: 0.2, high: 0.4}
    action_step_s: {low: 0.05, high: 0.15}
    lane_change_assertiveness: {low: 2.5, high: 4.0}
    speed_factor: {low: 1.15, high: 1.35}
    accel_mps2: {low: 3.0, high: 3.6}
    decel_mps2: {low: 5.5, high: 7.0}
  erratic:
    split: eval
    description: Strongly noisy speed keeping with widely varying headway and gap choice.
    time_headway_s: {low: 0.8, high: 2.0}
    min_gap_m: {low: 1.5, high: 3.5}
    junction_gap_s: {low: 0.6, high: 2.0}
    drive_after_red_s: {low: -1, high: -1}
    accel_noise: {low: 0.7, high: 0.95}
    action_step_s: {low: 0.3, high: 0.8}
    lane_change_assertiveness: {low: 0.8, high: 2.0}
    speed_factor: {low: 0.85, high: 1.2}
    accel_mps2: {low: 1.8, high: 3.2}
    decel_mps2: {low: 3.5, high: 6.0}
