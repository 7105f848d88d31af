"""Sub-commands of the `vleo` CLI, one module each (see vleo.cli)."""
