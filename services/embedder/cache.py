"""Embedding caches: an in-memory LRU bounded in bytes, and an optional persistent store on disk.

Keys are (model key, text). The model key includes the precision (`all-mpnet-base-v2@bf16`) because bf16 and fp32
vectors differ slightly: a stored vector is only ever served by the configuration that computed it. The cache is also
what keeps a sentence's reward stable, since this model's embeddings shift slightly with batch composition.

The disk store is SQLite in WAL mode: every batch of new vectors is one transaction, so a kill -9 mid-write loses at
most that batch and never corrupts what was committed; a failed write is rolled back (where a transaction is open:
a full disk can fail the BEGIN itself); the store is bounded in bytes (`LF_EMBEDDER_DISK_CACHE_BYTES`) and evicts
the least recently used vectors. A store that cannot be opened is a `StoreOpenError` naming LF_EMBEDDER_CACHE_DIR.
"""

from __future__ import annotations

import sqlite3
import sys
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from linguafluid.private_files import create_private, private_directory

_ENTRY_OVERHEAD_BYTES = 160  # dict slot, key tuple and ndarray header, measured roughly with sys.getsizeof


class EmbeddingLRU:
    """Least-recently-used map (model key, text) -> unit vector, bounded by an approximate byte budget."""

    def __init__(self, max_bytes: int) -> None:
        self.max_bytes = max_bytes
        self._entries: OrderedDict[tuple[str, str], np.ndarray] = OrderedDict()
        self._bytes = 0
        self._lock = threading.Lock()

    @staticmethod
    def _size(key: tuple[str, str], vector: np.ndarray) -> int:
        return vector.nbytes + sys.getsizeof(key[1]) + _ENTRY_OVERHEAD_BYTES

    def get(self, model_key: str, text: str) -> np.ndarray | None:
        key = (model_key, text)
        with self._lock:
            vector = self._entries.get(key)
            if vector is not None:
                self._entries.move_to_end(key)
            return vector

    def put(self, model_key: str, text: str, vector: np.ndarray) -> None:
        key = (model_key, text)
        size = self._size(key, vector)
        if size > self.max_bytes:
            return
        with self._lock:
            previous = self._entries.pop(key, None)
            if previous is not None:
                self._bytes -= self._size(key, previous)
            self._entries[key] = vector
            self._bytes += size
            while self._bytes > self.max_bytes:
                old_key, old_vector = self._entries.popitem(last=False)
                self._bytes -= self._size(old_key, old_vector)

    def __len__(self) -> int:
        return len(self._entries)

    @property
    def nbytes(self) -> int:
        return self._bytes


@dataclass
class StoreHealth:
    """How the disk store has fared: a failed read or write leaves the service serving (from memory and the model)
    and the store `degraded` until a write succeeds again."""

    failures: int = 0
    last_error: str | None = None
    degraded: bool = False

    def failed(self, operation: str, error: Exception) -> None:
        self.failures += 1
        self.degraded = True
        self.last_error = f"{operation}: {type(error).__name__}: {error}"

    def wrote(self) -> None:
        self.degraded = False


class StoreOpenError(RuntimeError):
    """The cache directory cannot be created or its database opened: a configuration problem, said as one."""


