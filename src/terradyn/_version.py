"""The package version, at the bottom layer (imports nothing)."""

__version__ = "0.1.0"
