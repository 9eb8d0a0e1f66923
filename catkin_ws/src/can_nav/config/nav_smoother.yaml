# Overlay for the smoother's model (can_tools smooth, and can_tools bound's smoothing bound):
# applied over a no-DVL dynamic-model variant that has no model-error state of its own, before
# the user's --config. The online filter never reads it. The figures behind each key:
# docs/can_tools_smoother_design.md, "The smoother's model".
nav:
  # A lasting error of the model's speed through the water: a model identified from a DVL
  # inherits the DVL's scale-factor error (a few tenths of a percent), and payload, trim or
  # fouling change the drag after identification. Online it barely matters (the filter forgets
  # within minutes); over the whole dive the ranges of every leg observe it, and without it the
  # smoother leaves a ramp of ~1 m along each leg.
  estimate_model_error: true
  # Level frame: along and across the heading, horizontal. In the body frame a surge error
  # also moves the depth by sin(pitch) times it, and on an undulating dive the depth readings
  # and the model's heave error then drag the slow state around (smoothed RMSE 0.35 -> 6.9 m on
  # undulate_s).
  model_error_level: true
  model_error_sigma_surge_mps: 0.01  # 0.8 % of 1.3 m/s
  model_error_sigma_sway_mps: 0.005
  model_error_tau_s: 3000.0          # lasts the dive
  # The fast part of the model's error, with the lasting part now a state of its own: half the
  # filter's 0.03.
  q_accel_linear: 0.015
