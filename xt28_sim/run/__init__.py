"""The run loop: a run's options, the deterministic loop over the plant, the check of commands,
sensor faults, the drop test."""
