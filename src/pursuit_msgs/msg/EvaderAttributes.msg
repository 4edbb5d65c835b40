# A predator's attributes for one known evader: the items k1, k5, k6 and the cost part
# of k4 of the association-rule transaction (shared/spec/algorithm.md section 3). The
# history-based items (k2 credibility, k3 capture probability) are the coordinator's.
uint16 evader_id
uint8 evader_type          # 1..4
float64 force              # k1, F_ij: potential-field force along P_i->E_j (unitless; >= 0 pulls)
float64 cab                # Cab_ij = 1 - path_length / diameter, in [0, 1]
float64 eligibility        # k5, Eli_ij = alpha * Cab + beta, clipped to [0, 1]
uint32 path_length         # shortest-path length to the evader's last seen cell, in cells
float64 cost               # Cos_ij: step cost * path length + communication cost + penalties (>= 0)
bool busy                  # k6: true when already in a team (Pur_s = busy)
