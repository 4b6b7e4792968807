"""The XT28 suspension bus: its database (xt28.dbc, the project's, every message assumed), the
frames' codec with alive counters and checksums, the machine's values as frames, and what a bus
node watches."""
