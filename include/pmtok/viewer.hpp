// The view page: one self-contained HTML file with an LOD slider over every level M0..M of a
// progressive mesh (pmtok view). The page holds M0 and the vsplits, not the levels, and replays them
// in the browser; three.js, embedded into pmtok at build time, draws them. docs/pictures.md has the
// page's data block.
#pragma once

#include <string>

#include "pmtok/progressive.hpp"

namespace pmtok {

// Whether this build embedded three.js (found in js/node_modules at configure time).
bool viewer_available();

// The page for `pm`; `title` names the mesh in the page's title (HTML-escaped here). Throws
// Error(unsupported) when !viewer_available(), Error(invalid_argument) when a position is not on
// pm.base.bins's grid.
std::string view_page_html(const ProgressiveMesh& pm, const std::string& title);
// view_page_html, written atomically (write_file_atomically); also throws Error(io) naming the path.
void write_view_page(const std::string& path, const ProgressiveMesh& pm, const std::string& title);

}  // namespace pmtok
