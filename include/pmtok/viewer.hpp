// The view page: one self-contained HTML file with an LOD slider over every level M0..M of a
// progressive mesh (pmtok view). The page holds the finest mesh and, per vsplit, the corners it moves
// (LodCursor::last_step), so the browser steps between levels without knowing the split rule;
// three.js, embedded into pmtok at build time, draws them. docs/pictures.md has the page's data block.
#pragma once

#include <string>

#include "pmtok/progressive.hpp"
#include "pmtok/tokens.hpp"

namespace pmtok {

// Whether this build embedded three.js (found in js/node_modules at configure time).
bool viewer_available();

// The page for `pm`; `title` names the mesh in the page's title (HTML-escaped here); the token counts
// shown are those of `scheme` (level_token_counts). Throws Error(unsupported) when
// !viewer_available(), Error(invalid_argument) when a position is not on pm.base.bins's grid or M0 is
// not a valid oriented manifold, Error(invalid_sequence) when a split does not apply.
std::string view_page_html(const ProgressiveMesh& pm, const std::string& title,
                           Scheme scheme = Scheme::vertexregen);
// view_page_html, written atomically (write_file_atomically); also throws Error(io) naming the path.
void write_view_page(const std::string& path, const ProgressiveMesh& pm, const std::string& title,
                     Scheme scheme = Scheme::vertexregen);

}  // namespace pmtok
