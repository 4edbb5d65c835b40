# A predator's action for one tick (step 4 of the protocol).
uint8 STAY=0
uint8 NORTH=1              # y + 1
uint8 EAST=2               # x + 1
uint8 SOUTH=3              # y - 1
uint8 WEST=4               # x - 1

std_msgs/Header header
uint32 tick
uint16 predator_id
uint8 action               # one of the constants above
bool has_target            # true when in a team: target is its chosen cell next to the evader
Cell target
int32 team_evader_id       # the evader its team hunts, -1 when searching
bool partial_input         # true when the robot acted at its input timeout, without the
                           # teams or some robot's sightings of this tick
uint32 dropped_messages    # messages this robot has dropped so far in the run, every reason
                           # (its log names the first of each); the world's summary lists it
