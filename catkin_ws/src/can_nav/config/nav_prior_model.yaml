# Overlay on nav_default.yaml for navigating with the un-identified prior model
# (remus_prior_model.yaml). Its steady speed is 0.08 m/s off on the benchmark dives (held-out
# open-loop surge RMSE), and the filter does best with it when it trusts the model's surge more
# and lets the ship move more freely: with these, can_dyn on lawnmower_a / lawnmower_current_a
# is 2.65 / 2.95 m RMSE; with the defaults (tuned for identified models) 6.7 / 5.2 m.
# Usage: evaluate --config config/nav_prior_model.yaml, or as a launch overlay
# (can_nav.launch overlay:=..., can_bringup's nav_overlay:=...).
nav:
  q_accel_linear: 0.01      # surge (m/s^2/sqrt(Hz)); the defaults say 0.03
  q_ship_accel: 0.3         # ship acceleration (m/s^2/sqrt(Hz)); the defaults say 0.1
