"""PyTorch helpers: guided sampling with the exact mask, and datasets of token sequences.

Needs PyTorch (Debian: python3-torch); ``import pmtok`` works without it. Nothing here imports
transformers: :class:`GuidedLogitsProcessor` and :func:`prefix_allowed_tokens_fn` are shaped as
Hugging Face ``generate()`` expects them, duck-typed.
"""

import bisect
import glob
import json
import os

import numpy as np
import torch

from . import _compat, _pmtok
from ._compat import _NO_VALUE
from .errors import MeshRejected, PmtokError

__all__ = [
    "GuidedLogitsProcessor", "prefix_allowed_tokens_fn", "sample", "ShardDataset", "MeshDataset", "collate",
]


class _SharedEpoch:
    """The epoch as one int64 in shared memory, so ``set_epoch`` in the main process reaches
    DataLoader workers that outlive an epoch (``persistent_workers=True``), however they started
    (fork, spawn, forkserver: torch's multiprocessing shares the storage instead of copying it)."""

    def __init__(self, epoch=0):
        self._value = torch.full((1,), int(epoch), dtype=torch.int64).share_memory_()

    def get(self):
        return int(self._value[0])

    def set(self, epoch):
        self._value[0] = int(epoch)


def _as_item(tokens, dtype):
    """A token array as what a dataset yields: a 1-D tensor of ``dtype``, or with None the array itself.
    (torch 1.13 cannot take uint16 arrays: they are widened in NumPy first.)"""
    if dtype is None:
        return tokens
    return torch.from_numpy(np.asarray(tokens).astype(np.int64)).to(dtype)


class GuidedLogitsProcessor:
    """Sets the logits of every token the decoder would refuse to ``-inf``.

    ``processor(input_ids, scores) -> scores``, as a Hugging Face LogitsProcessor: ``input_ids`` is the
    (B, L) batch generated so far (starting with <bos>), ``scores`` the (B, V) next-token logits; V may
    exceed pmtok's vocabulary (the extra ids are masked). Tokens not yet seen are fed to one decoder
    per row (a BatchDecoder); a row that has ended allows only <pad>. With ``max_tokens``, the mask offers
    only what can still be finished within ``max_tokens`` tokens in all, so no sequence stops inside a
    face or a vsplit (see Decoder's ``max_tokens``). ``scheme`` is the token layout the model emits
    ("vertexregen", "compact", "compact-v2" or "compact-v1").

    A token the decoder refuses (a sampler that ignored the mask) raises ValueError naming the row, and
    so does a row that no token can follow: without ``max_tokens``, faces that can never become a valid
    M0 in a crowded grid (docs/format.md §5; only tiny ``bins`` get there).
    """

    def __init__(self, bins=128, batch_size=1, max_tokens=None, scheme="vertexregen", *, max_len=_NO_VALUE):
        max_tokens = _compat.renamed(max_tokens, max_len, "GuidedLogitsProcessor(max_len=)", "max_tokens=")
        self.bins = bins
        self.batch_size = batch_size
        self.max_tokens = max_tokens
        self.scheme = scheme
        self.vocabulary = _pmtok.Vocabulary(bins, scheme)
        self.vocab_size = self.vocabulary.size
        self._batch = _pmtok.BatchDecoder(batch_size, bins=bins, max_tokens=max_tokens, scheme=scheme)
        self._mask = np.zeros((batch_size, self.vocab_size), dtype=bool)
        self._fed = 0

    @property
    def max_len(self):
        _compat.warn("GuidedLogitsProcessor.max_len", "max_tokens")
        return self.max_tokens

    def reset(self):
        self._batch.reset()
        self._fed = 0

    @property
    def decoders(self):
        return self._batch

    def _feed(self, input_ids):
        ids = input_ids.detach().to("cpu").numpy()
        if ids.shape[0] != self.batch_size:
            raise ValueError(f"input_ids: expected {self.batch_size} rows, got {ids.shape[0]}")
        if ids.shape[1] < self._fed:
            self.reset()  # a new generation with the same processor
        for column in range(self._fed, ids.shape[1]):
            status = self._batch.step(ids[:, column])
            refused = np.nonzero(status == 2)[0]
            if refused.size:
                row = int(refused[0])
                raise ValueError(f"row {row}: token {int(ids[row, column])} at position {column} was refused "
                                 f"({self._batch.error(row)})")
        self._fed = ids.shape[1]

    def __call__(self, input_ids, scores):
        self._feed(input_ids)
        self._batch.allowed(self._mask)
        stuck = np.flatnonzero(~self._mask.any(axis=1))
        if stuck.size:
            raise ValueError(f"row {int(stuck[0])}: no token can follow this prefix (an M0 that can no longer "
                             "become a manifold in a crowded grid); sample with max_tokens, which never gets there")
        allowed = torch.from_numpy(self._mask).to(scores.device)
        out = scores.clone()
        width = min(out.shape[1], self.vocab_size)
        out[:, :width] = out[:, :width].masked_fill(~allowed[:, :width], float("-inf"))
        if out.shape[1] > self.vocab_size:
            out[:, self.vocab_size:] = float("-inf")
        return out


