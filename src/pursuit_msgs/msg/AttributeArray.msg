# A predator's attributes for every evader it knows, for one tick (step 2). Sent every
# tick, possibly empty.
std_msgs/Header header
uint32 tick
uint16 predator_id
EvaderAttributes[] attributes
