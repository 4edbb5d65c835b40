# An evader captured at the end of a tick.
std_msgs/Header header
uint32 tick                # the world's tick count after the capturing step: the
                           # capture is listed in WorldState(tick).captured_evaders
uint16 evader_id
uint8 evader_type          # 1..4
Cell cell                  # where it was captured
uint8 rule                 # 1: at least R predators adjacent; 2: surrounded, no free neighbour
uint16[] team              # the assigned team (empty if none was assigned)
uint16[] rewarded          # predators who shared the reward
float64 reward             # S_E = R^3, split equally among `rewarded`
Cell relocated_to          # the evader's new cell (same id and type)
