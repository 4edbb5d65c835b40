# One evader seen by one predator ("perfect communication": everyone learns it).
uint16 evader_id
uint8 evader_type          # 1..4
Cell cell                  # where it was seen
uint32 tick                # the tick it was seen at
