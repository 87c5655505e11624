"""robicp.study.load: a results database written by `robicp study run`, as numpy and pandas."""
import shutil
import sqlite3

import numpy as np
import pytest

import robicp
from conftest import run_cli


@pytest.fixture(scope="module")
def study_db(cli, tmp_path_factory):
    db = tmp_path_factory.mktemp("study") / "s.db"
    run_cli(cli, "study", "run", "--preset", "smoke", "--filter", "L2", "--filter", "Var. Trim.", "--pairs", 1,
            "--perturbations", 2, "--db", db, "-j", 1, "--no-progress")
    return db


def test_loads_every_row_with_its_values(study_db):
    runs = robicp.study.load(study_db)
    con = sqlite3.connect(study_db)
    rows = con.execute("SELECT job_id, filter, parameter, dt, final, iterations, status FROM registrations "
                       "ORDER BY job_id").fetchall()
    r = runs.registrations
    assert len(runs) == len(rows) == runs.planned == 18 and not runs.partial
    for row, (job, filt, param, dt, final, iterations, status) in zip(r, rows):
        assert row["job_id"] == job and row["filter"] == filt and row["status"] == status
        assert row["dt"] == dt and row["iterations"] == iterations  # REAL -> float64 exactly
        assert (np.isnan(row["parameter"]) if param is None else row["parameter"] == param)
        np.testing.assert_array_equal(row["final"], np.array(final.split(), dtype=float).reshape(4, 4))


def test_structured_array_selects_like_a_table(study_db):
    r = robicp.study.load(study_db).registrations
    l2 = r[r["filter"] == "L2"]
    assert len(l2) == 6 and np.isnan(l2["parameter"]).all()
    assert r["initial"].shape == (18, 4, 4) and (r["initial"][:, 3] == [0, 0, 0, 1]).all()
    assert set(r["environment"]) == {"structured", "semi-structured", "unstructured"}


def test_partial_database_says_so(study_db, tmp_path):
    db = tmp_path / "partial.db"
    shutil.copy(study_db, db)
    con = sqlite3.connect(db)
    con.execute("DELETE FROM registrations WHERE job_id >= 10")
    con.commit()
    con.close()
    runs = robicp.study.load(db)
    assert len(runs) == 10 and runs.planned == 18 and runs.partial
    assert "10 registrations of 18 planned" in repr(runs)


def test_dataframe(study_db):
    pd = pytest.importorskip("pandas")
    df = robicp.study.load(study_db).to_dataframe()
    assert isinstance(df, pd.DataFrame) and len(df) == 18
    assert df.groupby("filter")["dt"].count().to_dict() == {"L2": 6, "Var. Trim.": 12}


def test_missing_and_foreign_databases(tmp_path):
    with pytest.raises(FileNotFoundError, match="nothing.db: no such results database"):
        robicp.study.load(tmp_path / "nothing.db")
    other = tmp_path / "other.db"
    sqlite3.connect(other).execute("CREATE TABLE t (x)").connection.commit()
    with pytest.raises(ValueError, match="other.db: not a robicp results database"):
        robicp.study.load(other)
