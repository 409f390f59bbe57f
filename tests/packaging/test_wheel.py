"""The wheel carries what the package needs outside the checkout, and the package finds it there.

The wheel is built with pip (no dependencies) and unpacked into a folder outside the checkout; a Python
started there imports the unpacked package (not the editable checkout) and resolves its files. ``.ci/run``
goes further: it installs the wheel into a fresh virtual environment and runs ``clamp fmu build``,
``clamp simulate`` and ``clamp predict`` with it.
"""
import hashlib
import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    dist = tmp_path_factory.mktemp("dist")
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(dist), str(ROOT)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    (path,) = dist.glob("clamp_classifier-*.whl")
    return path


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def test_the_wheel_carries_the_fmu_sources_data_and_default_model(wheel):
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        bundled = {n[len("classifier/_bundled/fmu_src/"):]: _sha(z.read(n)) for n in names
                   if n.startswith("classifier/_bundled/fmu_src/")}
        tracked = subprocess.run(["git", "ls-files", "fmu_src", "datasets/specs", "datasets/paper"], cwd=ROOT,
                                 capture_output=True, text=True).stdout.split()
    checkout = {str(p.relative_to(ROOT / "fmu_src")): _sha(p.read_bytes())
                for p in (ROOT / "fmu_src").rglob("*") if p.is_file() and "__pycache__" not in p.parts}
    assert bundled == checkout                       # every source file, byte for byte
    for rel in tracked:
        if rel.startswith("datasets/") and (rel.endswith(".toml") or rel.endswith(".csv")):
            assert f"classifier/_bundled/{rel}" in names, rel
    assert "classifier/shipped/default.clamp-model" in names
    assert "classifier/_bundled/datasets/rig_samples/sweep_2g_up.tdms" in names
    assert not any(n.startswith("tests/") or n.startswith("fmu_src/") for n in names)
    packaged = {n for n in names if n.startswith("classifier/") and n.endswith(".py") and "/_bundled/" not in n}
    source = {str(p.relative_to(ROOT)) for p in (ROOT / "classifier").rglob("*.py")
              if "_bundled" not in p.parts and "__pycache__" not in p.parts}
    assert packaged == source                        # no module left over from an earlier build


def test_the_unpacked_wheel_finds_its_files_outside_the_checkout(wheel, tmp_path):
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as z:
        z.extractall(site)
    code = ("import json, classifier, classifier.resources as r, classifier.default_model as d, "
            "classifier.fmu.build as b; print(json.dumps({'pkg': classifier.__file__, 'checkout': r.in_checkout(), "
            "'src': str(b.source_dir()), 'cache': str(b._cache_dir()), 'spec': str(d.DEFAULT_SPEC), "
            "'model': str(d.default_model_path(build=False))}))")
    env = dict(os.environ, PYTHONPATH=str(site), CLAMP_CACHE=str(tmp_path / "cache"))
    env.pop("CLAMP_FMU_DIR", None)
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    got = json.loads(proc.stdout)
    assert Path(got["pkg"]).is_relative_to(site) and not got["checkout"]
    assert Path(got["src"]) == site / "classifier" / "_bundled" / "fmu_src"
    assert Path(got["cache"]) == tmp_path / "cache" / "fmus"
    assert Path(got["spec"]) == site / "classifier" / "_bundled" / "datasets" / "specs" / "default.toml"
    assert Path(got["model"]) == site / "classifier" / "shipped" / "default.clamp-model"
    helped = subprocess.run([sys.executable, "-m", "classifier.cli", "--help"], cwd=tmp_path, env=env,
                            capture_output=True, text=True)
    assert helped.returncode == 0 and "usage: clamp" in helped.stdout
