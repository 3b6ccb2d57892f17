"""Scenario YAML files shipped with drake_admittance (data only)."""
