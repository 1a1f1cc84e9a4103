"""Bad input is a Python exception with a clear message, never a crash."""

import numpy as np
import pytest

import pmtok
from conftest import CORPUS, DATA, torus


def test_wrong_dtype_or_shape():
    v, f = torus(8, 6)
    with pytest.raises(ValueError, match=r"vertices: expected shape \(N, 3\), got \(10, 2\)"):
        pmtok.encode(np.zeros((10, 2)), f)
    with pytest.raises(TypeError, match="faces: expected an integer array"):
        pmtok.encode(v, f.astype(float))
    with pytest.raises(TypeError, match="vertices: expected a float array"):
        pmtok.encode(np.array([["a", "b", "c"]]), f)
    with pytest.raises(ValueError, match="faces: face 0 has index -1"):
        pmtok.encode(v, np.array([[0, 1, -1]]))


def test_nan_and_out_of_range_indices():
    v, f = torus(8, 6)
    bad = v.copy()
    bad[f[0, 0], 1] = np.nan
    with pytest.raises(pmtok.MeshRejected) as e:
        pmtok.encode(bad, f)
    assert e.value.reason == "non_finite"
    with pytest.raises(pmtok.InvalidArgumentError, match="face 0 .* vertex 999"):
        pmtok.encode(v, np.vstack([[[0, 1, 999]], f]))
    with pytest.raises(pmtok.InvalidArgumentError, match="bins"):
        pmtok.encode(v, f, bins=1)
    with pytest.raises(pmtok.InvalidArgumentError, match="engine"):
        pmtok.encode(v, f, engine="nope")


def test_bad_tokens():
    r = pmtok.encode(*torus(8, 6), bins=32)
    bad = r.tokens.copy()
    bad[5] = 40  # a coordinate >= 32
    with pytest.raises(pmtok.InvalidSequenceError, match="token 5 .*out_of_vocabulary"):
        pmtok.decode(bad, bins=32)
    with pytest.raises(pmtok.InvalidSequenceError, match="without <eos>"):
        pmtok.decode(r.tokens[:-7], bins=32)
    with pytest.raises(ValueError, match="token 0 is 70000"):
        pmtok.decode(np.array([70000]), bins=32)
    with pytest.raises(ValueError, match="1-D"):
        pmtok.decode(np.zeros((2, 2), dtype=np.int64))
    assert pmtok.verify(r.tokens[:-7], (r.grid_vertices, r.faces), bins=32)["problem"] == "the sequence has no <eos>"


def test_corrupted_glb_bytes(tmp_path):
    r = pmtok.encode_file(str(DATA / "bunny.obj"))
    pmtok.write_mesh(str(tmp_path / "m.glb"), pmtok.dequantize(r.grid_vertices), r.faces)
    data = (tmp_path / "m.glb").read_bytes()
    assert len(pmtok.read_mesh_bytes(data, "glb")[1]) == len(r.faces)
    for broken in (data[:100], data[:20] + b"\xff" * 40 + data[60:], b"glTF" + data[4:8] + b"\x00" * 8):
        with pytest.raises(pmtok.ParseError, match="^broken.glb: .*(truncated|parse failed)"):
            pmtok.read_mesh_bytes(broken, "glb", name="broken.glb")
    with pytest.raises(pmtok.ParseError, match="empty file"):
        pmtok.read_mesh_bytes(b"", "obj")
    with pytest.raises(ValueError, match="unknown mesh format"):
        pmtok.read_mesh_bytes(data, "fbx")


def test_gltf_with_external_buffers_cannot_be_read_from_memory(tmp_path):
    (tmp_path / "m.bin").write_bytes(np.array([0, 0, 0, 1, 0, 0, 0, 1, 0], dtype=np.float32).tobytes())
    gltf = ('{"asset":{"version":"2.0"},"buffers":[{"uri":"m.bin","byteLength":36}],'
            '"bufferViews":[{"buffer":0,"byteLength":36}],'
            '"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],'
            '"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]}')
    (tmp_path / "m.gltf").write_text(gltf)
    assert len(pmtok.read_mesh(str(tmp_path / "m.gltf"))[0]) == 3
    with pytest.raises(pmtok.UnsupportedError, match="cannot be read from memory"):
        pmtok.read_mesh_bytes(gltf.encode(), "gltf")


def test_unreadable_file_is_an_oserror(tmp_path):
    with pytest.raises(OSError, match="cannot open"):
        pmtok.encode_file(str(tmp_path / "missing.obj"))
    (tmp_path / "x.obj").write_text("v 1 2\nf 1 2 3\n")
    with pytest.raises(pmtok.ParseError, match="x.obj"):
        pmtok.read_mesh(str(tmp_path / "x.obj"))


@pytest.mark.skipif(not (CORPUS / "formats").is_dir(), reason="../shared/corpus/formats is absent")
def test_every_format_test_file_reads_or_raises_a_pmtok_error():
    files = [p for p in (CORPUS / "formats").rglob("*") if p.suffix.lower() in (".obj", ".ply", ".off", ".stl", ".glb", ".gltf")]
    read = 0
    for p in files:
        try:
            pmtok.read_mesh(str(p))
            read += 1
        except pmtok.PmtokError as e:
            assert str(e).startswith(str(p)), (p, str(e))
        # The same bytes from memory behave the same, but for external files.
        try:
            pmtok.read_mesh_bytes(p.read_bytes(), p.suffix[1:], name=str(p))
        except pmtok.PmtokError:
            pass
    assert read > len(files) // 2
