# Every current team, for one tick (step 3 of the protocol).
std_msgs/Header header
uint32 tick
TeamAssignment[] teams
