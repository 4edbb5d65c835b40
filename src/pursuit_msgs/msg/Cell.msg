# One grid cell. Cells are integer coordinates in the map frame: x grows east
# (columns, 0 .. width-1), y grows north (rows, 0 .. height-1). The cell's centre in
# metres is (origin + (x + 0.5) * resolution, origin + (y + 0.5) * resolution) of the
# OccupancyGrid the world publishes.
int32 x
int32 y
