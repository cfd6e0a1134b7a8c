include "scenes/wall.qs"
