"""The package version: a leaf module that every other module may import without a cycle."""

__version__ = "0.1.0"
