# Virtual modems on ptys. Each modem: id, link (pty symlink), clock_mode (reported), clock_offset_s
# (s, whole-second error of its clock), cst_version (0 or >= 6), launch_latency_s (s after PPS).
modems:
  - {id: 1, link: /tmp/micromodem_sim_ship, clock_mode: 3, clock_offset_s: 0, cst_version: 6}
  - {id: 2, link: /tmp/micromodem_sim_vehicle, clock_mode: 3, clock_offset_s: 0, cst_version: 6}
sound_speed_mps: 1500.0       # m/s
range_noise_sd_m: 1.0         # m (TOA noise, as range)
loss_probability: 0.0         # per packet and receiver
max_range_m: 10000.0          # m
doppler_noise_sd_mps: 0.0     # m/s
processing_delay_s: 0.15      # s from TOA to the modem printing $CACST
seed: 1
record_file: ""               # optional: log every emitted line as "<epoch> <sentence>"
