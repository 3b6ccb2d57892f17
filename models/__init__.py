"""Robot description files shipped with drake_admittance (data only)."""
