# One line exchanged with a device (the Iver3 frontseat, a Micro-Modem), as on the wire without
# its line end, so that a bag can be re-parsed offline with the drivers' parsers.
Header header    # stamp: when the line was read or written, on the driver's data clock (wall
                 # clock UTC live; the log's own time in a replay); frame_id: the device's frame
bool outgoing    # true: written to the device; false: read from it
string sentence  # the line, without CR/LF
