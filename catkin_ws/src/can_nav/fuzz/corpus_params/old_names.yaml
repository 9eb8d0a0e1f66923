estimator: can_kin_dvl
sigma_range: 2.5
tol_slots: [5, 10]
