"""The umbrella command `xt28`: one entry point, a subcommand per tool."""
