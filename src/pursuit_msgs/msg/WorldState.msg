# The world at the start of tick `tick` (step 1 of the lockstep protocol).
std_msgs/Header header     # stamp: wall time of publication; frame_id: "map"
uint32 tick                # 0-based tick number; actions for this tick answer it
uint32 width               # grid size in cells (same as the OccupancyGrid)
uint32 height
string topology            # "torus" or "bounded" (the OccupancyGrid cannot say)
PredatorState[] predators  # every predator, ordered by id (poses are public)
EvaderState[] evaders      # ground truth, ordered by id: for recording and RViz only;
                           # predator nodes must use their Observation instead
uint32 captures            # captures so far in this episode
uint16[] captured_evaders  # evaders captured at the end of the previous tick, in the
                           # world's order (they have been relocated: forget them)
bool finished              # true on the final message of an episode (no actions expected)
bool censored              # with finished: the tick limit ended the episode
