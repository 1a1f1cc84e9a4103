#!/usr/bin/python3
"""The learning benchmark: which token layout does one small model learn best? (docs/learning.md)

    bench/learn.py --schemes meshxl,vertexregen,compact --minutes M --seeds K [--corpus DIR]

Every scheme's sequences of the same meshes train the same causal transformer (width, depth,
optimizer, learning-rate schedule, tokens per step and number of steps all fixed; only the
vocabulary's embedding and output rows differ), and the held-out split scores it. One JSON object per
scheme and seed on stdout (progress on stderr):

  scheme             the layout: meshxl (the face list alone, 9 coordinates per face in M0's canonical
                     order, between <bos> and <eos>: the baseline), vertexregen, compact (what
                     `--scheme compact` writes in this build), compact-v2 (1.0.0's compact layout),
                     compact-v1 (0.3.0's compact layout)
  seed               the model's initialization and the order of its training windows
  tokens_per_face    held-out tokens (<bos>, <sep>, <eos> included) / held-out faces of the full meshes
  bits_per_face      the held-out negative log-likelihood in bits, summed over every token after <bos>
                     (the model is given <bos>), over the held-out faces: sum over meshes / sum of
                     faces, so meshes weigh by their size. Sequences longer than the context are scored
                     with a sliding window (stride half the context; every token once, with at least
                     half a context before it), the same for every scheme. Also as nll_bits_per_face.
  valid_guided       the share of samples that decode to a manifold. Progressive schemes: sampled
                     with pmtok.torch.sample and the exact mask (guided), valid when pmtok.decode
                     accepts the sequence. meshxl has no mask: sampled unguided, valid when the whole
                     faces it wrote before <eos> or the sample length form a valid oriented manifold
                     (pmtok.decode of them as an M0); "guided" says which.
  fixed_width_bits_per_face, entropy_bits_per_face
                     the training-free measures of the held-out sequences (pmtok stats' keys)

Steps are equal across schemes (same model, same tokens per step; only the output layer grows with
the vocabulary): the step time is measured once at start-up with the largest vocabulary of the run,
and steps = the training share of --minutes / that time, then fixed for every scheme and seed
(--steps fixes it outright). The split is 90/10 by
a hash of each mesh's path relative to the corpus; the training split also gets --variants - 1
augmented copies of each mesh (pmtok.random_augmentation, as `pmtok dataset --variants`), the
held-out split only the originals.
"""

import argparse
import concurrent.futures
import hashlib
import json
import math
import os
import pickle
import sys
import time

import numpy as np


def default_threads():
    """The cores this process may use less the load already on them (the machine may be shared), at least 1."""
    cores = len(os.sched_getaffinity(0))
    return max(1, min(cores, cores - int(os.getloadavg()[0] + 0.5) + 1))


os.environ.setdefault("OPENBLAS_NUM_THREADS", str(default_threads()))  # before torch loads OpenBLAS
import torch  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "build", "python"))  # the build's module, unless PYTHONPATH has one
import pmtok  # noqa: E402
import pmtok.torch as pt  # noqa: E402

# The pmtok scheme each benchmark scheme encodes with (meshxl is built from vertexregen's M0 order).
PMTOK_SCHEME = {"vertexregen": "vertexregen", "compact": "compact", "compact-v2": "compact-v2",
                "compact-v1": "compact-v1", "meshxl": "vertexregen"}

# meshxl's ids: the reference (vertexregen) vocabulary's, whose <bos> <eos> <sep> and coordinate
# offset do not depend on bins.
REFERENCE = pmtok.Vocabulary(128)

# The one model (fixed: change them only for every scheme at once).
WIDTH, DEPTH, HEADS, CONTEXT, BATCH = 64, 3, 2, 128, 16  # BATCH x CONTEXT tokens per step
LR, WARMUP, WEIGHT_DECAY = 3e-3, 0.1, 0.01  # AdamW; linear warm-up over WARMUP of the steps, cosine to LR/10
TRAIN_SHARE = 0.5  # of --minutes per scheme and seed; the rest scores the held-out split and samples


def log(*args):
    print(*args, file=sys.stderr, flush=True)


