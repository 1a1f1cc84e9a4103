"""pmtok: progressive-mesh token sequences for mesh generative models.

A mesh is serialized as a coarse base mesh M0 plus the vertex splits that undo a chain of QEM
half-edge collapses (VertexRegen, ICCV 2025), so every prefix that ends at a vsplit is a valid mesh
at a coarser level of detail::

    <bos> M0 (9 tokens per face) <sep> vsplit (s l r t: 12 tokens, 10 at a border) ... <eos>

Numpy in, numpy out; the GIL is released while the C++ library works, so threads encode in
parallel. ``pmtok.torch`` (guided sampling, datasets) needs PyTorch, ``pmtok.dask`` (distributed
dataset builds) dask.distributed; ``import pmtok`` needs neither.

Quick tour::

    import pmtok
    r = pmtok.encode_file("bunny.obj")            # or pmtok.encode(vertices, faces)
    r.tokens                                       # 1-D uint16
    grid_vertices, faces = pmtok.decode(r.tokens)  # the quantized mesh, exactly
    d = pmtok.Decoder(bins=128)                    # guided decoding
    d.allowed()                                    # bool mask over the vocabulary
"""

from . import errors
from ._pmtok import (
    Augmentation,
    BatchDecoder,
    DatasetOptions,
    Decoder,
    EncodeResult,
    ProgressiveMesh,
    __version__,
    build_dataset,
    build_dataset_shard,
    content_hash,
    dataset_shards,
    dataset_summary_text,
    decode,
    dequantize,
    encode,
    encode_bytes,
    encode_file,
    expand_inputs,
    finish_dataset,
    open_dataset,
    random_augmentation,
    read_mesh,
    read_mesh_bytes,
    read_token_file,
    truncate_tokens,
    verify,
    vocabulary,
    write_mesh,
    write_token_file,
)
from .errors import (
    InvalidArgumentError,
    InvalidSequenceError,
    MeshRejected,
    ParseError,
    PmtokError,
    ReadError,
    UnsupportedError,
)

PAD, BOS, EOS, SEP, NIL, COORD_OFFSET = 0, 1, 2, 3, 4, 5


def levels(tokens, *, bins=128, every=1):
    """Yields the mesh at every level, M0 first, as ``(grid_vertices, faces)``.

    ``every`` > 1 yields every ``every``-th level (and always the last). Each level is rebuilt from
    the previous one in time proportional to the splits in between, not to the mesh size.
    """
    if every < 1:
        raise ValueError("every: must be at least 1")
    pm = ProgressiveMesh.from_tokens(tokens, bins)
    n = pm.num_splits
    for k in range(0, n + 1, every):
        yield pm.level(k)
    if n % every:
        yield pm.level(n)


__all__ = [
    "Augmentation", "BatchDecoder", "Decoder", "EncodeResult", "ProgressiveMesh", "__version__",
    "build_dataset", "content_hash", "decode", "dequantize", "encode", "encode_bytes", "encode_file",
    "expand_inputs", "levels", "random_augmentation", "read_mesh", "read_mesh_bytes", "read_token_file",
    "truncate_tokens", "verify", "vocabulary", "write_mesh", "write_token_file", "errors", "PmtokError", "ReadError",
    "ParseError", "UnsupportedError", "InvalidArgumentError", "InvalidSequenceError", "MeshRejected",
    "PAD", "BOS", "EOS", "SEP", "NIL", "COORD_OFFSET",
    # build_dataset in steps, for a scheduler (pmtok.dask)
    "DatasetOptions", "dataset_shards", "open_dataset", "build_dataset_shard", "finish_dataset", "dataset_summary_text",
]