def prefix_allowed_tokens_fn(bins=128, max_tokens=None, scheme="vertexregen", *, max_len=_NO_VALUE):
    """A ``prefix_allowed_tokens_fn(batch_id, input_ids) -> list[int]`` for Hugging Face ``generate()``.

    The VertexRegen authors sample through this hook; their own function offers every position for
    ``t`` and any coordinate in M0, so it is not exact. This one is: it keeps a Decoder per batch id,
    feeds the tokens it has not seen (a prefix that does not extend the previous one, as in beam
    search, is replayed from the start) and returns exactly the ids the decoder accepts. With
    ``max_tokens``, only what can still be finished within that many tokens (Decoder's ``max_tokens``).
    """
    max_tokens = _compat.renamed(max_tokens, max_len, "prefix_allowed_tokens_fn(max_len=)", "max_tokens=")
    decoders = {}
    pad = [_pmtok.Vocabulary(bins, scheme).pad]  # what a refused prefix may still be followed by

    def allowed(batch_id, input_ids):
        ids = [int(t) for t in (input_ids.tolist() if hasattr(input_ids, "tolist") else input_ids)]
        entry = decoders.get(batch_id)
        if entry is None or ids[: len(entry[1])] != entry[1]:
            entry = (_pmtok.Decoder(bins, max_tokens=max_tokens, scheme=scheme), [])
            decoders[batch_id] = entry
        decoder, fed = entry
        for t in ids[len(fed):]:
            if not decoder.feed(t):
                return list(pad)
            fed.append(t)
        ids_allowed = np.flatnonzero(decoder.allowed()).tolist()
        return ids_allowed if ids_allowed else list(pad)

    return allowed


@torch.no_grad()
def sample(model, batch_size, max_tokens=None, *, bins=128, temperature=1.0, top_k=None, guided=True,
           generator=None, device=None, scheme="vertexregen", max_len=_NO_VALUE):
    """Samples ``batch_size`` sequences from ``model(input_ids) -> logits`` ((B, L) -> (B, L, V)).

    Starts every row with <bos> and draws one token per step from the last position's logits, divided
    by ``temperature`` and limited to the ``top_k`` best, for at most ``max_tokens`` tokens (required).
    With ``guided`` (the default) a GuidedLogitsProcessor masks every invalid token, so every row ends
    with <eos> within ``max_tokens`` and decodes. Returns a list of 1-D int64 numpy arrays, each cut
    after its <eos> (or at max_tokens when unguided).
    """
    max_tokens = _compat.renamed(max_tokens, max_len, "sample(max_len=)", "max_tokens=")
    if max_tokens is None:
        raise TypeError("sample() needs max_tokens")
    voc = _pmtok.Vocabulary(bins, scheme)
    device = device or next(iter(model.parameters())).device
    ids = torch.full((batch_size, 1), voc.bos, dtype=torch.long, device=device)
    processor = GuidedLogitsProcessor(bins, batch_size, max_tokens=max_tokens, scheme=scheme) if guided else None
    finished = torch.zeros(batch_size, dtype=torch.bool, device=device)
    while ids.shape[1] < max_tokens and not bool(finished.all()):
        logits = model(ids)[:, -1, :].float()
        if processor is not None:
            logits = processor(ids, logits)
        logits = logits / max(temperature, 1e-6)
        if top_k is not None and top_k < logits.shape[1]:
            kth = torch.topk(logits, top_k, dim=1).values[:, -1:]
            logits = logits.masked_fill(logits < kth, float("-inf"))
        probs = torch.softmax(logits, dim=1)
        token = torch.multinomial(probs, 1, generator=generator).squeeze(1)
        token = torch.where(finished, torch.full_like(token, voc.pad), token)
        ids = torch.cat([ids, token[:, None]], dim=1)
        finished |= token == voc.eos
    out = []
    for row in ids.cpu().numpy():
        end = np.flatnonzero(row == voc.eos)
        out.append(row[: end[0] + 1] if end.size else row)
    return out


