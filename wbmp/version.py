"""The package version (one place; ``wbmp.__version__`` re-exports it)."""

__version__ = "0.1.0"
