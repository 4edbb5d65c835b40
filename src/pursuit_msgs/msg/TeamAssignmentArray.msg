# Every current team, for one tick (step 3 of the protocol).
std_msgs/Header header
uint32 tick
TeamAssignment[] teams
SightingArray[] sightings  # every online robot's sightings of this tick, relayed as the
                           # coordinator received them (sender order), so a robot reads
                           # one message instead of one per robot
uint16[] missing_inputs    # robots the coordinator waited for but formed these teams
                           # without (its input timeout passed): empty on a normal tick
uint32 dropped_messages    # messages the coordinator has dropped so far in the run, every
                           # reason (its log names the first of each)
