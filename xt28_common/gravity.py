"""The one value of g used everywhere: the simulator's gravity and the 1 g a seat accelerometer
reads at rest, which the seat metrics remove from z."""

G_M_S2 = 9.81
