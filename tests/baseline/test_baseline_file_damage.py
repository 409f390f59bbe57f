"""A damaged baseline model file is refused with one ModelFileError line, never a traceback."""
import hashlib
import json
import zipfile

import pytest

from classifier.model.baseline_file import BASELINE_FORMAT, BASELINE_FORMAT_VERSION, load_baseline_model
from classifier.model.persistence import ModelFileError


def test_a_payload_that_is_not_skops_but_matches_its_checksum(tmp_path):
    blob = b"not a skops payload"
    manifest = {"format": BASELINE_FORMAT, "format_version": BASELINE_FORMAT_VERSION,
                "payload_sha256": hashlib.sha256(blob).hexdigest()}
    path = tmp_path / "x.clamp-baseline"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("manifest.json", json.dumps(manifest))
        z.writestr("payload.skops", blob)
    with pytest.raises(ModelFileError, match="x.clamp-baseline: the payload could not be read"):
        load_baseline_model(path)
