# What one predator perceives at the start of a tick: every evader within its alert
# radius (Euclidean, in cells, torus-aware).
std_msgs/Header header
uint32 tick
uint16 predator_id
EvaderState[] evaders      # possibly empty
