# Short TDMA for the end-to-end test: one CAN slot every 4 s instead of waiting for :05/:10/:15.
tdma:
  cycle_s: 4.0
  max_skew_s: 1.0
  slots:
    - {offset_s: 0.0, duration_s: 2.0, type: can, src: 1, dest: 0, rate: 1}
    - {offset_s: 2.0, duration_s: 2.0, type: reserved, src: 1, dest: 0, rate: 1}
