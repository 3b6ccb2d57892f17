"""Subcommands of the drake-admittance CLI (one module each)."""