class PersistentEmbeddingStore:
    """SQLite table of float32 vectors keyed by (model key, text), bounded in bytes. Safe to share between threads.

    Every entry records when it was last written or read; a write that takes the store past `max_bytes` evicts the
    least recently used entries down to 90% of it. A write that fails is rolled back, so the store stays usable.
    """

    def __init__(self, directory: Path, max_bytes: int = 2 * 1024**3) -> None:
        self.path = directory / "embeddings.sqlite3"
        self.max_bytes = max_bytes
        self._lock = threading.Lock()
        try:
            private_directory(directory)
            create_private(self.path)  # 0600: sqlite gives its -wal and -shm files the database's mode
            self._db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None)
            self._open()
        except (OSError, sqlite3.Error) as error:
            raise StoreOpenError(
                f"LF_EMBEDDER_CACHE_DIR={directory}: the embedding store cannot be opened there "
                f"({type(error).__name__}: {error}); choose a writable directory, or unset it to run without one"
            ) from None

    def _open(self) -> None:
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=NORMAL")
        self._db.execute(
            "CREATE TABLE IF NOT EXISTS embeddings ("
            " model TEXT NOT NULL, text TEXT NOT NULL, vector BLOB NOT NULL, PRIMARY KEY (model, text))"
        )
        columns = {row[1] for row in self._db.execute("PRAGMA table_info(embeddings)")}
        if "used" not in columns:  # stores written before the bound: every entry starts equally old
            self._db.execute("ALTER TABLE embeddings ADD COLUMN used INTEGER NOT NULL DEFAULT 0")
        self._db.execute("CREATE INDEX IF NOT EXISTS embeddings_used ON embeddings (used)")
        row = self._db.execute("SELECT COALESCE(SUM(length(vector) + length(text)), 0) FROM embeddings").fetchone()
        self._bytes = int(row[0])

    @property
    def nbytes(self) -> int:
        """Bytes of vectors and texts held (SQLite's own overhead comes on top)."""
        return self._bytes

    def get_many(self, model_key: str, texts: list[str], dim: int) -> dict[str, np.ndarray]:
        found: dict[str, np.ndarray] = {}
        with self._lock:
            now = time.time_ns()
            for start in range(0, len(texts), 500):  # SQLite's bound-parameter limit
                chunk = texts[start : start + 500]
                marks = ",".join("?" * len(chunk))
                rows = self._db.execute(
                    f"SELECT text, vector FROM embeddings WHERE model = ? AND text IN ({marks})",
                    (model_key, *chunk),
                ).fetchall()
                for text, blob in rows:
                    vector = np.frombuffer(blob, dtype=np.float32)
                    if vector.shape == (dim,):
                        found[text] = vector
                if rows:
                    hits = [text for text, _ in rows]
                    self._db.execute(
                        f"UPDATE embeddings SET used = ? WHERE model = ? AND text IN ({','.join('?' * len(hits))})",
                        (now, model_key, *hits),
                    )
        return found

    def put_many(self, model_key: str, items: list[tuple[str, np.ndarray]]) -> None:
        now = time.time_ns()
        rows = [(model_key, text, np.ascontiguousarray(v, dtype=np.float32).tobytes(), now) for text, v in items]
        with self._lock:
            try:
                self._db.execute("BEGIN")
                replaced = self._stored_bytes(model_key, [text for text, _ in items])
                self._db.executemany("INSERT OR REPLACE INTO embeddings VALUES (?, ?, ?, ?)", rows)
                added = sum(len(blob) + len(text) for _, text, blob, _ in rows) - replaced
                evicted = self._evict(self._bytes + added)
                self._db.execute("COMMIT")
            except BaseException:
                if self._db.in_transaction:  # a ROLLBACK outside one would raise and hide the real error
                    self._db.execute("ROLLBACK")
                raise
            self._bytes += added - evicted

    def _stored_bytes(self, model_key: str, texts: list[str]) -> int:
        total = 0
        for start in range(0, len(texts), 500):
            chunk = texts[start : start + 500]
            row = self._db.execute(
                "SELECT COALESCE(SUM(length(vector) + length(text)), 0) FROM embeddings"
                f" WHERE model = ? AND text IN ({','.join('?' * len(chunk))})",
                (model_key, *chunk),
            ).fetchone()
            total += int(row[0])
        return total

    def _evict(self, size: int) -> int:
        """Within the open transaction: drop least recently used rows until `size` fits in 90% of the bound."""
        if size <= self.max_bytes:
            return 0
        target = int(0.9 * self.max_bytes)
        evicted = 0
        while size - evicted > target:
            rows = self._db.execute(
                "SELECT rowid, length(vector) + length(text) FROM embeddings ORDER BY used LIMIT 500"
            ).fetchall()
            if not rows:
                break
            for rowid, nbytes in rows:
                if size - evicted <= target:
                    break
                self._db.execute("DELETE FROM embeddings WHERE rowid = ?", (rowid,))
                evicted += int(nbytes)
        return evicted

    def count(self, model_key: str | None = None) -> int:
        with self._lock:
            if model_key is None:
                return int(self._db.execute("SELECT COUNT(*) FROM embeddings").fetchone()[0])
            query = "SELECT COUNT(*) FROM embeddings WHERE model = ?"
            return int(self._db.execute(query, (model_key,)).fetchone()[0])

    def close(self) -> None:
        with self._lock:
            self._db.close()
