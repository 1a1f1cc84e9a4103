"""Type stubs of pmtok's C++ core (pmtok._pmtok); import pmtok, which re-exports these."""

import sys
from typing import Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

if sys.version_info >= (3, 8):
    from typing import TypedDict
else:
    from typing_extensions import TypedDict

__version__: str

ArrayLike = npt.ArrayLike
Mesh = Tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]
GridMesh = Tuple[npt.NDArray[np.uint16], npt.NDArray[np.int64]]
Tokens = npt.NDArray[np.uint16]
Number3 = Union[float, Sequence[float]]

# ---- the dicts calls return (type-only: the module returns plain dicts with these keys) ----------

class _VocabularyIds(TypedDict):
    scheme: str
    bins: int
    pad: int
    bos: int
    eos: int
    sep: int
    nil: int
    coord_offset: int
    size: int

class VocabularyDict(_VocabularyIds, total=False):
    # compact only
    digit_base: int
    low_offset: int
    high_offset: int
    delta_radius: int
    delta_offset: int
    coarse_radius: int
    coarse_offset: int
    # compact (layout 3) only
    joint_skips: int
    joint_pairs: int
    joint_offset: int

class _SequenceStatsCounts(TypedDict):
    faces: int
    base_faces: int
    vsplits: int
    boundary_vsplits: int
    dropped_vsplits: int
    tokens: int
    meshxl_ratio: float
    without_halfedge_tokens: int
    vocabulary_size: int
    log2_vocabulary: float
    tokens_per_face: float
    bits_per_face: float
    entropy_bits_per_face: float

class SequenceStatsDict(_SequenceStatsCounts, total=False):
    escapes: int  # compact only

class CleanReportDict(TypedDict):
    vertices_in: int
    faces_in: int
    vertices_merged: int
    degenerate_faces: int
    duplicate_faces: int
    opposite_faces: int
    unreferenced_vertices: int
    faces_flipped: int
    faces_removed_by_repair: int
    vertices_cut: int
    copies_moved: int
    copies_moved_far: int
    max_displacement: int
    vertices_out: int
    faces_out: int
    components: int
    boundary_edges: int
    boundary_loops: int
    euler_characteristic: int

class ReadReportDict(TypedDict):
    format: str
    polygons_triangulated: int
    skipped_primitives: int
    skipped_elements: int

class StageTimesDict(TypedDict):
    read: float
    prepare: float
    simplify: float
    serialize: float

class VerifyResult(TypedDict):
    exact: bool
    levels_checked: int
    problem: str

class SplitArrays(TypedDict):
    s: npt.NDArray[np.uint16]
    l: npt.NDArray[np.uint16]
    r: npt.NDArray[np.uint16]
    t: npt.NDArray[np.uint16]
    has_l: npt.NDArray[np.bool_]
    has_r: npt.NDArray[np.bool_]

class GridTransformDict(TypedDict):
    quarter_turns: int
    scale: Tuple[float, float, float]
    shift: Tuple[float, float, float]

class _TokenFileInfoFields(TypedDict):
    bins: int
    scheme: str
    source: str
    encoder: str

class TokenFileInfo(_TokenFileInfoFields, total=False):
    stats: SequenceStatsDict  # JSON files with statistics

class RepairCounts(TypedDict):
    method: str
    faces_removed_by_repair: int
    vertices_cut: int
    copies_moved: int
    copies_moved_far: int
    max_displacement: int

class DatasetTimingDict(TypedDict):
    seconds: float
    units_per_second: float
    shards_reused: int

class _DatasetSummaryFields(TypedDict):
    format: str
    units: int
    status: Dict[str, int]
    reasons: Dict[str, int]
    shards: int
    sequences: int
    tokens: int
    faces: int
    truncated: int
    compression: float
    interrupted: bool
    timing: DatasetTimingDict

class DatasetSummaryDict(_DatasetSummaryFields, total=False):
    repair: RepairCounts  # runs with repair only

