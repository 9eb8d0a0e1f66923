# Overlay on nav_default.yaml for navigating with the un-identified prior model
# (remus_prior_model.yaml), whose steady speed is off on the benchmark dives: the filter carries
# that as a model velocity error (a body-frame surge and sway error, Gauss-Markov), trusts the
# model's surge dynamics more and lets the ship move more freely. The figures behind each key:
# docs/can_nav_prior_model.md.
# Usage: evaluate --config config/nav_prior_model.yaml, or as a launch overlay
# (can_nav.launch overlay:=..., can_bringup's nav_overlay:=...).
nav:
  q_accel_linear: 0.01      # surge (m/s^2/sqrt(Hz)); the defaults say 0.03
  q_ship_accel: 0.3         # ship acceleration (m/s^2/sqrt(Hz)); the defaults say 0.1
  # One ship noise, not the manoeuvre detector's two: the detector cost honesty on undulate_s.
  ship_manoeuvre_detection: false
  # The current's rate as stiff as a tide's: with the defaults' (a current that turns in half
  # an hour) the model's surge error traded with it.
  q_current_rate: 3.0e-6
  estimate_model_error: true
  model_error_sigma_surge_mps: 0.08  # the prior's surge error on the benchmark dives (m/s)
  model_error_tau_s: 2000.0   # a model error that lasts the dive (s)
  # One filter, not the bank of current hypotheses: with a model this far off, the still-water
  # member absorbed the model's errors into its compass bias and the mixture was over-confident.
  current_hypotheses: []
  # The range-rates at their TOA: the lag pays where it sharpens the bank's weights, and this
  # overlay runs one filter.
  range_rate_lag_s: 0.0
