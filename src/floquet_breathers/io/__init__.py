"""Result files: self-describing HDF5 written atomically (a base utility, imports no physics)."""

from floquet_breathers.io.atomic import atomic_path, write_json_atomic
from floquet_breathers.io.hdf5 import ResultFileError, read_result, write_result

__all__ = ["ResultFileError", "atomic_path", "read_result", "write_json_atomic", "write_result"]
