# One data packet carried by an acoustic modem as opaque bytes: the vehicle status uplink.
# On the vehicle, the latest message on modem/uplink_payload is what the modem driver sends in
# the vehicle's status slot; on the ship, modem/uplink carries each data packet received.
Header header   # stamp = host time the payload was queued (tx) or received (rx), UTC
int32 src       # sender modem id
int32 dest      # destination modem id, 0 = broadcast
int32 rate      # Micro-Modem packet rate sent or received at (0-6), -1 = unknown or any
uint8[] data    # payload bytes, at most one frame of that rate (32 bytes at rate 0)
