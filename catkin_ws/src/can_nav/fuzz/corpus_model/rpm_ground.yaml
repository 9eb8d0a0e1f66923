# CAN-DYN vehicle model (can_nav). Prior: Prestero (2001) REMUS 100 scaled to the 1.6 m benchmark hull; thrust balances drag at 1.3 m/s, 780 rpm.
# Body frame FRD, origin at the reference point of cg/cb/fin positions. Sign
# convention: M nu_dot + C nu + D nu + g = tau, so drag coefficients are >= 0.
format_version: 1
propeller_speed_unit: rpm   # thrust_coeff in N/(rad/s)^2, advance in N/((rad/s)(m/s))
geometry:
  rho_kg_m3: 1025
  fin_area_m2: 0.00665
  fin_stall_angle_deg: 20   # smooth saturation of the angle of attack
  thrust_inflow: ground   # propeller advance speed: water (real propellers) or ground (the benchmark simulator's)
  # roll_position_deg: span axis (0 stbd, 90 bottom, 180 port, -90 top); sign maps the
  # command so that +rudder turns to starboard and +elevator pitches nose down.
  fins:
    - {name: top, position_m: [-0.8, 0, -0.135], roll_position_deg: -90, sign: -1}
    - {name: bottom, position_m: [-0.8, 0, 0.135], roll_position_deg: 90, sign: 1}
    - {name: port, position_m: [-0.8, -0.135, 0], roll_position_deg: 180, sign: 1}
    - {name: starboard, position_m: [-0.8, 0.135, 0], roll_position_deg: 0, sign: -1}
coefficients:
  m_11: 38.1   # kg
  m_22: 80   # kg
  m_33: 80   # kg
  m_44: 0.28   # kg m^2
  m_55: 14.5   # kg m^2
  m_66: 14.5   # kg m^2
  d_11: 2   # kg/m
  d_22: 160   # kg/m
  d_33: 160   # kg/m
  d_44: 0.13   # kg m^2/rad^2
  d_55: 20   # kg m^2/rad^2
  d_66: 20   # kg m^2/rad^2
  dl_11: 0   # kg/s
  dl_22: 30   # kg/s
  dl_33: 30   # kg/s
  dl_44: 0.5   # kg m^2/(s rad)
  dl_55: 5   # kg m^2/(s rad)
  dl_66: 5   # kg m^2/(s rad)
  fin_lift_slope: 3   # fin C_L per rad
  fin_drag0: 0.03   # fin C_D at alpha = 0
  fin_drag_alpha2: 0.5   # fin C_D growth per rad^2
  thrust_coeff: 0.002948381657   # N/(rad/s)^2: thrust = beta w|w|
  thrust_advance_coeff: 0.1469122552   # N/((rad/s)(m/s)): thrust loss - k u |w|
  weight: 362.97   # N, W = m g
  buoyancy: 362.97   # N, B = rho g V
  cg_x: 0   # m
  cg_y: 0   # m
  cg_z: 0.02   # m
  cb_x: 0   # m
  cb_y: 0   # m
  cb_z: 0   # m
