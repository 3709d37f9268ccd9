"""The case cache of a study: one small JSON file per finished case, written atomically.

A case is identified by :func:`case_key`, the SHA-256 of its command, its fully resolved config
(canonical JSON: sorted keys, no whitespace) and the skisim version. Its record lives in
``<study dir>/cases/<key>.json``::

    {"sha256": "<hex digest of the payload text>", "payload": "<JSON text of the record>"}

With ``fields`` (see :func:`skisim.studies.runner.run_study`) the case's whole Dataset is kept
too, in ``<key>.nc``; its SHA-256 is stored in the record, so a damaged fields file is detected
the same way.

The digest covers the payload text exactly, so a truncated file (invalid JSON) and a file whose
bytes were changed (digest mismatch) are both detected; :func:`read_record` then returns ``None``
and the runner recomputes the case. Files are written to a temporary name in the same directory and
moved into place with :func:`os.replace`, which is atomic on POSIX and Windows: a reader sees
either no file or the complete file. There is deliberately no ``fsync``: it cost about 3 ms per
record on this machine (half a statics solve), and what it protects against — a power loss
leaving a renamed but unwritten file — is caught by the checksum and recomputed.
"""

from __future__ import annotations

import hashlib
import json
import os
import uuid
from pathlib import Path

RECORD_FIELDS = ("key", "status", "metrics", "error", "elapsed_s", "skisim_version")


def canonical_json(value) -> str:
    """JSON text of ``value`` with sorted keys and no whitespace (stable across runs)."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=True)


def case_key(command: str, config: dict, version: str) -> str:
    """Cache key of one case: SHA-256 of command, resolved config and skisim version (hex)."""
    text = canonical_json({"command": command, "config": config, "skisim_version": version})
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def record_path(cache_dir: Path, key: str) -> Path:
    """Path of the record of case ``key`` in ``cache_dir``."""
    return Path(cache_dir) / f"{key}.json"


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (temporary file in the same directory + os.replace)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{uuid.uuid4().hex[:12]}.tmp")
    try:
        with open(tmp, "x", encoding="utf-8") as handle:  # "x": never reuse a file; umask applies
            handle.write(text)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_record(cache_dir: Path, record: dict) -> Path:
    """Store a case record (a JSON-able dict with a ``key``) with its checksum; return its path."""
    payload = canonical_json(record)
    digest = hashlib.sha256(payload.encode("utf-8")).hexdigest()
    path = record_path(cache_dir, record["key"])
    atomic_write_text(path, json.dumps({"sha256": digest, "payload": payload}))
    return path


def read_record(cache_dir: Path, key: str) -> dict | None:
    """The stored record of case ``key``, or ``None`` if it is missing, truncated or corrupted."""
    path = record_path(cache_dir, key)
    try:
        text = path.read_text(encoding="utf-8")
        wrapper = json.loads(text)
        payload = wrapper["payload"]
        if hashlib.sha256(payload.encode("utf-8")).hexdigest() != wrapper["sha256"]:
            return None
        record = json.loads(payload)
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None
    if not isinstance(record, dict) or record.get("key") != key:
        return None
    return record


def file_sha256(path: Path) -> str | None:
    """SHA-256 (hex) of a file's bytes, or None if it cannot be read."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def fields_path(cache_dir: Path, key: str) -> Path:
    """Path of the per-case fields (the case's Dataset as NetCDF) of case ``key``."""
    return Path(cache_dir) / f"{key}.nc"


def fields_intact(cache_dir: Path, record: dict) -> bool:
    """Whether the fields file of a record exists and matches the checksum in the record."""
    expected = record.get("fields_sha256")
    return bool(expected) and file_sha256(fields_path(cache_dir, record["key"])) == expected
