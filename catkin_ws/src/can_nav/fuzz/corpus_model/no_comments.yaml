format_version: 1
propeller_speed_unit: rad_s
geometry:
  rho_kg_m3: 1025
  fin_area_m2: 0.00665
  fin_stall_angle_deg: 20
  thrust_inflow: water
  fins:
    - {name: top, position_m: [-0.8, 0, -0.135], roll_position_deg: -90, sign: -1}
    - {name: bottom, position_m: [-0.8, 0, 0.135], roll_position_deg: 90, sign: 1}
    - {name: port, position_m: [-0.8, -0.135, 0], roll_position_deg: 180, sign: 1}
    - {name: starboard, position_m: [-0.8, 0.135, 0], roll_position_deg: 0, sign: -1}
coefficients:
  m_11: 38.1
  m_22: 80
  m_33: 80
  m_44: 0.28
  m_55: 14.5
  m_66: 14.5
  d_11: 2
  d_22: 160
  d_33: 160
  d_44: 0.13
  d_55: 20
  d_66: 20
  dl_11: 0
  dl_22: 30
  dl_33: 30
  dl_44: 0.5
  dl_55: 5
  dl_66: 5
  fin_lift_slope: 3
  fin_drag0: 0.03
  fin_drag_alpha2: 0.5
  thrust_coeff: 0.002948381657
  thrust_advance_coeff: 0.1469122552
  weight: 362.97
  buoyancy: 362.97
  cg_x: 0
  cg_y: 0
  cg_z: 0.02
  cb_x: 0
  cb_y: 0
  cb_z: 0
