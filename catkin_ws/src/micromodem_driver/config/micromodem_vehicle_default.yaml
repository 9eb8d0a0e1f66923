# Micro-Modem driver, vehicle role. Every key is read under the driver's private namespace.
role: vehicle                 # required: ship | vehicle
modem_id: 2                   # required: own acoustic id, 1-127 (NVRAM SRC)
transport: serial             # serial | replay
port: /dev/ttyUSB0            # serial device or symlink
baud: 19200                   # bit/s; modem default is 19200 (BR1 = 3)
# url: serial:///dev/ttyUSB0?baud=19200  # optional; replaces transport, port, baud and replay/* (README)
reconnect_period_s: 1.0       # s between reopen attempts after EIO/unplug
frame_id: vehicle_modem       # frame of this modem's transducer (OwttRange header)
mm2: false                    # true: MM2 clock commands ($CCTMS/$CCTMQ) instead of $CCCLK/$CCCFQ
clock_mode_format: legacy     # legacy (MM1, MM2 < 2.0.26038: 0-3) | bitfield (newer MM2)
require_checksum: true        # reject lines without *hh
max_line_length: 1024         # bytes; longer lines are dropped and counted
set_clock: true               # set the modem clock from the host (must be GPS/PPS disciplined)
allowed_clock_skew_s: 1.0     # s; larger modem-host skew in a clock reply triggers a re-set
keepalive_period_s: 10.0      # s between keep-alive queries
diagnostics_period_s: 1.0     # s between /diagnostics messages
toa_age_warn_s: 120.0         # s without a TOA before diagnostics go WARN
# NVRAM written at connect, NAME,VALUE (SNV=1 synchronous launch, CST/XST statistics, REV reboots)
nvram: ["SRC,2", "SNV,1", "CST,1", "XST,1", "REV,1", "TOA,0"]
vehicle:
  accepted_src: [1]           # CAN packets are accepted only from these modem ids
  # Clocks that lost PPS (README "Clock faults"): a range is kept with its variance inflated by
  # (c * clock_drift * age)^2 per unsynced clock, age = time since that clock was last seen
  # PPS-synced; refused past max_unsynced_age_s or when the clock was never seen synced.
  require_pps: false          # true: reject every ping whose receiver clock is not PPS-synced
  clock_drift: 1.0e-6         # s/s, rate error of a free-running clock (TCXO ~1 ppm; OCXO 1e-8)
  max_unsynced_age_s: 600.0   # s; older last sync = refused (0.9 m clock SD at 1e-6 and 1500 m/s)
  unsynced_range_sigma_m: 1.0 # m, base SD under the clock term when range_sigma_m is 0 (= can_nav sigma_range_m)
  require_utc_good: false     # true: also reject when the modem's whole second is not UTC
  host_rx_latency_s: 0.1      # s, TOA to the host reading $CACST; used when UTC is not good
  max_host_error_s: 0.45      # s (< 0.5), refuse whole-second resolution beyond this
  min_travel_time_s: 0.0      # s
  max_travel_time_s: 7.0      # s (about 10 km at 1500 m/s)
  require_sender_sync: false  # true: drop packets whose sender flags lack PPS sync (else inflated)
  doppler_positive_closing: true  # modem Doppler sign assumption, see README (uncertain)
  max_abs_doppler_mps: 3.0    # m/s; larger |dop| marks range-rate invalid
  range_sigma_m: 0.0          # m, published range SD; 0 = let the estimator decide
  range_rate_sigma_mps: 0.0   # m/s, published range-rate SD; 0 = let the estimator decide
  pair_timeout_s: 3.0         # s, max gap between $CARXD and its $CACST
  # uplink_max_age_s: 30.0    # s; an older modem/uplink_payload is not sent (default: tdma/cycle_s)
sound_speed:
  source: param               # param | topic (std_msgs/Float64 on sound_speed) | ts
  value_mps: 1500.0           # m/s, for source param (and the start value for topic)
  formula: mackenzie          # ts only: mackenzie (1981) | unesco (Chen & Millero)
  temperature_c: 10.0         # degC (ITS-90), ts only
  salinity_psu: 35.0          # psu, ts only
  depth_m: 10.0               # m, positive down, ts only
  latitude_deg: 45.0          # deg, ts + unesco only (depth to pressure)
tdma:
  enabled: true
  ship_id: 1                  # ids used by the built-in paper Table 2 slots
  vehicle_id: 2
  cycle_s: 30.0               # s; cycles start at UTC midnight + k * cycle (:00 and :30)
  max_skew_s: 2.0             # s; a slot later than this (or a clock jump) re-syncs
  # Fleet plan (README "TDMA"): set vehicle_ids for can_slots CAN slots, then one status slot per
  # vehicle, each slot_s long; it must fit cycle_s. The same list on every modem of the fleet.
  # vehicle_ids: [2, 3, 4]    # modem ids, 1-8 of them, in slot order
  # slot_s: 5.0               # s
  # can_slots: 3
  # can_rate: 1               # CAN slots' rate (64-byte frame)
  # status_rate: 0            # status slots' rate (0: 32-byte frame)
  # slots: omit for paper Table 2. Each: offset_s (s), duration_s (s), type can|status|ping|reserved,
  # src, dest (0 = broadcast), rate (0-6). Example = Table 2:
  # slots:
  #   - {offset_s: 0,  duration_s: 5, type: status,   src: 2, dest: 1, rate: 1}
  #   - {offset_s: 5,  duration_s: 5, type: can,      src: 1, dest: 0, rate: 1}
  #   - {offset_s: 10, duration_s: 5, type: can,      src: 1, dest: 0, rate: 1}
  #   - {offset_s: 15, duration_s: 5, type: can,      src: 1, dest: 0, rate: 1}
  #   - {offset_s: 20, duration_s: 5, type: ping,     src: 2, dest: 1, rate: 1}
  #   - {offset_s: 25, duration_s: 5, type: reserved, src: 1, dest: 2, rate: 1}
replay:
  file: ""                    # transport replay: "<epoch s> <sentence>" lines
  realtime: true              # pace by the log timestamps
  rate: 1.0                   # speed factor when realtime
  wait_for_subscribers: true  # hold playback (max 10 s) until owtt has a subscriber