def collate(batch, pad_id=0):
    """Pads a list of 1-D token sequences (tensors or arrays) into {"input_ids": (B, L) long,
    "attention_mask": (B, L) long}.

    Items that are None or have no tokens (meshes a MeshDataset skipped or reported) are left out.
    """
    def as_long(tokens):
        return tokens.to(torch.long) if isinstance(tokens, torch.Tensor) else _as_item(tokens, torch.long)

    rows = [as_long(b["tokens"] if isinstance(b, dict) else b) for b in batch
            if b is not None and (not isinstance(b, dict) or "tokens" in b)]
    width = max((len(r) for r in rows), default=0)
    ids = torch.full((len(rows), width), pad_id, dtype=torch.long)
    mask = torch.zeros((len(rows), width), dtype=torch.long)
    for i, r in enumerate(rows):
        ids[i, : len(r)] = r
        mask[i, : len(r)] = 1
    return {"input_ids": ids, "attention_mask": mask}


class ShardDataset(torch.utils.data.Dataset):
    """The sequences of a ``pmtok dataset`` (or ``pmtok.build_dataset``) output directory.

    Map-style over every sequence of every shard, in shard order. An item is a 1-D tensor of
    ``dtype`` (int64 by default, which torch's default collate stacks; ``dtype=None`` gives the uint16
    NumPy view into the memory map, no copy). Shards (``tokens-NNNNN.npy`` with ``offsets-NNNNN.npy``)
    are memory-mapped lazily, in each process that reads them: the dataset pickles small, whatever the
    data, so DataLoader workers started with fork, spawn or forkserver all work. With ``max_tokens``, a
    longer sequence is cropped at a vsplit boundary with <eos> appended, so the crop is still a valid
    sequence (a coarser level). With ``augment``, every item is moved by
    ProgressiveMesh.augmented(seed, index, epoch + 1, max_scale) without simplifying again (``max_scale``
    >= 1, per-axis scales drawn from [1, max_scale]); call ``set_epoch`` before each epoch: the epoch
    lives in shared memory, so it reaches ``persistent_workers=True`` workers too. Batch with
    :func:`collate` (pads) or, for equal lengths, torch's default collate.
    """

    def __init__(self, root, *, max_tokens=None, augment=False, max_scale=1.25, seed=0, dtype=torch.int64,
                 max_len=_NO_VALUE):
        max_tokens = _compat.renamed(max_tokens, max_len, "ShardDataset(max_len=)", "max_tokens=")
        if augment is None:  # the default before pmtok 1.0
            augment = False
        elif not isinstance(augment, bool):  # before 1.0, augment was the max scale
            _compat.warn("ShardDataset(augment=<max scale>)", "ShardDataset(augment=True, max_scale=<max scale>)")
            augment, max_scale = True, float(augment)
        self.root = root
        vocab_path = os.path.join(root, "vocab.json")
        if not os.path.exists(vocab_path):
            raise FileNotFoundError(f"{root}: no vocab.json (not a pmtok dataset directory, or not finished)")
        with open(vocab_path) as f:
            vocab = json.load(f)
        self.bins = vocab["bins"]
        self.scheme = vocab.get("scheme", "vertexregen")  # datasets from before schemes are vertexregen
        self._token_files = sorted(glob.glob(os.path.join(root, "tokens-*.npy")))
        self._starts = [0]
        for path in self._token_files:
            offsets = np.load(path.replace("tokens-", "offsets-"), mmap_mode="r")
            self._starts.append(self._starts[-1] + len(offsets) - 1)
            del offsets
        self._maps = None  # [(tokens, offsets)] per shard, opened on first use in each process
        self.max_tokens = max_tokens
        self.augment = augment
        self.max_scale = max_scale
        self.seed = seed
        self.dtype = dtype
        self._epoch = _SharedEpoch()

    @property
    def epoch(self):
        return self._epoch.get()

    @property
    def max_len(self):
        _compat.warn("ShardDataset.max_len", "max_tokens")
        return self.max_tokens

    def set_epoch(self, epoch):
        self._epoch.set(epoch)

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_maps"] = None  # maps are per process; the receiver opens its own
        return state

    def _shard(self, shard):
        if self._maps is None:
            self._maps = [None] * len(self._token_files)
        if self._maps[shard] is None:
            path = self._token_files[shard]
            self._maps[shard] = (np.load(path, mmap_mode="r"),
                                 np.load(path.replace("tokens-", "offsets-"), mmap_mode="r"))
        return self._maps[shard]

    def __len__(self):
        return self._starts[-1]

    def __getitem__(self, index):
        if index < 0:
            index += len(self)
        if not 0 <= index < len(self):
            raise IndexError(f"index {index} out of range for {len(self)} sequences")
        shard = bisect.bisect_right(self._starts, index) - 1
        i = index - self._starts[shard]
        tokens_map, offsets = self._shard(shard)
        tokens = tokens_map[int(offsets[i]): int(offsets[i + 1])]
        if self.augment:
            pm = _pmtok.ProgressiveMesh.from_tokens(tokens, bins=self.bins, scheme=self.scheme)
            tokens = pm.augmented(self.seed, index, self.epoch + 1, self.max_scale).tokens(scheme=self.scheme)
        if self.max_tokens is not None and len(tokens) > self.max_tokens:
            tokens = _pmtok.truncate_tokens(tokens, self.max_tokens, bins=self.bins, scheme=self.scheme)
        return _as_item(tokens, self.dtype)

    def __repr__(self):
        extra = f", max_tokens={self.max_tokens}" if self.max_tokens is not None else ""
        if self.augment:
            extra += f", augment=True, max_scale={self.max_scale}"
        return (f"ShardDataset({self.root!r}: {len(self)} sequences in {len(self._token_files)} shards, "
                f"bins={self.bins}, scheme={self.scheme!r}{extra}, seed={self.seed}, dtype={self.dtype}, "
                f"epoch={self.epoch})")


