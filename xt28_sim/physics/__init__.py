"""The pybullet plant: the multibody, tyres, suspension elements, and the sensors computed from
its state."""
