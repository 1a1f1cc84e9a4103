"""The compact token scheme from Python: chosen by ``scheme=``, recorded in token files, decoded
exactly, with a mask equal to what feed accepts."""

import numpy as np
import pytest

import pmtok
from conftest import DATA, faces_over_positions, torus


def test_compact_encodes_shorter_and_round_trips_exactly():
    plain = pmtok.encode_file(str(DATA / "bunny.obj"))
    compact = pmtok.encode_file(str(DATA / "bunny.obj"), scheme="compact")
    assert plain.scheme == "vertexregen" and compact.scheme == "compact"
    assert compact.tokens[0] == pmtok.vocabulary(scheme="compact")["bos"] == 7
    assert len(compact.tokens) < 0.5 * len(plain.tokens)
    assert compact.stats["escapes"] <= compact.stats["vsplits"] and "escapes" not in plain.stats
    v, f = pmtok.decode(compact.tokens, scheme="compact")
    assert faces_over_positions(v, f) == faces_over_positions(compact.grid_vertices, compact.faces)
    assert pmtok.verify(compact.tokens, (compact.grid_vertices, compact.faces), scheme="compact")["exact"]
    pm = pmtok.ProgressiveMesh.from_tokens(compact.tokens, scheme="compact")
    assert pm == compact.progressive
    assert np.array_equal(pm.tokens(scheme="compact"), compact.tokens)
    assert pm.stats(scheme="compact")["tokens"] == len(compact.tokens)
    # Every level decodes to the replayed level, and a truncated sequence is a coarser level.
    for k in (0, pm.num_splits // 2):
        level = pmtok.decode(compact.tokens, scheme="compact", splits=k)
        assert faces_over_positions(*level) == faces_over_positions(*pm.level(k))
    cut = pmtok.truncate_tokens(compact.tokens, 500, scheme="compact")
    assert len(cut) <= 500 and cut[-1] == pmtok.EOS
    assert np.array_equal(cut, pm.tokens(500, scheme="compact"))


def test_compact_v2_is_1_0_0s_layout_and_layout_3_adds_joint_tokens():
    v3, v2, v1 = (pmtok.Vocabulary(128, s) for s in ("compact", "compact-v2", "compact-v1"))
    assert (v3.bos, v2.bos, v1.bos) == (7, 6, 5)
    assert (v3.joint_skips, v3.joint_pairs, v3.joint_offset) == (32, 32, 1403) and v3.size == 2427
    assert v2.joint_offset is None and v2.size == 1402 and "joint_offset" not in v2.to_dict()
    assert v3.to_dict()["joint_offset"] == 1403
    new = pmtok.encode_file(str(DATA / "bunny.obj"), scheme="compact")
    old = pmtok.encode_file(str(DATA / "bunny.obj"), scheme="compact-v2")
    assert old.scheme == "compact-v2" and old.tokens[0] == 6 and pmtok.scheme_of(old.tokens) == "compact-v2"
    assert len(new.tokens) < len(old.tokens)
    joint = (new.tokens >= v3.joint_offset) & (new.tokens < v3.size)
    assert joint.sum() > 0.5 * new.stats["vsplits"]
    # The same splits in the same order, whichever layout spells them.
    assert pmtok.ProgressiveMesh.from_tokens(old.tokens) == pmtok.ProgressiveMesh.from_tokens(new.tokens)
    v, f = pmtok.decode(old.tokens)
    assert faces_over_positions(v, f) == faces_over_positions(old.grid_vertices, old.faces)


def test_a_sequence_is_read_in_the_scheme_its_first_token_names():
    mesh = torus(8, 5)
    compact, plain = pmtok.encode(*mesh, scheme="compact"), pmtok.encode(*mesh)
    # pmtok.decode(tokens) detects the scheme: the compact sequence decodes without scheme=.
    assert pmtok.scheme_of(compact.tokens) == "compact" and pmtok.scheme_of(plain.tokens) == "vertexregen"
    v, f = pmtok.decode(compact.tokens)
    assert faces_over_positions(v, f) == faces_over_positions(compact.grid_vertices, compact.faces)
    assert faces_over_positions(*pmtok.decode(compact.tokens, splits=3)) == faces_over_positions(
        *compact.progressive.level(3))
    assert pmtok.verify(compact.tokens, (compact.grid_vertices, compact.faces))["exact"]
    assert pmtok.ProgressiveMesh.from_tokens(compact.tokens) == compact.progressive
    assert np.array_equal(pmtok.truncate_tokens(compact.tokens, 300),
                          pmtok.truncate_tokens(compact.tokens, 300, scheme="compact"))
    assert len(list(pmtok.levels(compact.tokens, every=50))) == len(list(pmtok.levels(compact.tokens, every=50,
                                                                                     scheme="compact")))
    # A given scheme that disagrees with token 0 is an error naming both, for every reader.
    readers = [
        lambda t, s: pmtok.decode(t, scheme=s),
        lambda t, s: pmtok.decode(t, scheme=s, splits=1),
        lambda t, s: pmtok.verify(t, (compact.grid_vertices, compact.faces), scheme=s),
        lambda t, s: pmtok.ProgressiveMesh.from_tokens(t, scheme=s),
        lambda t, s: pmtok.truncate_tokens(t, 300, scheme=s),
        lambda t, s: next(pmtok.levels(t, scheme=s)),
    ]
    for read in readers:
        for tokens, wrong in ((compact.tokens, "vertexregen"), (plain.tokens, "compact")):
            with pytest.raises(pmtok.InvalidArgumentError, match="token 0 .*compact.*vertexregen|vertexregen.*compact") as e:
                read(tokens, wrong)
            assert isinstance(e.value, ValueError)
    # A first token that is no scheme's <bos> is still the decoder's expected_bos at token 0.
    with pytest.raises(pmtok.InvalidSequenceError, match="token 0 .*expected_bos"):
        pmtok.decode(plain.tokens[1:])


def test_the_layout_0_3_0_wrote_is_told_apart_by_its_first_token():
    mesh = torus(8, 5)
    old, new = pmtok.encode(*mesh, scheme="compact-v1"), pmtok.encode(*mesh, scheme="compact")
    assert old.tokens[0] != new.tokens[0]
    assert pmtok.scheme_of(old.tokens) == "compact-v1" and pmtok.scheme_of(new.tokens) == "compact"
    for r in (old, new):
        v, f = pmtok.decode(r.tokens)
        assert faces_over_positions(v, f) == faces_over_positions(r.grid_vertices, r.faces)
    with pytest.raises(pmtok.InvalidArgumentError, match="compact-v1.*compact|compact.*compact-v1"):
        pmtok.decode(old.tokens, scheme="compact")


def test_an_unknown_scheme_is_refused_by_name():
    with pytest.raises(pmtok.InvalidArgumentError, match="unknown token scheme"):
        pmtok.Decoder(scheme="sparse")


def test_the_compact_mask_is_exactly_what_feed_accepts():
    r = pmtok.encode(*torus(8, 5), scheme="compact")
    d = pmtok.Decoder(scheme="compact")
    assert d.scheme == "compact" and d.vocab_size == pmtok.vocabulary(scheme="compact")["size"]
    sep = int(np.flatnonzero(r.tokens == pmtok.SEP)[0])
    for t in r.tokens[: sep + 1]:
        assert d.feed(int(t))
    rng = np.random.default_rng(3)
    for step in range(150):
        mask = d.allowed()
        if step % 10 == 0:
            assert np.array_equal(mask, np.array([d.accepts(t) for t in range(d.vocab_size)]))
        choices = np.flatnonzero(mask)
        assert choices.size
        t = int(rng.choice(choices[choices != pmtok.EOS])) if choices.size > 1 else int(choices[0])
        assert d.feed(t)
    b = pmtok.BatchDecoder(2, scheme="compact")
    assert b.scheme == "compact" and b.decoder(0).scheme == "compact"


def test_token_files_record_the_scheme(tmp_path):
    r = pmtok.encode(*torus(8, 5), scheme="compact")
    for ext in ("json", "txt", "npy"):
        path = tmp_path / f"t.{ext}"
        pmtok.write_token_file(str(path), r.tokens, scheme="compact")
        tokens, info = pmtok.read_token_file(str(path))
        assert info["scheme"] == "compact" and np.array_equal(tokens, r.tokens)
    path = tmp_path / "v.json"
    pmtok.write_token_file(str(path), pmtok.encode(*torus(8, 5)).tokens)
    assert pmtok.read_token_file(str(path))[1]["scheme"] == "vertexregen"
    path.write_text(path.read_text().replace('"vertexregen"', '"sparse"'))
    with pytest.raises(pmtok.ParseError, match="unknown token scheme 'sparse'"):
        pmtok.read_token_file(str(path))
    options = pmtok.DatasetOptions(scheme="compact")
    import pickle
    assert pickle.loads(pickle.dumps(options)).scheme == "compact"


def test_torch_pieces_take_the_scheme(tmp_path):
    torch = pytest.importorskip("torch")
    import pmtok.torch as pt

    s = pmtok.build_dataset([str(DATA / "bunny.obj")], str(tmp_path / "ds"), scheme="compact")
    assert s["status"]["ok"] == 1
    ds = pt.ShardDataset(str(tmp_path / "ds"), max_tokens=300)
    assert ds.scheme == "compact" and len(ds[0]) <= 300
    # The crop is the compact sequence truncated at a vsplit boundary, and decodes.
    whole = pmtok.encode_file(str(DATA / "bunny.obj"), scheme="compact").tokens
    assert np.array_equal(ds[0], pmtok.truncate_tokens(whole, 300, scheme="compact"))
    pmtok.decode(ds[0], scheme="compact")
    processor = pt.GuidedLogitsProcessor(batch_size=1, scheme="compact")
    bos = pmtok.Vocabulary(128, "compact").bos
    scores = processor(torch.tensor([[bos]]), torch.zeros(1, processor.vocab_size))
    allowed = torch.isfinite(scores[0]).nonzero().flatten().tolist()
    d = pmtok.Decoder(scheme="compact")
    assert d.feed(bos)
    assert allowed == np.flatnonzero(d.allowed()).tolist()