def blas_check():
    """One matmul timing: the GFLOP/s torch gets and the libblas it loaded (scripts/install-deps.sh
    installs OpenBLAS; the reference BLAS is ~30x slower)."""
    a, b = torch.randn(512, 512), torch.randn(512, 512)
    a @ b
    start, n = time.perf_counter(), 8
    for _ in range(n):
        a @ b
    gflops = 2 * 512**3 * n / (time.perf_counter() - start) / 1e9
    blas = "unknown"
    with open("/proc/self/maps") as maps:
        for line in maps:
            if "blas" in line.split("/")[-1]:
                blas = os.path.realpath(line.split()[-1])
                break
    return gflops, blas


def face_count(path):
    try:
        return len(pmtok.read_mesh(path)[1])
    except pmtok.PmtokError:
        return 0  # unreadable: encoding reports it as rejected


def in_held_out(relpath):
    return hashlib.sha256(relpath.encode()).digest()[0] % 10 == 0


def meshxl_tokens(grid_vertices, faces):
    """<bos>, M's faces in M0's canonical order (docs/format.md §4) as 9 coordinate tokens, <eos>; the
    reference vocabulary's ids, so pmtok.decode can check samples."""
    v = np.asarray(grid_vertices, dtype=np.int64)
    order = np.lexsort((v[:, 2], v[:, 0], v[:, 1]))  # by (y, x, z)
    rank = np.empty(len(v), dtype=np.int64)
    rank[order] = np.arange(len(v))
    f = rank[np.asarray(faces, dtype=np.int64)]
    f = np.stack([np.roll(row, -int(np.argmin(row))) for row in f]) if len(f) else f.reshape(0, 3)
    f = f[np.lexsort((f[:, 2], f[:, 1], f[:, 0]))]
    coords = v[order][f].reshape(-1) + REFERENCE.coord_offset
    return np.concatenate([[REFERENCE.bos], coords, [REFERENCE.eos]]).astype(np.int64)


def encode_one(path, variant, seed, bins, schemes):
    """[sequence_item() per scheme] of one mesh (variant 0 the original), or None when pmtok rejects it;
    each pmtok scheme is encoded once."""
    aug = pmtok.random_augmentation(seed, pmtok.content_hash(path), variant) if variant else None
    try:
        results = {s: pmtok.encode_file(path, bins=bins, augmentation=aug, scheme=s)
                   for s in sorted({PMTOK_SCHEME[x] for x in schemes})}
    except (pmtok.MeshRejected, pmtok.PmtokError):
        return None
    return [sequence_item(s, results, bins) for s in schemes]


def sequence_item(scheme, results, bins):
    """(tokens, faces of M, fixed-width bits, entropy bits) of one mesh in `scheme`."""
    r = results[PMTOK_SCHEME[scheme]]
    faces = int(r.stats["faces"])
    if scheme == "meshxl":
        t = meshxl_tokens(r.grid_vertices, r.faces)
        return t, faces, len(t) * math.log2(pmtok.vocabulary(bins)["size"]), pmtok.unigram_entropy_bits(t)
    return (np.asarray(r.tokens, dtype=np.int64), faces, r.stats["bits_per_face"] * faces,
            r.stats["entropy_bits_per_face"] * faces)


def encode_corpus(paths, corpus, schemes, variants, bins, jobs):
    """{scheme: {"train": [...], "held_out": [...]}} of sequence_item()s. A mesh is kept only when every
    scheme accepts it, so all schemes see the same meshes."""
    units = []
    for path in paths:
        held = in_held_out(os.path.relpath(path, corpus))
        units += [(path, variant, held) for variant in range(1 if held else variants)]
    out = {s: {"train": [], "held_out": []} for s in schemes}
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        for (path, variant, held), items in zip(units, pool.map(lambda u: encode_one(u[0], u[1], 0, bins, schemes), units)):
            if items is None:
                continue
            for s, item in zip(schemes, items):
                out[s]["held_out" if held else "train"].append(item)
    return out


