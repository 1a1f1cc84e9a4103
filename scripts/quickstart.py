"""The main job from Python, on the same mesh: the tokens equal the command line's, and decode exactly."""

import sys

import numpy as np

import pmtok

mesh, cli_tokens = sys.argv[1], sys.argv[2]
r = pmtok.encode_file(mesh)
tokens, _ = pmtok.read_token_file(cli_tokens)
if not np.array_equal(r.tokens, tokens):
    sys.exit(f"quickstart: Python tokens differ from {cli_tokens}")
check = pmtok.verify(r.tokens, (r.grid_vertices, r.faces))
if not check["exact"]:
    sys.exit("quickstart: " + check["problem"])
print(f"python: pmtok {pmtok.__version__} encoded {mesh}: {len(r.tokens)} tokens "
      f"({r.stats['meshxl_ratio']:.3f} of MeshXL), the same as the CLI; {check['levels_checked']} levels exact")
