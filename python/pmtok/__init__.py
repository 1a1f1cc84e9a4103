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
    Progress,
    ProgressiveMesh,
    Vocabulary,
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
    scheme_of,
    truncate_tokens,
    unigram_entropy_bits,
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

# The ids every scheme shares; <bos> and where coordinates start differ (Vocabulary has them).
PAD, EOS, SEP, NIL = 0, 2, 3, 4

_DEPRECATED = {
    "BOS": (1, "pmtok.BOS is vertexregen's <bos> only; use pmtok.Vocabulary(bins, scheme).bos"),
    "COORD_OFFSET": (5, "pmtok.COORD_OFFSET is vertexregen's only; use pmtok.Vocabulary(bins, scheme).coord_offset"),
}


def __getattr__(name):
    if name in _DEPRECATED:
        import warnings

        value, message = _DEPRECATED[name]
        warnings.warn(message, DeprecationWarning, stacklevel=2)
        return value
    raise AttributeError(f"module 'pmtok' has no attribute '{name}'")


def levels(tokens, *, bins=128, every=1, scheme=None):
    """Yields the mesh at every level, M0 first, as ``(grid_vertices, faces)``.

    ``every`` > 1 yields every ``every``-th level (and always the last). Each level is rebuilt from
    the previous one in time proportional to the splits in between, not to the mesh size. ``scheme``
    is the tokens' layout ("vertexregen", "compact", "compact-v2" or "compact-v1"); by default token 0
    names it (scheme_of).
    """
    if every < 1:
        raise ValueError("every: must be at least 1")
    pm = ProgressiveMesh.from_tokens(tokens, bins=bins, scheme=scheme)
    n = pm.num_splits
    for k in range(0, n + 1, every):
        yield pm.level(k)
    if n % every:
        yield pm.level(n)


def plot_levels(tokens, k=5, *, bins=128, scheme=None):
    """Draws ``k`` levels of detail side by side and returns the matplotlib ``Figure``.

    The levels are those ``pmtok lod --levels k`` writes: level ``round(i * n / (k - 1))`` for
    ``i = 0 … k - 1`` of the ``n`` vsplits (``k = 1``: the finest level alone), each drawn once
    (coinciding levels are merged). Each axes is 3-D, titled ``"level L: F faces"``, in grid
    coordinates with equal aspect. Needs matplotlib (Debian ``python3-matplotlib``), imported only
    here; the figure is not attached to pyplot, so it works without a display
    (``fig.savefig("levels.png")``). ``scheme`` is the tokens' layout, as in ``levels`` (by default
the one token 0 names).
    """
    if k < 1:
        raise ValueError("k: must be at least 1")
    from matplotlib.figure import Figure  # lazily: import pmtok must not need matplotlib
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    pm = ProgressiveMesh.from_tokens(tokens, bins=bins, scheme=scheme)
    chosen = pm.evenly_spaced_levels(k)
    face_counts = pm.level_face_counts()
    fig = Figure(figsize=(3 * len(chosen), 3.2))
    for column, level in enumerate(chosen):
        vertices, faces = pm.level(level)
        ax = fig.add_subplot(1, len(chosen), column + 1, projection="3d")
        # Grid y is up in the meshes pmtok reads; matplotlib's 3-D up is z.
        xyz = vertices[:, [0, 2, 1]].astype(float)
        ax.add_collection3d(Poly3DCollection(xyz[faces], facecolor=(0.43, 0.59, 0.78), edgecolor=(0.2, 0.3, 0.4),
                                             linewidth=0.1))
        ax.set_xlim(0, bins)
        ax.set_ylim(0, bins)
        ax.set_zlim(0, bins)
        ax.set_box_aspect((1, 1, 1))
        ax.set_axis_off()
        ax.set_title(f"level {level}: {int(face_counts[level])} faces")
    return fig


__all__ = [
    "Augmentation", "BatchDecoder", "Decoder", "EncodeResult", "Progress", "ProgressiveMesh", "Vocabulary", "__version__",
    "build_dataset", "content_hash", "decode", "dequantize", "encode", "encode_bytes", "encode_file",
    "expand_inputs", "levels", "plot_levels", "random_augmentation", "read_mesh", "read_mesh_bytes", "read_token_file",
    "scheme_of", "truncate_tokens", "unigram_entropy_bits", "verify", "vocabulary", "write_mesh", "write_token_file", "errors", "PmtokError", "ReadError",
    "ParseError", "UnsupportedError", "InvalidArgumentError", "InvalidSequenceError", "MeshRejected",
    "PAD", "EOS", "SEP", "NIL",
    # build_dataset in steps, for a scheduler (pmtok.dask)
    "DatasetOptions", "dataset_shards", "open_dataset", "build_dataset_shard", "finish_dataset", "dataset_summary_text",
]
