# One evader as seen by someone (a predator's observation, a sighting, the world's
# ground truth for recording).
uint16 id        # evader id, 0 .. n_evaders-1; an id keeps its type for the whole run
uint8 type       # R in 1..4 (the paper's I..IV): predators needed to capture it
Cell cell