class MeshDataset(torch.utils.data.Dataset):
    """Tokenizes mesh files on the fly, in DataLoader workers.

    Item ``i`` encodes ``paths[i]`` (pmtok.encode_file with ``bins``, ``engine``, ``max_tokens``,
    ``repair`` and ``scheme``). With ``augment``, the mesh is first transformed by
    random_augmentation(seed, i, epoch + 1) (a quarter turn, a scale in [0.9, 1.1] and a shift), so the
    tokens are a function of (seed, epoch, index) only, whatever the worker count; call ``set_epoch``
    before each epoch (it reaches ``persistent_workers=True`` workers too). A rejected or unreadable
    mesh gives None when ``on_error="skip"`` (collate drops it), a dict {"path", "reason", "detail"}
    with ``"report"``, or raises with ``"raise"``. Items are dicts {"tokens", "path"}, ``tokens`` a
    1-D tensor of ``dtype`` (int64 by default; None: the uint16 NumPy array). Safe with
    ``num_workers > 0`` under fork, spawn and forkserver: workers share nothing but the epoch.
    """

    def __init__(self, paths, *, bins=128, engine="fast", max_tokens=None, repair=False, augment=False, seed=0,
                 on_error="skip", scheme="vertexregen", dtype=torch.int64):
        if on_error not in ("skip", "report", "raise"):
            raise ValueError("on_error: expected 'skip', 'report' or 'raise'")
        self.paths = list(paths)
        self.bins, self.engine, self.max_tokens, self.repair = bins, engine, max_tokens, repair
        self.augment, self.seed, self.on_error, self.scheme = augment, seed, on_error, scheme
        self.dtype = dtype
        self._epoch = _SharedEpoch()

    @property
    def epoch(self):
        return self._epoch.get()

    def set_epoch(self, epoch):
        self._epoch.set(epoch)

    def __len__(self):
        return len(self.paths)

    def __getitem__(self, index):
        path = self.paths[index]
        augmentation = _pmtok.random_augmentation(self.seed, index, self.epoch + 1) if self.augment else None
        try:
            r = _pmtok.encode_file(path, bins=self.bins, engine=self.engine, max_tokens=self.max_tokens,
                                   repair=self.repair, augmentation=augmentation, scheme=self.scheme)
        except (MeshRejected, PmtokError) as e:
            if self.on_error == "raise":
                raise
            if self.on_error == "skip":
                return None
            return {"path": path, "reason": getattr(e, "reason", e.kind), "detail": str(e)}
        return {"tokens": _as_item(r.tokens, self.dtype), "path": path}

    def __repr__(self):
        return (f"MeshDataset({len(self.paths)} paths, bins={self.bins}, engine={self.engine!r}, "
                f"scheme={self.scheme!r}, max_tokens={self.max_tokens!r}, repair={self.repair!r}, "
                f"augment={self.augment!r}, seed={self.seed}, on_error={self.on_error!r}, dtype={self.dtype}, "
                f"epoch={self.epoch})")
