# One one-way-travel-time (OWTT) acoustic range from a ship modem to a vehicle modem.
# The range refers to the ship transducer at time of launch (TOL) and the vehicle at time of
# arrival (TOA). Both times are UTC on a GPS/PPS-disciplined clock.
Header header                 # stamp = TOA; frame_id = the receiving modem's frame
time tol                      # time of launch, UTC (s)
time toa                      # time of arrival, UTC (s)
uint8 src                     # acoustic source id (the ship modem)
uint8 dest                    # acoustic destination id (this vehicle modem; 255 = broadcast)
float64 travel_time           # toa - tol (s)
float64 sound_speed           # sound speed used for range (m/s)
float64 range                 # slant range = travel_time * sound_speed (m)
float64 range_variance        # (m^2); 0 = use the estimator's configured value
float64 range_rate            # d(range)/dt, positive when opening (m/s)
float64 range_rate_variance   # (m^2/s^2); 0 = use the estimator's configured value
bool range_rate_valid         # false when the modem reported no Doppler
float64 ship_latitude         # ship transducer at TOL, WGS-84 (deg)
float64 ship_longitude        # ship transducer at TOL, WGS-84 (deg)
float64 ship_depth            # ship transducer depth, positive down (m)
bool ship_position_valid      # false when the packet carried no valid position
uint8 clock_mode              # receiving modem clock mode (see micromodem_driver README)
