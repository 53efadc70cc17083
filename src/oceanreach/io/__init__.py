"""Writing results: atomic files, the summary and the routes table."""

from oceanreach.files import atomic_write
from oceanreach.io.outputs import write_routes_csv, write_summary

__all__ = ["atomic_write", "write_routes_csv", "write_summary"]