class Block(torch.nn.Module):
    def __init__(self):
        super().__init__()
        self.norm1, self.norm2 = torch.nn.LayerNorm(WIDTH), torch.nn.LayerNorm(WIDTH)
        self.attn = torch.nn.MultiheadAttention(WIDTH, HEADS, batch_first=True)
        self.mlp = torch.nn.Sequential(torch.nn.Linear(WIDTH, 4 * WIDTH), torch.nn.GELU(),
                                       torch.nn.Linear(4 * WIDTH, WIDTH))

    def forward(self, x, mask):
        h = self.norm1(x)
        x = x + self.attn(h, h, h, attn_mask=mask, need_weights=False)[0]
        return x + self.mlp(self.norm2(x))


class Model(torch.nn.Module):
    """A pre-norm GPT: token and learned position embeddings, DEPTH blocks, a tied output layer. Longer
    inputs see only their last CONTEXT tokens (pmtok.torch.sample feeds the whole prefix)."""

    def __init__(self, vocab_size):
        super().__init__()
        self.embed = torch.nn.Embedding(vocab_size, WIDTH)
        self.position = torch.nn.Parameter(torch.zeros(CONTEXT, WIDTH))
        self.blocks = torch.nn.ModuleList(Block() for _ in range(DEPTH))
        self.norm = torch.nn.LayerNorm(WIDTH)
        torch.nn.init.normal_(self.embed.weight, std=0.02)
        torch.nn.init.normal_(self.position, std=0.02)

    def forward(self, ids):
        ids = ids[:, -CONTEXT:]
        n = ids.shape[1]
        x = self.embed(ids) + self.position[:n]
        mask = torch.triu(torch.full((n, n), float("-inf")), diagonal=1)
        for block in self.blocks:
            x = block(x, mask)
        return self.norm(x) @ self.embed.weight.T


def windows_for_training(sequences, rng, count):
    """`count` windows of CONTEXT + 1 tokens: a sequence drawn in proportion to its length, a start
    uniform over its positions; a shorter tail is padded (<pad> targets are not scored)."""
    lengths = np.array([len(t) for t in sequences], dtype=np.float64)
    picks = rng.choice(len(sequences), size=count, p=lengths / lengths.sum())
    batch = np.full((count, CONTEXT + 1), pmtok.PAD, dtype=np.int64)
    for row, i in enumerate(picks):
        t = sequences[i]
        start = int(rng.integers(0, max(1, len(t) - CONTEXT)))
        piece = t[start: start + CONTEXT + 1]
        batch[row, : len(piece)] = piece
    return torch.from_numpy(batch)


def lr_at(step, steps):
    warm = max(1, int(WARMUP * steps))
    if step < warm:
        return LR * (step + 1) / warm
    progress = (step - warm) / max(1, steps - warm)
    return LR * (0.1 + 0.9 * 0.5 * (1 + math.cos(math.pi * progress)))


def train_step(model, optimizer, batch):
    logits = model(batch[:, :-1])
    loss = torch.nn.functional.cross_entropy(logits.reshape(-1, logits.shape[-1]), batch[:, 1:].reshape(-1),
                                             ignore_index=pmtok.PAD)
    optimizer.zero_grad(set_to_none=True)
    loss.backward()
    torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
    optimizer.step()
    return float(loss)


def make_optimizer(model):
    return torch.optim.AdamW(model.parameters(), lr=LR, betas=(0.9, 0.95), weight_decay=WEIGHT_DECAY)


def scoring_windows(tokens):
    """Sliding windows over one sequence: (start, first scored target) pairs. A window feeds
    tokens[start : start + CONTEXT] and predicts the next token at each place; every target
    (index 1 .. n-1) is scored once, in the first window that holds it after half a context."""
    n, stride = len(tokens), CONTEXT // 2
    out, scored, start = [], 1, 0
    while scored < n:
        out.append((start, scored))
        scored = start + CONTEXT + 1
        start += stride
    return out


