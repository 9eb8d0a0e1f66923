# Short TDMA for the end-to-end test: one CAN slot every 4 s instead of waiting for :05/:10/:15.
tdma:
  cycle: 4.0
  max_skew: 1.0
  slots:
    - {offset: 0.0, duration: 2.0, type: can, src: 1, dest: 0, rate: 1}
    - {offset: 2.0, duration: 2.0, type: reserved, src: 1, dest: 0, rate: 1}
