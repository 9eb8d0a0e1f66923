# can_nav overlay for the vehicle stack (vehicle.launch, sim.launch): the values that follow
# from the micromodem driver's timing rather than from the benchmark dives. Filter keys go
# under `nav:` (can_nav's launch overlay convention).
nav:
  # The ship driver sends $CCCYC at the TDMA CAN slots (5, 10, 15 s of each 30 s cycle) and the
  # modem launches (SNV=1) on the next PPS edge: TOL = slot + ship/snv_launch_delay_s (1.0 s).
  # The filter clones the ship at these times; a TOL without a clone still works but through a
  # rebuilt clone (counted as no_clone:range). Change both together.
  tol_slots_s: [6.0, 11.0, 16.0]
