"""The check every bad-input test makes: exit 2, one error line naming the flag, no file."""

from __future__ import annotations

from pathlib import Path


def assert_refused(capsys, code: int, words: str, *paths: Path) -> None:
    """``code`` is 2, stderr is one line holding ``words`` and none of ``paths`` exists."""
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0], err
    for path in paths:
        assert not path.exists(), path
