# State of the Iver3 frontseat (UVC) as reported in $OSI, plus the backseat link state.
Header header               # stamp = receive time of the $OSI line
string mode                 # UVC mode code: N normal, S stopped, P parking, M manual, mP manual parking, A servo, W mission
string mode_description
string error                # UVC error/safety code: N none, Sle leak, Sed max depth, ... (protocols.md A.4)
string error_description
int32 next_waypoint         # as sent by the UVC (0-based)
string mission              # current mission name
float64 battery_percent     # (%), -1 when not reported (Remote Helm < 5)
bool backseat_commanding    # true while the driver forwards a helm set-point
string last_release_reason  # why forwarding last stopped ("" if never): watchdog, nack, ...
