# One pursuit team CG(E_j).
uint16 evader_id
uint8 evader_type          # 1..4
uint16[] members           # predator ids, ascending
string strategy            # association | random | cbr | hungarian
string rule                # the rule that chose it, e.g. "a1^b2^e1 => c3^d2"; "" if none
float64 support            # of that rule, in [0, 1] (0 when no rule)
float64 confidence         # of that rule, in [0, 1] (0 when no rule)
uint32 formed_tick         # tick the team was formed
