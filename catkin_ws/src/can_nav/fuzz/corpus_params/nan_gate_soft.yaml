gate_soft: .nan
nis_diverged: .inf
