"""Design studies from the wheel: the rows of tailsit study, locally and on a Dask
LocalCluster of two workers (identical but for wall times), the Parquet file the CLI
writes read back equal, and a bad study file named by its line."""
import os
import shutil
import subprocess

import pytest

import tailsit

pd = pytest.importorskip("pandas")
pytest.importorskip("pyarrow")

STUDY = """
name = "py"
samples = 4
seed = 9
configurations = ["none"]
analyses = ["design", "stability"]

[[parameter]]
name = "wing.chord_m"
range = [0.22, 0.28]

[[parameter]]
name = "cg_forward_m"
range = [-0.01, 0.01]
"""


def _strip(df):
    return df.drop(columns=["seconds"])


def test_local_rows_and_parquet(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    assert tailsit.study.size(f) == 4
    df = tailsit.study.run(f, out=tmp_path / "r.parquet")
    assert list(df["index"]) == [0, 1, 2, 3]
    assert (df["status"] == "ok").all()
    assert (df["none.hover_max_real_1_s"] > 0).all()
    back = pd.read_parquet(tmp_path / "r.parquet")
    pd.testing.assert_frame_equal(_strip(back), _strip(df))
    exe = os.environ.get("TAILSIT_BIN") or shutil.which("tailsit")
    if exe:
        out = tmp_path / "cli.parquet"
        subprocess.run([exe, "study", str(f), "--out", str(out)], check=True, capture_output=True)
        cli = pd.read_parquet(out)
        pd.testing.assert_frame_equal(_strip(cli), _strip(df), check_dtype=False)


def test_local_cluster_gives_the_same_rows(tmp_path):
    distributed = pytest.importorskip("distributed")
    local = tailsit.study.run(STUDY, threads=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = tailsit.study.run(STUDY, client=client, chunk_size=1)
    pd.testing.assert_frame_equal(_strip(local), _strip(remote))


def test_bad_study_names_the_line():
    with pytest.raises(tailsit.InputError, match="line 3"):
        tailsit.study.size('name = "x"\n[[parameter]]\nname = "wing.cord_m"\nrange = [0.2, 0.3]\n')
