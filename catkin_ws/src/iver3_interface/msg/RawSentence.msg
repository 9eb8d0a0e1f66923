# One line exchanged with the frontseat, as bytes on the wire (without CR LF), so that a bag can be
# re-parsed offline.
Header header       # stamp = time read from or written to the transport (wall clock)
bool outgoing       # true: backseat -> UVC; false: UVC -> backseat
string sentence