@torch.no_grad()
def held_out_nll_bits(model, sequences):
    """The sum over sequences of -log2 p(token | the tokens before it in its window)."""
    rows = []
    for t in sequences:
        for start, first in scoring_windows(t):
            rows.append((t, start, first))
    total = 0.0
    for k in range(0, len(rows), 64):
        chunk = rows[k: k + 64]
        ids = torch.full((len(chunk), CONTEXT + 1), pmtok.PAD, dtype=torch.long)
        weight = torch.zeros((len(chunk), CONTEXT))
        for row, (t, start, first) in enumerate(chunk):
            piece = t[start: start + CONTEXT + 1]
            ids[row, : len(piece)] = torch.from_numpy(piece)
            # target j (position start + j + 1) is scored when it is new and exists
            lo, hi = first - start - 1, len(piece) - 1
            weight[row, lo:hi] = 1
        logp = torch.log_softmax(model(ids[:, :-1]), dim=-1)
        nll = -logp.gather(2, ids[:, 1:, None]).squeeze(2)
        total += float((nll * weight).sum()) / math.log(2)
    return total


def sample_validity(model, scheme, bins, count, seed):
    """(share of valid samples, guided)"""
    generator = torch.Generator().manual_seed(seed)
    if scheme == "meshxl":
        samples = pt.sample(model, count, CONTEXT, bins=bins, guided=False, generator=generator)
        valid = 0
        for s in samples:
            body = s[1:-1] if s[-1] == REFERENCE.eos else s[1:]
            coords = body[: len(body) // 9 * 9]
            if len(coords) == 0 or not np.all((coords >= REFERENCE.coord_offset) & (coords < REFERENCE.coord_offset + bins)):
                continue
            try:
                pmtok.decode(np.concatenate([[REFERENCE.bos], coords, [REFERENCE.sep, REFERENCE.eos]]).astype(np.uint16),
                             bins=bins)
                valid += 1
            except pmtok.PmtokError:
                pass
        return valid / count, False
    name = PMTOK_SCHEME[scheme]
    try:
        samples = pt.sample(model, count, CONTEXT, bins=bins, guided=True, generator=generator, scheme=name)
    except ValueError as e:  # a row no token can follow: the mask failed, so every sample counts invalid
        log(f"learn: {scheme}: guided sampling failed: {e}")
        return 0.0, True
    valid = 0
    for s in samples:
        try:
            pmtok.decode(s.astype(np.uint16), bins=bins, scheme=name)
            valid += 1
        except pmtok.PmtokError:
            pass
    return valid / count, True


def vocab_size(scheme, bins):
    return pmtok.vocabulary(bins, scheme=PMTOK_SCHEME[scheme])["size"]


def calibrate_step_seconds(vocabulary):
    """Seconds per training step of the one model with the largest vocabulary of the run (its output
    layer is the one part whose size depends on the scheme), from a few steps."""
    torch.manual_seed(0)
    model = Model(vocabulary)
    optimizer = make_optimizer(model)
    batch = torch.randint(5, 100, (BATCH, CONTEXT + 1))
    train_step(model, optimizer, batch)
    start, n = time.perf_counter(), 4
    for _ in range(n):
        train_step(model, optimizer, batch)
    return (time.perf_counter() - start) / n


def run(scheme, seed, data, steps, bins, samples):
    started = time.perf_counter()
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    model = Model(vocab_size(scheme, bins))
    optimizer = make_optimizer(model)
    train = [t for t, *_ in data["train"]]
    losses = []
    for step in range(steps):
        for group in optimizer.param_groups:
            group["lr"] = lr_at(step, steps)
        losses.append(train_step(model, optimizer, windows_for_training(train, rng, BATCH)))
    last = losses[-max(1, steps // 10):]  # the last tenth of the steps
    trained = time.perf_counter() - started
    model.eval()
    held = data["held_out"]
    faces = sum(f for _, f, _, _ in held)
    nll = held_out_nll_bits(model, [t for t, *_ in held])
    valid, guided = sample_validity(model, scheme, bins, samples, seed)
    bits = nll / faces
    return {
        "scheme": scheme, "seed": seed,
        "tokens_per_face": round(sum(len(t) for t, *_ in held) / faces, 4),
        "bits_per_face": round(bits, 3), "nll_bits_per_face": round(bits, 3),
        "valid_guided": valid, "guided": guided, "samples": samples,
        "fixed_width_bits_per_face": round(sum(b for _, _, b, _ in held) / faces, 3),
        "entropy_bits_per_face": round(sum(e for *_, e in held) / faces, 3),
        "train_bits_per_token": round(float(np.mean(last)) / math.log(2), 4),
        "steps": steps, "tokens_per_step": BATCH * CONTEXT,
        "train_meshes": len(data["train"]), "held_out_meshes": len(held), "held_out_faces": faces,
        "seconds_train": round(trained, 1), "seconds": round(time.perf_counter() - started, 1),
    }


def main():
    default_corpus = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "corpus", "dev"))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--schemes", default="meshxl,vertexregen,compact,compact-v2,compact-v1",
                    help="comma-separated, of " + ", ".join(PMTOK_SCHEME))
    ap.add_argument("--minutes", type=float, default=10, help="budget per scheme and seed (default 10)")
    ap.add_argument("--seeds", type=int, default=2, help="seeds 0 .. K-1 (default 2)")
    ap.add_argument("--corpus", default=default_corpus, help="mesh folder (default ../shared/corpus/dev)")
    ap.add_argument("--steps", type=int, help="training steps for every run (default: calibrated from --minutes)")
    ap.add_argument("--variants", type=int, default=2, help="training copies per mesh, the original first (default 2)")
    ap.add_argument("--samples", type=int, default=8, help="samples per run for valid_guided (default 8)")
    ap.add_argument("--max-faces", type=int, default=0,
                    help="leave out meshes of more faces as read, from both splits (default 0: none left out)")
    ap.add_argument("--bins", type=int, default=128)
    ap.add_argument("--cache", help="keep the encoded sequences in this file for the next run with the same "
                    "corpus, schemes, variants and bins (delete it when pmtok's output changes)")
    ap.add_argument("--threads", type=int, default=int(os.environ["OPENBLAS_NUM_THREADS"]),
                    help="torch threads (default: the free cores, at least 1)")
    args = ap.parse_args()
    schemes = args.schemes.split(",")
    unknown = [s for s in schemes if s not in PMTOK_SCHEME]
    if unknown:
        ap.error(f"--schemes: unknown {', '.join(unknown)} (known: {', '.join(PMTOK_SCHEME)})")
    if not os.path.isdir(args.corpus):
        ap.error(f"--corpus: {args.corpus} is not a directory")
    torch.set_num_threads(args.threads)

    gflops, blas = blas_check()
    log(f"learn: torch {torch.__version__}, {args.threads} threads, matmul {gflops:.1f} GFLOP/s, BLAS {blas}")
    if "openblas" not in blas:
        log("learn: warning: not OpenBLAS; scripts/install-deps.sh installs libopenblas0-pthread")

    paths = sorted(pmtok.expand_inputs([args.corpus]))
    if args.max_faces:
        paths = [p for p in paths if face_count(p) <= args.max_faces]
    start = time.perf_counter()
    key = [pmtok.__version__, os.path.abspath(args.corpus), schemes, args.variants, args.bins, args.max_faces]
    data = None
    if args.cache and os.path.exists(args.cache):
        with open(args.cache, "rb") as f:
            cached_key, cached = pickle.load(f)
        data = cached if cached_key == key else None
    if data is None:
        data = encode_corpus(paths, args.corpus, schemes, args.variants, args.bins, args.threads)
        if args.cache:
            with open(args.cache + ".tmp", "wb") as f:
                pickle.dump((key, data), f)
            os.replace(args.cache + ".tmp", args.cache)
    first = data[schemes[0]]
    log(f"learn: {len(paths)} files, {len(first['train'])} training sequences, {len(first['held_out'])} held out "
        f"(encoded in {time.perf_counter() - start:.0f} s)")
    if not first["held_out"] or not first["train"]:
        sys.exit("learn: the split left no training or no held-out mesh")

    steps = args.steps
    if steps is None:
        step_seconds = calibrate_step_seconds(max(vocab_size(s, args.bins) for s in schemes))
        steps = max(1, int(TRAIN_SHARE * args.minutes * 60 / step_seconds))
        log(f"learn: {step_seconds:.3f} s per step -> {steps} steps for every scheme and seed")
    for scheme in schemes:
        for seed in range(args.seeds):
            result = run(scheme, seed, data[scheme], steps, args.bins, args.samples)
            if result["seconds"] > args.minutes * 60:
                log(f"learn: warning: {scheme} seed {seed} took {result['seconds']} s, over --minutes")
            print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
