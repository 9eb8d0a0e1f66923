# Micro-Modem driver, ship role. Same keys as the vehicle file; vehicle/* is unused here.
role: ship                    # required: ship | vehicle
modem_id: 1                   # required: own acoustic id, 1-127 (NVRAM SRC)
transport: serial             # serial | replay
port: /dev/ttyUSB0            # serial device or symlink
baud: 19200                   # bit/s
# url: serial:///dev/ttyUSB0?baud=19200  # optional; replaces transport, port, baud and replay/* (README)
reconnect_period_s: 1.0       # s
frame_id: ship_modem          # frame of the ship transducer
mm2: false                    # MM2 clock commands
clock_mode_format: legacy     # legacy | bitfield
require_checksum: true
max_line_length: 1024         # bytes
set_clock: true               # host clock must be GPS/PPS disciplined
allowed_clock_skew_s: 1.0     # s
keepalive_period_s: 10.0      # s
diagnostics_period_s: 1.0     # s
nvram: ["SRC,1", "SNV,1", "CST,1", "XST,1", "REV,1", "TOA,0"]
ship:
  snv_launch_delay_s: 1.0     # s; TOL = floor(time $CCCYC sent) + this (SNV: next PPS edge) [uncertain]
  tol_offset_s: 0.0           # s; fixed extra launch latency (TXD/PAD), measure with $CAXST [uncertain]
  tol_check_tolerance_s: 0.01 # s; $CAXST time vs sent TOL beyond this counts tol_mismatch
  transducer_depth_m: 1.0     # m, positive down
  max_fix_age_s: 2.0          # s; older GPS fixes go out flagged invalid
  # uplink_accepted_src: [2, 3, 4]  # vehicles whose data frames go to modem/uplink (default: the status slots' senders)
tdma:
  enabled: true
  ship_id: 1
  vehicle_id: 2
  cycle_s: 30.0               # s
  max_skew_s: 2.0             # s
  # vehicle_ids: [2, 3, 4]    # fleet plan, as in the vehicle file (slot_s, can_slots, can_rate, status_rate)
