"""The campaign manifest: the example parses; every mistake is one CampaignError line naming file, entry and value;
the command line turns it into exit status 2 with nothing written."""
import pytest

from classifier.campaign.manifest import CampaignError, read_manifest
from classifier.cli.main import main
from classifier.resources import data_file


def _write(tmp_path, body, files=("a_1g.csv", "a_2g.csv")):
    for f in files:
        (tmp_path / f).write_text("x")
    (tmp_path / "m.toml").write_text(body)
    return tmp_path / "m.toml"


GOOD = """
[campaign]
name = "t"
[[recording]]
file = "a_1g.csv"
clamp = "a"
session = "s1"
torque_nm = 5.0
[[recording]]
file = "a_2g.csv"
clamp = "a"
session = "s1"
torque_nm = 5.0
"""


def test_the_example_manifest_parses():
    c = read_manifest(data_file("campaigns/example.toml"), check_files=False)
    assert [(s.clamp, s.session, s.torque_nm, len(s.entries)) for s in c.sessions] == [
        ("c01", "s1", 2.0, 2), ("c02", "s1", 8.0, 2), ("c02", "s2", 8.0, 2)]
    assert [[s.session for s in g] for g in c.repeat_groups()] == [["s1", "s2"]]
    assert c.fleet.installation_torque_nm == 10.0 and c.fleet.loosened_share == 0.1


def test_a_csv_table_of_recordings(tmp_path):
    (tmp_path / "r.csv").write_text("file,clamp,session,torque_nm,level_g\na_1g.csv,a,s1,5,1\na_2g.csv,a,s1,5,\n")
    m = _write(tmp_path, 'recordings = "r.csv"\n')
    c = read_manifest(m)
    assert [(e.clamp, e.torque_nm, e.level_g) for e in c.entries] == [("a", 5.0, 1.0), ("a", 5.0, None)]


@pytest.mark.parametrize("edit, message", [
    (lambda s: s.replace('file = "a_2g.csv"', 'file = "a_2q.csv"'), "no such recording 'a_2q.csv'; did you mean a_2g.csv?"),
    (lambda s: s.replace("torque_nm = 5.0\n[[", "torqe_nm = 5.0\n[["), "unknown key 'torqe_nm' (did you mean torque_nm?)"),
    (lambda s: s.replace("torque_nm = 5.0\n[[", 'torque_nm = "five"\n[['), "torque_nm must be a number, not 'five'"),
    (lambda s: s.replace("torque_nm = 5.0\n[[", "torque_nm = 500.0\n[["), "torque_nm = 500 is outside"),
    (lambda s: s.replace('file = "a_2g.csv"', 'file = "a_1g.csv"'), "a_1g.csv is listed twice"),
    (lambda s: s.replace("torque_nm = 5.0\n[[", "torque_nm = 4.0\n[["), "its recordings give different torques"),
    (lambda s: s.replace('clamp = "a"\nsession = "s1"\ntorque_nm = 5.0\n[[', 'session = "s1"\ntorque_nm = 5.0\n[['),
     "clamp is missing"),
    (lambda s: s + "[fleet]\nloosened_share = 0.1\n", "installation_torque_nm is missing"),
    (lambda s: s + "[fleet]\ninstallation_torque_nm = 10\nloosened_share = 1.5\n", "loosened_share = 1.5 is outside"),
    (lambda s: s.replace("[campaign]", "[campaing]"), "unknown key 'campaing' (did you mean campaign?)"),
    (lambda s: s.replace("[[recording]]", "[[recording", 1), "not a TOML manifest"),
    (lambda s: "[campaign]\nname = 'x'\n", "lists no recording"),
])
def test_each_mistake_is_named(tmp_path, edit, message):
    m = _write(tmp_path, edit(GOOD))
    with pytest.raises(CampaignError) as exc:
        read_manifest(m)
    assert message in str(exc.value) and "\n" not in str(exc.value)


def test_a_clamp_retightened_under_the_same_id_is_refused(tmp_path):
    body = GOOD + GOOD.replace('session = "s1"', 'session = "s2"').replace("torque_nm = 5.0", "torque_nm = 2.0") \
        .replace("[campaign]\nname = \"t\"", "").replace("a_1g", "b_1g").replace("a_2g", "b_2g")
    m = _write(tmp_path, body, files=("a_1g.csv", "a_2g.csv", "b_1g.csv", "b_2g.csv"))
    with pytest.raises(CampaignError, match="re-tightened is another clamp"):
        read_manifest(m)


def test_a_huge_manifest_is_refused_before_reading(tmp_path, monkeypatch):
    from classifier import limits

    monkeypatch.setattr(limits, "MANIFEST_BYTES", 100)
    m = _write(tmp_path, GOOD)
    with pytest.raises(CampaignError, match="the manifest is .* over the limit of 100 bytes"):
        read_manifest(m)


def test_the_command_line_says_it_in_one_line_and_writes_nothing(tmp_path, capsys):
    m = _write(tmp_path, GOOD.replace('file = "a_2g.csv"', 'file = "missing.csv"'))
    assert main(["calibrate", str(m), "--out", str(tmp_path / "rig")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "missing.csv" in err[0]
    assert not (tmp_path / "rig").exists()


def test_one_level_per_session_is_refused_naming_the_clamp(tmp_path):
    from classifier.campaign.identified import identify_session
    from classifier.rig.samples import write_samples  # noqa: F401  (the samples' own layouts)
    import shutil

    src = data_file("rig_samples/protocol_1g_up.tdms")
    shutil.copy(src, tmp_path / "p1.tdms")
    (tmp_path / "m.toml").write_text('[[recording]]\nfile = "p1.tdms"\nclamp = "x"\nsession = "s"\n')
    c = read_manifest(tmp_path / "m.toml")
    with pytest.raises(CampaignError, match="clamp 'x', session 's' has recordings at one level only"):
        identify_session(c.sessions[0])
