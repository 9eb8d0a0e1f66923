# The ship's view of the fleet (can_fleet topside): every configured vehicle's last report.
Header header                 # stamp = host time of the summary (UTC)
float64 cycle                 # the TDMA cycle the staleness is counted in (s)
uint32 stale_cycles           # cycles without a report after which a vehicle is stale
VehicleReport[] vehicles      # in the order of the topside's vehicle list
uint64 foreign_packets        # uplinks from a modem id not in the list (dropped)
string[] dropped              # "reason=count" for every uplink dropped: foreign_src, duplicate, crc, magic, ...
