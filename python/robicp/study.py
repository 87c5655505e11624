"""A study's results database (``robicp study run --db``) as numpy structured arrays, or a pandas DataFrame.

    import robicp
    runs = robicp.study.load("study.db")
    runs.registrations["dt"]                  # translation error per registration (m)
    runs.to_dataframe()                       # with pandas installed
"""
import os
import sqlite3

import numpy as np

# The registrations table (study/src/results_db.cpp) with numpy types; `initial` and `final` become 4x4.
_FIELDS = [("job_id", np.int64), ("dataset", object), ("environment", object), ("pair", np.int32),
           ("reference", np.int32), ("reading", np.int32), ("overlap", np.float64), ("filter", object),
           ("parameter", np.float64), ("perturbation", np.int32), ("initial", np.float64, (4, 4)),
           ("final", np.float64, (4, 4)), ("dt", np.float64), ("dtheta", np.float64), ("iterations", np.int32),
           ("status", object), ("seconds", np.float64)]
_COLUMNS = [f[0] for f in _FIELDS]


class Results:
    """A loaded results database.

    registrations: structured array, one row per registration, in job order (fields: job_id, dataset,
        environment, pair, reference, reading, overlap, filter, parameter (NaN if none), perturbation,
        initial and final (4x4 transforms, reading -> reference), dt (m), dtheta (rad), iterations, status,
        seconds).
    meta: dict of the database's metadata (the plan, its YAML, the shard).
    planned: the number of jobs of the plan (None if the database does not say).
    partial: whether fewer registrations than planned are stored (a run still going or interrupted).
    """

    def __init__(self, registrations, meta, path):
        self.registrations = registrations
        self.meta = meta
        self.path = path
        self.planned = _planned_jobs(meta)
        self.partial = self.planned is not None and len(registrations) < self.planned

    def __len__(self):
        return len(self.registrations)

    def __repr__(self):
        state = f" of {self.planned} planned" if self.planned is not None else ""
        return f"<robicp.study.Results {len(self)} registrations{state} from {self.path}>"

    def to_dataframe(self):
        """The registrations as a pandas DataFrame (initial and final as 4x4 arrays per row)."""
        import pandas as pd
        r = self.registrations
        data = {name: (list(r[name]) if name in ("initial", "final") else r[name]) for name in _COLUMNS}
        return pd.DataFrame(data)


def _planned_jobs(meta):
    for line in meta.get("plan", "").splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "jobs" and value.strip().isdigit():
            return int(value.strip())
    return None


def _matrix(text, path, job):
    values = np.array(text.split(), dtype=np.float64)
    if values.size != 16:
        raise ValueError(f"{path}: registration {job}: a transform has {values.size} numbers, expected 16")
    return values.reshape(4, 4)


def load(path):
    """Reads the results database at `path` (what is committed, if a run is writing it) into a Results."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such results database")
    con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        rows = con.execute(f"SELECT {', '.join(_COLUMNS)} FROM registrations ORDER BY job_id").fetchall()
        meta = dict(con.execute("SELECT key, value FROM meta").fetchall())
    except sqlite3.DatabaseError as e:
        raise ValueError(f"{path}: not a robicp results database ({e})") from None
    finally:
        con.close()
    out = np.empty(len(rows), dtype=_FIELDS)
    for i, row in enumerate(rows):
        for name, value in zip(_COLUMNS, row):
            if name in ("initial", "final"):
                out[i][name] = _matrix(value, path, row[0])
            elif name == "parameter" and value is None:
                out[i][name] = np.nan
            else:
                out[i][name] = value
    return Results(out, meta, path)
