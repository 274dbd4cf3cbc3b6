"""Result files: self-describing HDF5 written atomically (a base utility, imports no physics)."""

from floquet_breathers.io.atomic import atomic_path, remove_stale_temporaries, write_json_atomic
from floquet_breathers.io.finite import nonfinite_entries
from floquet_breathers.io.hdf5 import (
    ResultFileError,
    incomplete_file,
    open_dataset,
    read_result,
    write_result,
)
from floquet_breathers.io.lock import LockBusy, OutputLock
from floquet_breathers.io.provenance import code_version, git_commit

__all__ = ["LockBusy", "OutputLock", "ResultFileError", "atomic_path", "code_version",
           "git_commit", "incomplete_file", "nonfinite_entries", "open_dataset", "read_result",
           "remove_stale_temporaries", "write_json_atomic", "write_result"]
