"""The guided-decoding mask from Python: exactly what feed accepts, single and batched."""

import numpy as np
import pytest

import pmtok
from conftest import DATA, faces_over_positions, is_oriented_manifold, torus


def walk(decoder, rng, steps, stop_rarely=True):
    """A random walk over the mask; yields (mask, token) before each feed."""
    for _ in range(steps):
        if decoder.done:
            return
        mask = decoder.allowed()
        choices = np.flatnonzero(mask)
        assert choices.size, f"the mask emptied after {decoder.position} tokens"
        t = int(rng.choice(choices))
        if stop_rarely and t in (pmtok.EOS, pmtok.SEP) and choices.size > 1 and rng.random() < 0.9:
            continue
        yield mask, t
        assert decoder.feed(t)


@pytest.mark.parametrize("bins", [8, 128])
def test_the_mask_is_exactly_what_feed_accepts(bins):
    rng = np.random.default_rng(bins)
    d = pmtok.Decoder(bins)
    assert d.phase == "start" and d.vocab_size == bins + 5
    for i, (mask, _) in enumerate(walk(d, rng, 400)):
        assert mask.dtype == np.bool_ and mask.shape == (d.vocab_size,)
        if i % 9 == 0:
            accepted = np.array([d.accepts(t) for t in range(d.vocab_size)])
            assert np.array_equal(mask, accepted)
    assert d.phase in ("base", "splits", "done")
    assert not d.accepts(-1) and not d.feed(70000)


def test_a_real_sequence_feeds_and_refusals_change_nothing():
    r = pmtok.encode_file(str(DATA / "bunny.obj"))
    d = pmtok.Decoder()
    for i, t in enumerate(r.tokens):
        mask = d.allowed()
        assert mask[t], i
        wrong = int(np.flatnonzero(~mask)[0])
        assert d.feed_error(wrong) is not None and d.position == i
        assert d.feed(int(t))
    assert d.done and d.phase == "done"
    v, f = d.mesh()
    assert faces_over_positions(v, f) == faces_over_positions(r.grid_vertices, r.faces)
    assert d.progressive() == r.progressive
    d.reset()
    assert d.position == 0 and d.phase == "start"


def test_batch_decoder_rows_match_single_decoders():
    bins, rows = 16, 5
    rng = np.random.default_rng(3)
    batch = pmtok.BatchDecoder(rows, bins, max_tokens=150)
    singles = [pmtok.Decoder(bins, max_tokens=150) for _ in range(rows)]
    mask = batch.allowed()
    for step in range(150):
        for i in range(rows):
            expected = singles[i].allowed() if not singles[i].done else np.eye(1, bins + 5, pmtok.PAD, dtype=bool)[0]
            assert np.array_equal(mask[i], expected), (step, i)
        tokens = np.array([int(rng.choice(np.flatnonzero(m))) for m in mask])
        tokens[0] = 1000 if step == 7 else tokens[0]  # one refused token
        status = batch.step(tokens, mask)
        for i in range(rows):
            if singles[i].done:
                assert status[i] == 3
            elif i == 0 and step == 7:
                assert status[i] == 2 and batch.error(0) == "out_of_vocabulary"
            else:
                assert singles[i].feed(int(tokens[i]))
                assert status[i] == (1 if singles[i].done else 0)
        if batch.done.all():
            break
    assert batch.done.all()  # the budget made every row end
    for i in range(rows):
        v, f = batch.decoder(i).mesh()
        assert is_oriented_manifold(v, f)
    with pytest.raises(ValueError, match="one per row"):
        batch.step(np.zeros(rows + 1, dtype=np.int64))
    with pytest.raises(TypeError, match="bool"):
        batch.allowed(np.zeros((rows, bins + 5), dtype=np.int8))


def test_a_budget_ends_every_walk_with_eos():
    rng = np.random.default_rng(11)
    for budget in (12, 30, 64, 200):
        for _ in range(10):
            d = pmtok.Decoder(16, max_tokens=budget)
            tokens = [t for _, t in walk(d, rng, 10_000)]
            assert d.done and len(tokens) <= budget
            v, f = pmtok.decode(np.array(tokens), bins=16)
            assert is_oriented_manifold(v, f)
