"""xt28_common: what every layer of xt28 may use — its errors, ranges, input files (text, YAML,
JSON, CSV), stop signals, gravity, the topic contract, and (under `ros`) the helpers every node
is made with. It imports no other xt28 package."""
