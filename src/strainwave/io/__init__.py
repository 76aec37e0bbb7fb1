"""Input and output adapters (TOML config, JSON results, tables, DXF)."""