class Vocabulary:
    """The token ids of one scheme: pmtok.Vocabulary(bins, scheme)."""
    def __init__(self, bins: int = 128, scheme: str = "vertexregen") -> None: ...
    @staticmethod
    def of(tokens: ArrayLike, *, bins: int = 128) -> Vocabulary: ...
    @property
    def scheme(self) -> str: ...
    @property
    def bins(self) -> int: ...
    @property
    def pad(self) -> int: ...
    @property
    def bos(self) -> int: ...
    @property
    def eos(self) -> int: ...
    @property
    def sep(self) -> int: ...
    @property
    def nil(self) -> int: ...
    @property
    def coord_offset(self) -> int: ...
    @property
    def size(self) -> int: ...
    @property
    def digit_base(self) -> Optional[int]: ...
    @property
    def low_offset(self) -> Optional[int]: ...
    @property
    def high_offset(self) -> Optional[int]: ...
    @property
    def delta_radius(self) -> Optional[int]: ...
    @property
    def delta_offset(self) -> Optional[int]: ...
    @property
    def coarse_radius(self) -> Optional[int]: ...
    @property
    def coarse_offset(self) -> Optional[int]: ...
    @property
    def joint_skips(self) -> Optional[int]: ...
    @property
    def joint_pairs(self) -> Optional[int]: ...
    @property
    def joint_offset(self) -> Optional[int]: ...
    def coord(self, q: int) -> int: ...
    def is_coord(self, token: int) -> bool: ...
    def to_dict(self) -> VocabularyDict: ...
    def to_json(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

def scheme_of(tokens: ArrayLike) -> Optional[str]: ...

class Augmentation:
    quarter_turns: int
    scale: float
    shift: Tuple[float, float, float]
    def __init__(self, quarter_turns: int = 0, scale: float = 1.0, shift: Sequence[float] = (0.0, 0.0, 0.0)) -> None: ...
    def is_identity(self) -> bool: ...
    def __eq__(self, other: object) -> bool: ...

def random_augmentation(seed: int, key: int, variant: int) -> Augmentation: ...
def content_hash(path: str) -> int: ...
def unigram_entropy_bits(tokens: ArrayLike) -> float: ...
def read_mesh(path: str) -> Mesh: ...
def read_mesh_bytes(data: bytes, format: str, name: str = "<memory>") -> Mesh: ...
def write_mesh(path: str, vertices: ArrayLike, faces: ArrayLike) -> None: ...

class EncodeResult:
    tokens: Tokens
    grid_vertices: npt.NDArray[np.uint16]
    faces: npt.NDArray[np.int64]
    stats: SequenceStatsDict
    report: CleanReportDict
    read_report: ReadReportDict
    times: StageTimesDict
    bins: int
    engine: str
    scheme: str
    @property
    def progressive(self) -> ProgressiveMesh: ...
    def __eq__(self, other: object) -> bool: ...

# engine: "fast" (pmtok's own collapse, the default), "cgal" (CGAL's edge_collapse) or "reference" (the
# reference tokenizer's preparation and collapse: its sequences byte for byte, docs/format.md 3.1).
def encode(vertices: ArrayLike, faces: ArrayLike, *, bins: int = 128, engine: str = "fast",
           max_tokens: Optional[int] = None, repair: Union[bool, str] = False, repair_max: float = 0.05,
           augmentation: Optional[Augmentation] = None, scheme: str = "vertexregen") -> EncodeResult: ...
def encode_file(path: str, *, bins: int = 128, engine: str = "fast", max_tokens: Optional[int] = None,
                repair: Union[bool, str] = False, repair_max: float = 0.05,
                augmentation: Optional[Augmentation] = None, scheme: str = "vertexregen") -> EncodeResult: ...
def encode_bytes(data: bytes, format: str, *, bins: int = 128, engine: str = "fast",
                 max_tokens: Optional[int] = None, repair: Union[bool, str] = False, repair_max: float = 0.05,
                 augmentation: Optional[Augmentation] = None, name: str = "<memory>",
                 scheme: str = "vertexregen") -> EncodeResult: ...

class ProgressiveMesh:
    @staticmethod
    def from_tokens(tokens: ArrayLike, *, bins: Optional[int] = 128, scheme: Optional[str] = None) -> ProgressiveMesh: ...
    @property
    def bins(self) -> int: ...
    @property
    def num_splits(self) -> int: ...
    @property
    def base(self) -> GridMesh: ...
    def split_arrays(self) -> SplitArrays: ...
    def tokens(self, max_tokens: Optional[int] = None, *, scheme: str = "vertexregen") -> Tokens: ...
    def stats(self, max_tokens: Optional[int] = None, *, scheme: str = "vertexregen") -> SequenceStatsDict: ...
    def level(self, k: Optional[int] = None) -> GridMesh: ...
    def level_face_counts(self) -> npt.NDArray[np.int64]: ...
    def evenly_spaced_levels(self, count: int) -> List[int]: ...
    def transformed(self, quarter_turns: int = 0, scale: Number3 = 1.0, shift: Number3 = 0.0) -> ProgressiveMesh: ...
    def random_transform(self, seed: int, key: int, variant: int, max_scale: float = 1.25) -> GridTransformDict: ...
    def augmented(self, seed: int, key: int, variant: int, max_scale: float = 1.25) -> ProgressiveMesh: ...
    def __eq__(self, other: object) -> bool: ...

def vocabulary(bins: int = 128, *, scheme: str = "vertexregen") -> VocabularyDict: ...
# scheme None: the one token 0 names (scheme_of); another raises InvalidArgumentError naming both.
def decode(tokens: ArrayLike, *, bins: int = 128, splits: Optional[int] = None,
           max_faces: Optional[int] = None, scheme: Optional[str] = None,
           max_tokens: Optional[int] = None) -> GridMesh: ...
def dequantize(grid_vertices: ArrayLike, bins: int = 128) -> npt.NDArray[np.float64]: ...
def verify(tokens: ArrayLike, expected: Tuple[ArrayLike, ArrayLike], *, bins: Optional[int] = 128,
           scheme: Optional[str] = None) -> VerifyResult: ...

class Decoder:
    def __init__(self, bins: int = 128, *, max_tokens: Optional[int] = None, canonical_base: bool = False,
                 scheme: str = "vertexregen") -> None: ...
    def feed(self, token: int) -> bool: ...
    def feed_error(self, token: int) -> Optional[str]: ...
    def accepts(self, token: int) -> bool: ...
    def allowed(self) -> npt.NDArray[np.bool_]: ...
    @property
    def phase(self) -> str: ...
    @property
    def position(self) -> int: ...
    @property
    def splits_applied(self) -> int: ...
    @property
    def at_split_boundary(self) -> bool: ...
    @property
    def done(self) -> bool: ...
    @property
    def vocab_size(self) -> int: ...
    @property
    def bins(self) -> int: ...
    @property
    def scheme(self) -> str: ...
    def mesh(self) -> GridMesh: ...
    def progressive(self) -> ProgressiveMesh: ...
    @property
    def max_tokens(self) -> Optional[int]: ...
    def reset(self) -> None: ...

class BatchDecoder:
    def __init__(self, batch_size: int, bins: int = 128, *, max_tokens: Optional[int] = None,
                 scheme: str = "vertexregen") -> None: ...
    @property
    def batch_size(self) -> int: ...
    @property
    def vocab_size(self) -> int: ...
    @property
    def bins(self) -> int: ...
    @property
    def scheme(self) -> str: ...
    @property
    def done(self) -> npt.NDArray[np.bool_]: ...
    def allowed(self, mask: Optional[npt.NDArray[np.bool_]] = None) -> npt.NDArray[np.bool_]: ...
    def step(self, tokens: ArrayLike, mask: Optional[npt.NDArray[np.bool_]] = None) -> npt.NDArray[np.uint8]: ...
    def error(self, row: int) -> str: ...
    def decoder(self, row: int) -> Decoder: ...
    def reset(self) -> None: ...

def expand_inputs(args: Iterable[str]) -> list: ...

class Progress:
    done: int
    total: int
    rejected: int
    errors: int
    built: int
    shards_done: int
    shards_total: int
    shards_reused: int
    seconds: float
    work_seconds: float
    def __init__(self) -> None: ...
    @property
    def units_per_second(self) -> float: ...
    @property
    def eta_seconds(self) -> Optional[float]: ...
    def line(self) -> str: ...

# progress(p); a progress(done, total) callable still works (deprecated).
def build_dataset(inputs: Sequence[str], out: str, *, bins: int = 128, engine: str = "fast", max_faces: int = 0,
                  max_tokens: int = 0, shard_size: int = 1000, variants: int = 1, seed: int = 0, repair: Union[bool, str] = False,
                  repair_max: float = 0.05, verify: bool = False, jobs: int = 1,
                  progress: Optional[Callable[[Progress], None]] = None,
                  scheme: str = "vertexregen") -> DatasetSummaryDict: ...
class DatasetOptions:
    bins: int
    engine: str
    max_faces: int
    max_tokens: int
    shard_size: int
    variants: int
    seed: int
    repair: Union[bool, str]
    repair_max: float
    verify: bool
    jobs: int
    scheme: str
    def __init__(self, *, bins: int = 128, engine: str = "fast", max_faces: int = 0, max_tokens: int = 0,
                 shard_size: int = 1000, variants: int = 1, seed: int = 0, repair: Union[bool, str] = False,
                 repair_max: float = 0.05, verify: bool = False, jobs: int = 1, scheme: str = "vertexregen") -> None: ...
    def __eq__(self, other: object) -> bool: ...

def dataset_shards(inputs: Sequence[str], options: DatasetOptions) -> List[Tuple[int, List[Tuple[str, int]]]]: ...
def open_dataset(inputs: Sequence[str], out: str, options: DatasetOptions) -> None: ...
def build_dataset_shard(out: str, index: int, units: Sequence[Tuple[str, int]],
                        options: DatasetOptions) -> DatasetSummaryDict: ...
def finish_dataset(inputs: Sequence[str], out: str, options: DatasetOptions, *, seconds: float = 0.0,
                   shards_reused: int = 0) -> DatasetSummaryDict: ...
def dataset_summary_text(summary: DatasetSummaryDict, out: str) -> str: ...
def read_token_file(path: str, bins: int = 128) -> Tuple[Tokens, TokenFileInfo]: ...
def write_token_file(path: str, tokens: ArrayLike, *, bins: int = 128, format: str = "", source: str = "",
                     engine: str = "fast", scheme: str = "vertexregen") -> None: ...
def truncate_tokens(tokens: ArrayLike, max_tokens: int, *, bins: Optional[int] = 128,
                    scheme: Optional[str] = None) -> Tokens: ...
