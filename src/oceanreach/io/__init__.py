"""Writing results: atomic files, the summary and the routes table."""

from oceanreach.io.outputs import atomic_write, write_routes_csv, write_summary

__all__ = ["atomic_write", "write_routes_csv", "write_summary"]
