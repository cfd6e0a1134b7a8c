# Included by include_cycle.qs; includes it back.
include "../include_cycle.qs"
