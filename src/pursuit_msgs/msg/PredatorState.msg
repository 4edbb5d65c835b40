# One predator's pose and liveness in a tick's world state.
uint16 id            # predator id, 0 .. n_predators-1
Cell cell            # the cell it stands on after the previous tick's moves
bool online          # false once it has missed K ticks in a row (it still occupies its cell)
uint32 missed_ticks  # actions missed in a row (0 when it answered the last tick)
