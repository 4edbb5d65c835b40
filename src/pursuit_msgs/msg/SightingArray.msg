# A predator's sightings for one tick (step 2 of the protocol). Sent every tick, empty
# when it sees nothing, so that the others know it has answered.
std_msgs/Header header
uint32 tick
uint16 predator_id
Sighting[] sightings
