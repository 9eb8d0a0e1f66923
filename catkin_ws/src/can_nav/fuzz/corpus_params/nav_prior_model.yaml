# Overlay on nav_default.yaml for navigating with the un-identified prior model
# (remus_prior_model.yaml). Its steady speed is 0.08 m/s off on the benchmark dives (held-out
# open-loop surge RMSE): the filter carries that as a model velocity error (a body-frame surge and
# sway error, Gauss-Markov, see can_nav/README.md), trusts the model's surge dynamics more and
# lets the ship move more freely. With these, can_dyn on lawnmower_a / lawnmower_current_a /
# undulate_s is 2.97 / 3.32 / 4.64 m XY RMSE with truth inside 3 sigma 100 / 100 / 99.8 % of the
# time (mean NEES 1.42 / 1.70 / 3.79; measured 2026-12-24 with the yaw started anti-correlated
# with the compass bias; 2.91 / 3.52 / 4.71 m before, 2.81 / 3.55 / 4.76 m with the narrower
# surge prior at the start); without the model error 3.63 / 3.02 / 7.87 m, 91 / 99 / 65 %.
# Usage: evaluate --config config/nav_prior_model.yaml, or as a launch overlay
# (can_nav.launch overlay:=..., can_bringup's nav_overlay:=...).
nav:
  q_accel_linear: 0.01      # surge (m/s^2/sqrt(Hz)); the defaults say 0.03
  q_ship_accel: 0.3         # ship acceleration (m/s^2/sqrt(Hz)); the defaults say 0.1
  # One ship noise, not the manoeuvre detector's two: with it on, 2.86 / 3.23 / 4.53 m but
  # undulate_s 95.0 % inside 3 sigma (mean NEES 4.4) instead of 99.7 % (measured 2026-12-24).
  ship_manoeuvre_detection: false
  # The current's rate as stiff as a tide's: with the defaults' 6e-6 (a current that turns in
  # half an hour) the model's surge error traded with it, 3.05 / 3.91 / 4.54 m.
  q_current_rate: 3.0e-6
  estimate_model_error: true
  model_error_sigma_surge_mps: 0.08  # the prior's surge error on the benchmark dives (m/s)
  model_error_tau_s: 2000.0   # a model error that lasts the dive (s)
  # One filter, not the bank of current hypotheses: with a model this far off, the still-water
  # member took 92-98 % of the weight on undulate_s while its compass bias ran to 5-7 deg,
  # absorbing the model's errors, and the mixture was overconfident. Measured (evaluate,
  # no DVL, this overlay): the bank 2.10 / 2.44 / 6.28 m XY RMSE on lawnmower_a /
  # lawnmower_current_a / undulate_s with truth inside 3 sigma 99.9 / 100 / 71.9 %; one filter
  # 2.81 / 3.55 / 4.76 m, 100 / 100 / 99.7 %. Honest first.
  current_hypotheses: []
  # The range-rates at their TOA: the lag (10 s for can_dyn) pays where it sharpens the bank's
  # weights; one filter with this model measured 2.91 / 3.52 / 4.71 m at once against
  # 2.96 / 3.67 / 4.77 m with it.
  range_rate_lag_s: 0.0
