# Health summary of the navigation filter.
Header header
string estimator              # variant: can_dyn, can_kin, can_kin_dvl, can_dyn_dvl, dr
bool initialized
bool diverged                 # windowed NIS outside its consistency bound
float64 nis_window_mean       # mean range NIS over the recent window (unitless, ~1 when consistent)
uint32 ranges_used
uint32 ranges_rejected
float64 heading_bias          # estimated compass bias, heading_measured - heading_true (rad)
float64 current_east          # estimated water current, ENU (m/s)
float64 current_north         # (m/s)
string[] rejection_reasons    # "reason=count" for every input rejected so far
