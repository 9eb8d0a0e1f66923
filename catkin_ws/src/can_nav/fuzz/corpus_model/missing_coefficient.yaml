propeller_speed_unit: rad_s
geometry: {rho_kg_m3: 1025, fin_area_m2: 0.1, fin_stall_angle_deg: 20, fins: []}
coefficients: {m_11: 1}
