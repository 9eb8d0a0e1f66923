# The water's sound speed by depth: a CTD cast, or a vehicle's CTD as it dives. can_nav turns
# each range's travel time into metres with the harmonic mean of this profile between the ship's
# transducer and the vehicle.
Header header          # stamp = when it was measured; frame_id unused
float64[] depth        # depth, positive down, strictly increasing (m)
float64[] sound_speed  # sound speed at each depth (m/s)
