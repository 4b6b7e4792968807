"""The XT28 as its controller knows it: parameters, geometry and statics, rotations, the sensor
signals, what a suspension command means, the controller interface. No pybullet: the real
machine's controller imports this and nothing else of the simulator."""
