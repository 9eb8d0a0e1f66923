# Pressure depth of the vehicle's depth sensor.
Header header                 # stamp = sample time; frame_id = depth sensor frame
float64 depth                 # depth below the sea surface, positive down (m)
float64 variance              # (m^2); 0 = use the estimator's configured value
